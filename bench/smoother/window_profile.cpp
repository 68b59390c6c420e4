// Profiles the sliding-window smoother on the filter's 600 s simulated drive:
// per-node solve time (mean, median, 95th percentile, max) and iterations,
// and the whole run, best of `repeats` runs (single runs on a shared machine
// vary by up to ~40 %: CPU frequency). Arguments: grade [window_s
// [max_iterations [pos|posvel [function_tolerance [repeats (3) [solve_every [model_stop (0|1)
// [newton_stop (1|0)]]]]]]]]].
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "../../tests/smoother/smoother_support.h"
#include "tandem/smoother/sliding_window.h"

using namespace tandem;

int main(int argc, char** argv) {
  // Keep freed memory in the heap: Ceres allocates its per-solve buffers afresh and,
  // with glibc's defaults, every solve of a small problem page-faults them in again
  // (half of the window's time). The CLI wiring does the same (smoother_estimators.cpp).
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  const std::string name = argc > 1 ? argv[1] : "tactical";
  const imu::ImuGrade grade = imu::gradeFromString(name).value_or(imu::ImuGrade::kTactical);
  auto sim = sim::simulate(tandem::testing::drive600(grade, 7));
  if (!sim.ok()) return 1;
  smoother::SmootherOptions so =
      tandem::testing::smootherOptionsFor(grade, argc > 4 ? std::string(argv[4]) != "pos" : true);
  if (argc > 2) so.window_s = std::stod(argv[2]);
  if (argc > 3) so.window_max_iterations = std::stoi(argv[3]);
  if (argc > 5) so.window_function_tolerance = std::stod(argv[5]);
  const int repeats = argc > 6 ? std::max(1, std::stoi(argv[6])) : 3;
  if (argc > 7) so.window_solve_every = std::stoi(argv[7]);
  if (argc > 8) so.window_model_stop = std::stoi(argv[8]) != 0;
  if (argc > 9) so.window_newton_stop = std::stoi(argv[9]) != 0;
  std::vector<NavState> lag_nav, rt_nav;
  smoother::WindowStats st;
  std::vector<double> per_node_ms;
  for (int r = 0; r < repeats; ++r) {
    std::vector<NavState> lag, rt;
    lag.reserve(sim.value().imu_measured.size());
    rt.reserve(sim.value().imu_measured.size());
    const smoother::WindowStats run = smoother::runWindow(
        sim.value().imu_measured, sim.value().gnss, tandem::testing::driveStart(sim.value()),
        tandem::testing::initialCovariance(so.noise), so,
        [&](const ins::FullState& s, const ekf::StateMatrix&) { lag.push_back(s.nav); },
        [&](const ins::FullState& s, const ekf::StateMatrix&) { rt.push_back(s.nav); });
    per_node_ms.push_back(1e3 * run.total_s / run.nodes);
    if (r == 0 || run.total_s < st.total_s) {
      st = run;
      lag_nav = std::move(lag);
      rt_nav = std::move(rt);
    }
  }
  std::printf("runs (ms CPU per node, whole run):");
  for (double ms : per_node_ms) std::printf(" %.3f", ms);
  std::printf("; best of %d below\n", repeats);
  const std::size_t lagged = lag_nav.size(), realtime = rt_nav.size();
  std::vector<double> t = st.node_solve_s;
  std::sort(t.begin(), t.end());
  double sum = 0.0;
  for (double x : t) sum += x;
  int it_max = 0;
  double it_sum = 0.0;
  for (int i : st.node_iterations) {
    it_max = std::max(it_max, i);
    it_sum += i;
  }
  std::printf(
      "window %s, %.0f s window, max %d iterations: %zu nodes (%zu GNSS, %zu outage), %zu solves\n"
      "  per-node solve (CPU): mean %.3f ms, median %.3f ms, p95 %.3f ms, max %.3f ms; iterations "
      "mean %.2f, max %d\n"
      "  whole run %.3f s CPU (%.3f s wall) = %.3f ms CPU per node: solves %.3f s, covariances "
      "%.3f s, "
      "marginalization %.3f s; + %.3f ms CPU per node on the lagged rows' thread; rows: lagged %zu, realtime %zu\n"
      "  GNSS chi2: position %zu dropped, velocity %zu dropped; re-integrated %zu; marginalized "
      "%zu; %zu solves ended by the Newton decrement test, %zu at the iteration limit\n",
      name.c_str(), so.window_s, so.window_max_iterations, st.nodes, st.gnss_nodes, st.outage_nodes,
      st.solves, 1e3 * sum / t.size(), 1e3 * t[t.size() / 2], 1e3 * t[t.size() * 95 / 100],
      1e3 * t.back(), it_sum / st.node_iterations.size(), it_max, st.total_s, st.wall_s,
      1e3 * st.total_s / st.nodes, st.solve_s, st.covariance_s, st.marginalization_s, 1e3 * st.lagged_rows_s / st.nodes, lagged,
      realtime, st.outliers.position_dropped, st.outliers.velocity_dropped, st.reintegrated,
      st.marginalized, st.newton_stops, st.not_converged);
  std::printf("  GNSS innovation gate: position %zu, velocity %zu rejected, %zu re-opened\n",
              st.outliers.position_gated, st.outliers.velocity_gated, st.gate_reopened);
  for (const auto& [label, nav] :
       {std::pair<const char*, const std::vector<NavState>*>{"window", &lag_nav},
        {"window_rt", &rt_nav}}) {
    const double e1 = tandem::testing::maxHorizontalIn(*nav, sim.value(), 200, 260);
    const double e2 = tandem::testing::maxHorizontalIn(*nav, sim.value(), 420, 480);
    std::printf("  %s outage max horizontal error %.3f / %.3f m (RMS %.3f)\n", label, e1, e2,
                std::sqrt(0.5 * (e1 * e1 + e2 * e2)));
  }
  return 0;
}
