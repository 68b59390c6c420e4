#pragma once
// Internal to the smoother: the clocks its run statistics (BatchStats, WindowStats) are measured with.
#include <chrono>
#include <ctime>

namespace tandem::smoother::detail {

// Wall time since t0 [s].
inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the calling thread [s] (wall time is unreliable on a loaded machine).
inline double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace tandem::smoother::detail
