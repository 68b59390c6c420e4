#pragma once
// Internal to the smoother: the batch's initial node values handed from the thread that computes them
// (the initializing filter) to the thread that builds the graph from them (preintegration, factors),
// so that the two run at the same time (docs/smoother.md, speed). The values sit in a vector allocated
// once for every node: publishing allocates nothing, so neither thread's heap use depends on the other's
// timing (the graph's numbers must not: they are the same as building it after the filter).
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

#include "tandem/ins/error_state.h"

namespace tandem::smoother::detail {

class NodeFeed {
 public:
  explicit NodeFeed(std::size_t nodes) : values_(nodes) {}

  std::size_t size() const { return values_.size(); }
  // Node k's value; k is the count published so far (in order).
  void publish(std::size_t k, const ins::FullState& value) {
    values_[k] = value;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ready_ = k + 1;
    }
    changed_.notify_one();
  }
  // No more values (the producer finished or failed): a waiting consumer wakes with nullptr.
  void close() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    changed_.notify_one();
  }
  // Node k's value once published; nullptr when the feed closed before it.
  const ins::FullState* wait(std::size_t k) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return ready_ > k || closed_; });
    return ready_ > k ? &values_[k] : nullptr;
  }

 private:
  std::vector<ins::FullState> values_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t ready_ = 0;
  bool closed_ = false;
};

}  // namespace tandem::smoother::detail
