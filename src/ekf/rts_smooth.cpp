// RtsRecorder::smooth (rts.h): pass 1 (the adjoints at the boundaries), then pass 2 segment by
// segment, two segments at a time.
#include <array>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "tandem/ekf/rts.h"

namespace tandem::ekf {

// Pass 2 of the odd segments on a second thread, each into one of two buffers: the segments are
// independent once pass 1 has given their ends, so segment k+1 is smoothed while this thread smooths
// segment k and gives it to the sink; its buffer follows (time order), and meanwhile the helper goes on
// to k+3 in the other buffer. At most three segments' epochs in memory.
class RtsRecorder::SegmentAhead {
 public:
  SegmentAhead(const RtsRecorder& recorder, const std::vector<SegmentEnd>& ends)
      : recorder_(recorder), ends_(ends), thread_([this] { run(); }) {}
  SegmentAhead(const SegmentAhead&) = delete;
  SegmentAhead& operator=(const SegmentAhead&) = delete;
  ~SegmentAhead() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();  // after the segment it is smoothing, if any
  }
  // The epochs of odd segment k, once smoothed; valid until release(k).
  const std::vector<SmoothedEpoch>& wait(std::size_t k) {
    Buffer& b = buffers_[slot(k)];
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return b.ready || error_; });
    if (error_) std::rethrow_exception(error_);
    return b.epochs;
  }
  void release(std::size_t k) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      buffers_[slot(k)].ready = false;
    }
    changed_.notify_all();
  }

 private:
  struct Buffer {
    std::vector<SmoothedEpoch> epochs;
    bool ready = false;
  };
  static std::size_t slot(std::size_t k) { return (k / 2) % 2; }
  void run() {
    for (std::size_t k = 1; k < ends_.size(); k += 2) {
      Buffer& b = buffers_[slot(k)];
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return !b.ready || stop_; });
        if (stop_) return;
      }
      try {
        b.epochs.clear();
        recorder_.smoothSegment(k, ends_[k], scratch_, [&b](const SmoothedEpoch& e) {
          b.epochs.push_back(e);
          return true;
        });
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        changed_.notify_all();
        return;
      }
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        b.ready = true;
      }
      changed_.notify_all();
    }
  }

  const RtsRecorder& recorder_;
  const std::vector<SegmentEnd>& ends_;
  Scratch scratch_;
  std::array<Buffer, 2> buffers_;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once the members above exist
};

void RtsRecorder::smooth(const Sink& sink, std::size_t* failed_nodes) const {
  if (failed_nodes != nullptr) *failed_nodes = 0;
  const std::vector<SegmentEnd> ends = adjointsAtBoundaries(failed_nodes);
  const std::size_t n = boundaries_.size();
  Scratch scratch;
  if (n < 2 || std::thread::hardware_concurrency() < 2) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!smoothSegment(k, ends[k], scratch, sink)) return;
    }
    return;
  }
  SegmentAhead ahead(*this, ends);
  for (std::size_t k = 0; k < n; k += 2) {
    if (!smoothSegment(k, ends[k], scratch, sink) || k + 1 == n) return;
    for (const SmoothedEpoch& e : ahead.wait(k + 1)) {
      if (!sink(e)) return;
    }
    ahead.release(k + 1);
  }
}

std::vector<SmoothedEpoch> RtsRecorder::smooth(std::size_t* failed_nodes) const {
  std::vector<SmoothedEpoch> out;
  smooth(
      [&out](const SmoothedEpoch& e) {
        out.push_back(e);
        return true;
      },
      failed_nodes);
  return out;
}

}  // namespace tandem::ekf
