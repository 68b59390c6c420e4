#pragma once
// Internal to the smoother: the window's lagged rows written on a second thread. A node that leaves the
// window hands its estimate over here; this thread re-runs the mechanization from it through its interval
// (emitNodeRows, output.h) and gives the rows to the sink, node after node in the order they left, while
// the window goes on with its next node (docs/smoother.md, speed). The same computation as on the
// window's thread, so the same rows. The jobs sit in a ring allocated once: handing one over allocates
// nothing, so the window's heap use does not depend on this thread's timing (its round-off must not).
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "tandem/smoother/node_schedule.h"
#include "tandem/smoother/output.h"

namespace tandem::smoother::detail {

class LaggedRows {
 public:
  LaggedRows(const NodeSchedule& sched, const NavState& initial, const OutputSink& sink);
  // Stops the thread; rows not yet written are dropped (the caller discards a failed run's outputs).
  ~LaggedRows();
  LaggedRows(const LaggedRows&) = delete;
  LaggedRows& operator=(const LaggedRows&) = delete;

  // The rows of schedule node `index` (its own and those up to the next node); `next`, when given, is
  // the node after it (the covariance interpolated towards it, as at the end of a run). Waits while the
  // ring is full.
  void push(const NodeEstimate& node, const NodeEstimate* next, std::size_t index);
  // Waits until every row is written, stops the thread; rethrows what the sink threw. Returns the
  // thread's CPU time [s].
  double finish();

 private:
  struct Job {
    NodeEstimate node;
    NodeEstimate next;
    bool has_next = false;
    std::size_t index = 0;
  };
  void work();
  void emit(const Job& job);

  const NodeSchedule& sched_;
  const OutputSink& sink_;
  ins::Strapdown mech_;
  std::vector<Job> ring_;
  std::size_t pushed_ = 0, done_ = 0;  // jobs handed over / written (ring_[count % size])
  bool stop_ = false;
  bool drop_ = false;  // the destructor's stop: pending jobs are not written
  std::exception_ptr error_;
  double cpu_s_ = 0.0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

}  // namespace tandem::smoother::detail
