// The peers' figures come with an aided horizontal RMS of 0.12 / 0.14 / 0.18 m
// (tactical / MEMS / consumer), far above what 2 cm GNSS gives (8-18 mm): their
// GNSS was noisier. With the same information the comparison is fair, so here
// the 600 s drives are run with decimetre GNSS (gnssStd() below: 0.5 m, which puts
// batch's aided RMS on the peers' 0.12 / 0.14 / 0.18 m), position only as the
// peers report and with 5 cm/s Doppler velocity too: per-outage maximum
// horizontal error for ekf, rts, window, window_rt and batch over 5 seeds.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "smoother_support.h"
#include "tandem/smoother/batch.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

using testing::horizontalRmsOutside;

// GNSS position noise per axis [m] (north, east, down); TANDEM_PEER_GNSS_STD_M
// overrides the horizontal value (vertical 2x) for studies.
Eigen::Vector3d gnssStd() {
  double h = 0.5;
  if (const char* env = std::getenv("TANDEM_PEER_GNSS_STD_M")) h = std::atof(env);
  return Eigen::Vector3d(h, h, 2.0 * h);
}

double rms2(double a, double b) { return std::sqrt(0.5 * (a * a + b * b)); }

struct Case {
  imu::ImuGrade grade;
  bool use_velocity;
};

class PeerGnss : public ::testing::TestWithParam<Case> {};

TEST_P(PeerGnss, BatchWithThePeersInformation) {
  const imu::ImuGrade grade = GetParam().grade;
  const bool use_velocity = GetParam().use_velocity;
  const char* what = use_velocity ? "pos+vel" : "pos";
  constexpr int kSeeds = 5;
  const std::vector<std::pair<double, double>> outages = {{200.0, 260.0}, {420.0, 480.0}};
  constexpr const char* kNames[5] = {"ekf", "rts", "window", "window_rt", "batch"};
  std::array<double, 5> sum{};       // of the per-seed two-outage RMS [m]
  std::array<double, 5> nees{};      // horizontal NEES summed over the outage epochs
  std::size_t nees_epochs = 0;
  double aided_sum = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sim::Scenario sc = testing::drive600(grade, static_cast<std::uint64_t>(seed));
    sc.gnss.pos_std_n = gnssStd();
    sc.gnss.vel_std_n = Eigen::Vector3d(0.05, 0.05, 0.1);
    auto simr = sim::simulate(sc);
    ASSERT_TRUE(simr.ok());
    const sim::SimOutput& sim = simr.value();
    const SmootherOptions so = testing::smootherOptionsFor(grade, use_velocity);
    std::array<testing::Trajectory, 5> t;  // in kNames order
    testing::runFilterAndRts(sim, so, &t[0], &t[1]);
    const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                       testing::initialCovariance(so.noise), so);
    EXPECT_TRUE(batch.stats.converged) << "seed " << seed;
    emitBatchOutput(batch, testing::collectInto(t[4]));
    runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim), testing::initialCovariance(so.noise), so,
              testing::collectInto(t[2]), testing::collectInto(t[3]));
    std::printf("[%s %s seed %d, GNSS %.2f m] outage RMS of max h error:", imu::gradeName(grade), what, seed,
                gnssStd().x());
    for (std::size_t k = 0; k < t.size(); ++k) {
      const testing::OutageScore a = testing::scoreOutage(t[k], sim, outages[0].first, outages[0].second);
      const testing::OutageScore b = testing::scoreOutage(t[k], sim, outages[1].first, outages[1].second);
      const double rms = rms2(a.max_error, b.max_error);
      sum[k] += rms;
      nees[k] += a.nees_sum + b.nees_sum;
      if (k == 0) nees_epochs += a.epochs + b.epochs;
      std::printf(" %s %.3f", kNames[k], rms);
    }
    const double aided = horizontalRmsOutside(t[4].nav, sim, outages);
    aided_sum += aided;
    std::printf(" m; aided h RMS batch %.3f m\n", aided);
  }
  std::printf("[%s %s, GNSS %.2f m, %d seeds] mean (h NEES in the outages, 2 = consistent):", imu::gradeName(grade),
              what, gnssStd().x(), kSeeds);
  for (std::size_t k = 0; k < sum.size(); ++k) {
    std::printf(" %s %.3f (%.2f)", kNames[k], sum[k] / kSeeds, nees[k] / static_cast<double>(nees_epochs));
  }
  std::printf(" m; aided h RMS batch %.3f m\n", aided_sum / kSeeds);
  // The same model and information: batch is rts (to noise), both far below the filter.
  EXPECT_LT(sum[4], 1.1 * sum[1]);
  EXPECT_GT(sum[4], 0.9 * sum[1]);
  EXPECT_LT(sum[4], 0.3 * sum[0]);
  EXPECT_LE(sum[2], 1.05 * sum[3]);  // the lagged window no worse than its causal output
  EXPECT_LT(sum[3], 1.2 * sum[0]);   // the causal output as good as the filter's
  // Honest outage uncertainty of the smoothers: horizontal NEES near its 2 (not over-confident).
  EXPECT_LT(nees[1] / static_cast<double>(nees_epochs), 4.0);
  EXPECT_LT(nees[4] / static_cast<double>(nees_epochs), 4.0);
}

INSTANTIATE_TEST_SUITE_P(Grades, PeerGnss,
                         ::testing::Values(Case{imu::ImuGrade::kTactical, false},
                                           Case{imu::ImuGrade::kAutomotive, false},
                                           Case{imu::ImuGrade::kConsumer, false},
                                           Case{imu::ImuGrade::kTactical, true},
                                           Case{imu::ImuGrade::kAutomotive, true},
                                           Case{imu::ImuGrade::kConsumer, true}),
                         [](const auto& info) {
                           return std::string(imu::gradeName(info.param.grade)) +
                                  (info.param.use_velocity ? "_pos_vel" : "_pos_only");
                         });

}  // namespace
}  // namespace tandem::smoother
