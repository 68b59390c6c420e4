#include "commands/estimate_stream.h"

#include <utility>

namespace tandem::app {

EstimateStream::EstimateStream(io::TrajectoryWriter& writer, bool threaded) : writer_(writer) {
  filling_.reserve(kChunkRows);
  if (threaded) thread_ = std::thread([this] { drain(); });
}

EstimateStream::~EstimateStream() { finish(); }

void EstimateStream::push(const ins::FullState& state, const NavCovariance& P_nav) {
  if (!thread_.joinable()) {
    writeEstimate(writer_, state, P_nav, extra_);
    return;
  }
  filling_.push_back(Row{state, EstimateSpread::of(P_nav)});
  if (filling_.size() == kChunkRows) {
    Chunk next;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!spare_.empty()) {
        next = std::move(spare_.back());
        spare_.pop_back();
      }
    }
    next.clear();
    next.reserve(kChunkRows);
    hand(std::exchange(filling_, std::move(next)));
  }
}

void EstimateStream::hand(Chunk&& chunk) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queued_.size() < kChunksInFlight; });
  queued_.push_back(std::move(chunk));
  changed_.notify_all();
}

void EstimateStream::finish() {
  if (!thread_.joinable()) return;
  if (!filling_.empty()) hand(std::exchange(filling_, Chunk{}));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void EstimateStream::writeRows(const Chunk& chunk) {
  for (const Row& row : chunk) writeEstimate(writer_, row.state, row.spread, extra_);
}

void EstimateStream::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return !queued_.empty() || closing_; });
    if (queued_.empty()) return;  // closing, and everything handed over is written
    Chunk chunk = std::move(queued_.front());
    queued_.pop_front();
    changed_.notify_all();  // a producer waiting for room
    lock.unlock();
    writeRows(chunk);
    lock.lock();
    spare_.push_back(std::move(chunk));
  }
}

}  // namespace tandem::app
