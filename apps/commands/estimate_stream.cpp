#include "commands/estimate_stream.h"

#include <exception>
#include <utility>

namespace tandem::app {

EstimateStream::EstimateStream(io::TrajectoryWriter& writer, bool threaded) : writer_(writer) {
  if (!threaded) return;
  filling_.reserve(kChunkRows);
  spare_.reserve(queue_.size());
  for (std::size_t k = 0; k < queue_.size(); ++k) {
    spare_.emplace_back();
    spare_.back().reserve(kChunkRows);
  }
  thread_ = std::thread([this] { drain(); });
}

EstimateStream::~EstimateStream() {
  try {
    finish();
  } catch (...) {  // an error path left without finish(): its outputs are not committed
  }
}

void EstimateStream::push(const ins::FullState& state, const NavCovariance& P_nav) {
  if (!thread_.joinable()) {
    writeEstimate(writer_, state, P_nav, extra_);
    return;
  }
  filling_.push_back(Row{state, EstimateSpread::of(P_nav)});
  if (filling_.size() == kChunkRows) handFilling();
}

void EstimateStream::handFilling() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !spare_.empty(); });
  queue_[(queue_head_ + queued_) % queue_.size()].swap(filling_);
  ++queued_;
  filling_.swap(spare_.back());  // empty, its capacity kept
  spare_.pop_back();
  changed_.notify_all();
}

void EstimateStream::finish() {
  if (!thread_.joinable()) return;
  if (!filling_.empty()) handFilling();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

void EstimateStream::writeRows(const Chunk& chunk) {
  for (const Row& row : chunk) writeEstimate(writer_, row.state, row.spread, extra_);
}

void EstimateStream::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return queued_ > 0 || closing_; });
    if (queued_ == 0) return;  // closing, and everything handed over is written
    Chunk& chunk = queue_[queue_head_];
    lock.unlock();
    if (!failure_) {
      // An exception here (out of memory) would end the process from this thread: finish() rethrows
      // it on the caller's instead; the rows after it are dropped (nothing is committed then).
      try {
        writeRows(chunk);  // the producer does not touch a queued chunk
      } catch (...) {
        failure_ = std::current_exception();
      }
    }
    chunk.clear();
    lock.lock();
    spare_.emplace_back();
    spare_.back().swap(chunk);
    queue_head_ = (queue_head_ + 1) % queue_.size();
    --queued_;
    changed_.notify_all();  // a producer waiting for a spare chunk
  }
}

}  // namespace tandem::app
