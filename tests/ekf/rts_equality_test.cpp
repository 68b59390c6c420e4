// RtsRecorder (adjoint form, checkpoints, streamed output, steps read from the IMU
// log) against the previous implementation (rts_reference.h: every step's record,
// the dense RTS step through every step): the same smoothed states and covariances
// at every epoch, to round-off, on simulated drives with 60 s GNSS outages (so
// segments of kCheckpointSteps steps) in both correction modes, with and without NHC.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "rts_reference.h"
#include "sim_drives.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/ekf/rts.h"

namespace tandem::ekf {
namespace {

struct Case {
  EkfOptions::Mode mode;
  bool nhc;
  bool with_log;
};

const sim::SimOutput& drive() {
  static const sim::SimOutput out = [] {
    auto r = sim::simulate(tandem::testing::drive600(imu::ImuGrade::kAutomotive, 7, true));
    EXPECT_TRUE(r.ok());
    return std::move(r).value();
  }();
  return out;
}

class RtsEquality : public ::testing::TestWithParam<Case> {};

TEST_P(RtsEquality, MatchesThePerStepRtsAtEveryEpoch) {
  const Case c = GetParam();
  const sim::SimOutput& o = drive();
  EkfOptions opt;
  opt.mode = c.mode;
  opt.noise = imu::noisePreset(imu::ImuGrade::kAutomotive);
  opt.p_b_a_b = Eigen::Vector3d(1.72, 0.30, -1.49);
  opt.nhc = c.nhc;
  FullState start;
  start.nav = o.truth.front();
  start.nav.p_llh.z() += 0.3;
  const StateMatrix P0 = initialCovariance(Eigen::Vector3d::Constant(0.5), Eigen::Vector3d::Constant(0.1),
                                           Eigen::Vector3d::Constant(0.01), opt.noise);
  Ekf filter(start, P0, opt);
  const bool feedback = c.mode == EkfOptions::Mode::kFeedback;
  reference::ReferenceRts reference(filter, opt.noise, feedback);
  RtsRecorder recorder(filter, opt.noise, feedback, c.with_log ? &o.imu_measured : nullptr);
  ObserverFanout both({&reference, &recorder});
  const FilterRunSummary summary = runFilter(o.imu_measured, o.gnss, filter, both);
  ASSERT_FALSE(summary.failed);

  const std::vector<SmoothedEpoch> expected = reference.smooth();
  std::size_t n = 0, failed = 0;
  double worst_pos = 0.0, worst_vel = 0.0, worst_att = 0.0, worst_sensor = 0.0, worst_cov = 0.0;
  double moving_cov = 0.0, moving_pos = 0.0;  // after the first 60 s (static start, then the first turn)
  const Timestamp moving = o.truth.front().t.plusSeconds(60.0);
  recorder.smooth(
      [&](const SmoothedEpoch& e) {
        EXPECT_LT(n, expected.size());
        if (n >= expected.size()) return false;
        const SmoothedEpoch& r = expected[n++];
        EXPECT_EQ(e.state.nav.t, r.state.nav.t);
        const StateVector d = stateDifference(e.state, r.state);
        worst_pos = std::max(worst_pos, d.segment<3>(kPos).norm());
        worst_vel = std::max(worst_vel, d.segment<3>(kVel).norm());
        worst_att = std::max(worst_att, d.segment<3>(kAtt).norm());
        // Sensor errors relative to their std.
        const Eigen::Matrix<double, kSensorDim, 1> sd = r.sensor_var.cwiseSqrt();
        worst_sensor = std::max(worst_sensor, d.tail<kSensorDim>().cwiseQuotient(sd).cwiseAbs().maxCoeff());
        // Covariances relative to sqrt(P_ii P_jj).
        const Eigen::Matrix<double, kNavDim, 1> s = r.P_nav.diagonal().cwiseSqrt();
        const Eigen::Matrix<double, kNavDim, kNavDim> scale = s * s.transpose();
        worst_cov = std::max(worst_cov, (e.P_nav - r.P_nav).cwiseQuotient(scale).cwiseAbs().maxCoeff());
        worst_cov = std::max(worst_cov, ((e.sensor_var - r.sensor_var).cwiseQuotient(r.sensor_var)).cwiseAbs().maxCoeff());
        if (moving < e.state.nav.t) {
          moving_pos = std::max(moving_pos, d.segment<3>(kPos).norm());
          moving_cov = std::max(moving_cov, (e.P_nav - r.P_nav).cwiseQuotient(scale).cwiseAbs().maxCoeff());
        }
        return true;
      },
      &failed);
  EXPECT_EQ(n, expected.size());
  EXPECT_EQ(n, summary.outputs);
  EXPECT_EQ(failed, 0u);
  std::printf("%s%s%s: %zu epochs; largest differences: position %.2e m, velocity %.2e m/s, attitude %.2e rad, "
              "sensors %.2e std, covariance %.2e (relative); after 60 s: position %.2e m, covariance %.2e\n",
              feedback ? "feedback" : "feed-forward", c.nhc ? " + NHC" : "", c.with_log ? ", steps from the log" : "",
              n, worst_pos, worst_vel, worst_att, worst_sensor, worst_cov, moving_pos, moving_cov);
  // Both forms solve with the prior covariance, whose condition number is ~1e12-1e13 while the
  // vehicle stands (yaw and the biases unobservable): round-off there reaches ~1e-7 of the
  // covariance (the first 60 s); once moving, ~1e-8. (Until the segment product's aliasing was
  // fixed, 2026-12-21, the differences were 7e-7 m and 3e-3 of the covariance.)
  EXPECT_LT(worst_pos, 2e-8);
  EXPECT_LT(worst_vel, 1e-10);
  EXPECT_LT(worst_att, 1e-12);
  EXPECT_LT(worst_sensor, 1e-8);
  EXPECT_LT(worst_cov, 2e-6);
  EXPECT_LT(moving_pos, 2e-8);
  EXPECT_LT(moving_cov, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Modes, RtsEquality,
                         ::testing::Values(Case{EkfOptions::Mode::kFeedback, false, true},
                                           Case{EkfOptions::Mode::kFeedback, false, false},
                                           Case{EkfOptions::Mode::kFeedforward, false, true},
                                           Case{EkfOptions::Mode::kFeedback, true, true}));

TEST(RtsStreaming, StopsWhenTheSinkSaysSo) {
  const sim::SimOutput& o = drive();
  EkfOptions opt;
  opt.noise = imu::noisePreset(imu::ImuGrade::kAutomotive);
  FullState start;
  start.nav = o.truth.front();
  Ekf filter(start, initialCovariance(Eigen::Vector3d::Constant(0.5), Eigen::Vector3d::Constant(0.1),
                                      Eigen::Vector3d::Constant(0.01), opt.noise),
             opt);
  RtsRecorder recorder(filter, opt.noise, true, &o.imu_measured);
  runFilter(o.imu_measured, o.gnss, filter, recorder);
  // The segments after the first are smoothed two at a time (the odd ones on a second thread, rts.cpp):
  // a stop anywhere, in either thread's segment, gives exactly the epochs before it, in time order,
  // equal to the full run's.
  const std::vector<SmoothedEpoch> all = recorder.smooth();
  ASSERT_GT(all.size(), 3000u);
  for (const std::size_t stop : {std::size_t{1}, std::size_t{1000}, std::size_t{1700}, all.size() / 2 + 77,
                                 all.size() - 1}) {
    std::size_t n = 0;
    Timestamp last;
    recorder.smooth([&](const SmoothedEpoch& e) {
      if (n > 0) {
        EXPECT_LT(last, e.state.nav.t);  // time order
      }
      last = e.state.nav.t;
      EXPECT_EQ(e.state.nav.t, all[n].state.nav.t);
      EXPECT_EQ(e.P_nav, all[n].P_nav);
      EXPECT_EQ(e.state.nav.p_llh, all[n].state.nav.p_llh);
      return ++n < stop;
    });
    EXPECT_EQ(n, stop);
  }
}

}  // namespace
}  // namespace tandem::ekf
