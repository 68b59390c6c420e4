// The smoothers on the filter's simulated 600 s drives (three grades and the legacy_consumer
// stress case, two 60 s outages): per-outage maximum horizontal error for ekf, rts, window,
// window_rt and batch, with GNSS position and velocity and with position only.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>

#include "smoother_support.h"
#include "tandem/smoother/batch.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

using testing::maxHorizontalIn;

struct Case {
  imu::ImuGrade grade;
  bool use_velocity;
};

class OutageDrive : public ::testing::TestWithParam<Case> {};

TEST_P(OutageDrive, SmoothersBridgeOutages) {
  const Case c = GetParam();
  auto simr = sim::simulate(testing::drive600(c.grade, 7));
  ASSERT_TRUE(simr.ok());
  const sim::SimOutput& sim = simr.value();
  const SmootherOptions so = testing::smootherOptionsFor(c.grade, c.use_velocity);
  testing::Trajectory ekf_out, rts_out;
  testing::runFilterAndRts(sim, so, &ekf_out, &rts_out);
  const auto t0 = std::chrono::steady_clock::now();
  const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                     testing::initialCovariance(so.noise), so);
  testing::Trajectory b, w, wrt;
  emitBatchOutput(batch, testing::collectInto(b));
  const double batch_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const WindowStats ws =
      runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                testing::initialCovariance(so.noise), so, testing::collectInto(w), testing::collectInto(wrt));
  ASSERT_EQ(b.nav.size(), ekf_out.nav.size());
  ASSERT_EQ(w.nav.size(), ekf_out.nav.size());
  ASSERT_EQ(wrt.nav.size(), ekf_out.nav.size());
  const char* name = imu::gradeName(c.grade);
  const char* what = c.use_velocity ? "position+velocity" : "position only";
  const BatchStats& st = batch.stats;
  std::printf(
      "[%s, %s] batch: %zu nodes, %d solves, %d iterations, %s, reintegrated %zu, GNSS dropped "
      "%zu+%zu, "
      "covariance %s; %.3f s with output\n",
      name, what, st.nodes, st.solves, st.iterations, st.converged ? "converged" : "NOT converged",
      st.reintegrated, st.outliers.position_dropped, st.outliers.velocity_dropped,
      st.covariance_method.c_str(), batch_s);
  std::printf(
      "[%s, %s] window: %zu nodes, %zu solves, %.2f iterations/node, %.2f ms solve/node, %.3f s "
      "total\n",
      name, what, ws.nodes, ws.solves, double(ws.iterations) / ws.nodes,
      1e3 * ws.solve_s / ws.nodes, ws.total_s);
  const std::vector<std::pair<const char*, const std::vector<NavState>*>> runs = {
      {"ekf", &ekf_out.nav},
      {"rts", &rts_out.nav},
      {"window", &w.nav},
      {"window_rt", &wrt.nav},
      {"batch", &b.nav}};
  std::vector<std::array<double, 2>> e;
  std::printf("[%s, %s] outage max horizontal error (m):", name, what);
  for (const auto& [label, nav] : runs) {
    e.push_back({maxHorizontalIn(*nav, sim, 200, 260), maxHorizontalIn(*nav, sim, 420, 480)});
    const double rms = std::sqrt(0.5 * (e.back()[0] * e.back()[0] + e.back()[1] * e.back()[1]));
    std::printf(" %s %.3f/%.3f (RMS %.3f)", label, e.back()[0], e.back()[1], rms);
  }
  std::printf("; aided horizontal RMS batch %.3f m\n",
              testing::horizontalRmsOutside(b.nav, sim, {{200.0, 260.0}, {420.0, 480.0}}));
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(e[4][k], 1.1 * e[1][k] + 0.02);   // batch close to rts
    EXPECT_LT(e[4][k], 0.3 * e[0][k]);          // and far below the filter
    EXPECT_LE(e[2][k], e[3][k] * 1.05 + 0.02);  // the lagged window no worse than its causal output
    EXPECT_LT(e[3][k], 1.2 * e[0][k] + 0.5);    // the causal output as good as the filter's
  }
}

INSTANTIATE_TEST_SUITE_P(Grades, OutageDrive,
                         ::testing::Values(Case{imu::ImuGrade::kTactical, true},
                                           Case{imu::ImuGrade::kAutomotive, true},
                                           Case{imu::ImuGrade::kConsumer, true},
                                           Case{imu::ImuGrade::kTactical, false},
                                           Case{imu::ImuGrade::kAutomotive, false},
                                           Case{imu::ImuGrade::kConsumer, false},
                                           Case{imu::ImuGrade::kLegacyConsumer, false}),
                         [](const auto& info) {
                           return std::string(imu::gradeName(info.param.grade)) +
                                  (info.param.use_velocity ? "_pos_vel" : "_pos_only");
                         });

}  // namespace
}  // namespace tandem::smoother
