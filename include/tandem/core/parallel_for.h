#pragma once
// Runs body(i) for i in [0, count) on up to `threads` threads (<= 0: the hardware's), each thread
// taking the next index when it is free (the calls are independent: an outage study's placements).
// The calling thread works too; returns when every call has returned. body must not throw.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace tandem {

template <typename Body>
void parallelFor(std::size_t count, int threads, Body&& body) {
  if (count == 0) return;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), count));
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next++; i < count; i = next++) body(i);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace tandem
