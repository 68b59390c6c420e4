// The peers' figures come with an aided horizontal RMS of 0.12 / 0.14 / 0.18 m
// (tactical / MEMS / consumer), far above what 2 cm GNSS gives (8-18 mm): their
// GNSS was noisier. With the same information the comparison is fair, so here
// the 600 s drives are run with decimetre GNSS (gnssStd() below: 0.5 m, which puts
// batch's aided RMS on the peers' 0.12 / 0.14 / 0.18 m), position only as the
// peers report and with 5 cm/s Doppler velocity too: per-outage maximum
// horizontal error for ekf, rts, window, window_rt and batch over 5 seeds.
#include <gtest/gtest.h>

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
using testing::maxHorizontalIn;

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
  double ekf_sum = 0.0, rts_sum = 0.0, batch_sum = 0.0, window_sum = 0.0, rt_sum = 0.0, aided_sum = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sim::Scenario sc = testing::drive600(grade, static_cast<std::uint64_t>(seed));
    sc.gnss.pos_std_n = gnssStd();
    sc.gnss.vel_std_n = Eigen::Vector3d(0.05, 0.05, 0.1);
    auto simr = sim::simulate(sc);
    ASSERT_TRUE(simr.ok());
    const sim::SimOutput& sim = simr.value();
    const SmootherOptions so = testing::smootherOptionsFor(grade, use_velocity);
    testing::Trajectory ekf_out, rts_out, b, w, wrt;
    testing::runFilterAndRts(sim, so, &ekf_out, &rts_out);
    const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                       testing::initialCovariance(so.noise), so);
    EXPECT_TRUE(batch.stats.converged) << "seed " << seed;
    const auto collect = [](testing::Trajectory& t) {
      return [&t](const ekf::FilterState& s, const ekf::StateMatrix&) { t.nav.push_back(s.nav); };
    };
    emitBatchOutput(batch, collect(b));
    runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim), testing::initialCovariance(so.noise), so,
              collect(w), collect(wrt));
    const auto score = [&](const testing::Trajectory& t) {
      return rms2(maxHorizontalIn(t.nav, sim, outages[0].first, outages[0].second),
                  maxHorizontalIn(t.nav, sim, outages[1].first, outages[1].second));
    };
    const double e = score(ekf_out), r = score(rts_out), bt = score(b), wl = score(w), rt = score(wrt);
    const double aided = horizontalRmsOutside(b.nav, sim, outages);
    std::printf("[%s %s seed %d, GNSS %.2f m] outage RMS of max h error: ekf %.3f rts %.3f window %.3f "
                "window_rt %.3f batch %.3f m; aided h RMS batch %.3f m\n",
                imu::gradeName(grade), what, seed, gnssStd().x(), e, r, wl, rt, bt, aided);
    ekf_sum += e;
    rts_sum += r;
    batch_sum += bt;
    window_sum += wl;
    rt_sum += rt;
    aided_sum += aided;
  }
  std::printf("[%s %s, GNSS %.2f m, %d seeds] mean: ekf %.3f rts %.3f window %.3f window_rt %.3f "
              "batch %.3f m; aided h RMS batch %.3f m\n",
              imu::gradeName(grade), what, gnssStd().x(), kSeeds, ekf_sum / kSeeds, rts_sum / kSeeds,
              window_sum / kSeeds, rt_sum / kSeeds, batch_sum / kSeeds, aided_sum / kSeeds);
  // The same model and information: batch is rts (to noise), both far below the filter.
  EXPECT_LT(batch_sum, 1.1 * rts_sum);
  EXPECT_GT(batch_sum, 0.9 * rts_sum);
  EXPECT_LT(batch_sum, 0.3 * ekf_sum);
  EXPECT_LE(window_sum, 1.05 * rt_sum);  // the lagged window no worse than its causal output
  EXPECT_LT(rt_sum, 1.2 * ekf_sum);      // the causal output as good as the filter's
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
