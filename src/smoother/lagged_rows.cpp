#include "lagged_rows.h"

#include "run_clock.h"

namespace tandem::smoother::detail {
namespace {

constexpr std::size_t kRingJobs = 32;  // nodes in flight (~7 kB each)

}  // namespace

LaggedRows::LaggedRows(const NodeSchedule& sched, const NavState& initial, const OutputSink& sink)
    : sched_(sched), sink_(sink), mech_(initial), ring_(kRingJobs) {
  thread_ = std::thread([this] { work(); });
}

LaggedRows::~LaggedRows() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    drop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LaggedRows::push(const NodeEstimate& node, const NodeEstimate* next, std::size_t index) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return pushed_ - done_ < ring_.size(); });
  Job& job = ring_[pushed_ % ring_.size()];
  lock.unlock();  // the slot is free: the thread reads only slots below pushed_
  job.node = node;
  job.has_next = next != nullptr;
  if (next != nullptr) job.next = *next;
  job.index = index;
  lock.lock();
  ++pushed_;
  lock.unlock();
  changed_.notify_all();
}

double LaggedRows::finish() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return done_ == pushed_; });
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(error_);
  return cpu_s_;
}

void LaggedRows::work() {
  const double c0 = threadCpuSeconds();
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return done_ < pushed_ || stop_; });
    if (done_ == pushed_ || drop_) break;  // stopped with nothing left, or by the destructor
    const Job& job = ring_[done_ % ring_.size()];
    const bool skip = error_ != nullptr;
    lock.unlock();
    if (!skip) {
      try {
        emit(job);
      } catch (...) {
        error_ = std::current_exception();  // read by finish() after the join
      }
    }
    lock.lock();
    ++done_;
    lock.unlock();
    changed_.notify_all();
  }
  cpu_s_ = threadCpuSeconds() - c0;
}

void LaggedRows::emit(const Job& job) {
  const std::size_t index = job.index;
  const bool node_row = index > 0 && sched_.intervals[index - 1].output_at_end.back() != 0;
  const bool last = index + 1 == sched_.nodes.size();
  emitNodeRows(mech_, job.node, job.has_next ? &job.next : nullptr, last ? sched_.tail : sched_.intervals[index],
               node_row, last, sink_);
}

}  // namespace tandem::smoother::detail
