// The window started at a static start before its heading is known (SmootherOptions::
// window_heading_fix): levelled, its yaw anywhere with an open std, its nodes held until the heading
// estimator's epoch, then turned to that heading. After the fix it is the window started
// from the true state at the static start, whatever yaw it began with, and it writes no row before the fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "smoother_support.h"
#include "tandem/core/rotation.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

constexpr double kFixAfterS = 30.0;  // the static 20 s, then 10 s of motion

sim::SimOutput driveWithStaticStart() {
  using units::degToRad;
  sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 11, false);
  s.segments = {sim::staticFor(20), sim::accelerateTo(12, 10), sim::cruise(20), sim::turn(degToRad(90), 8, degToRad(2)),
                sim::cruise(20), sim::turn(degToRad(-120), 10, degToRad(-2)), sim::cruise(30), sim::stop(8)};
  s.gnss.outages = {{75.0, 95.0}};
  auto r = sim::simulate(s);
  TANDEM_ASSERT(r.ok(), "driveWithStaticStart");
  return std::move(r).value();
}

std::size_t firstAtOrAfter(const sim::SimOutput& sim, Timestamp t) {
  std::size_t k = 0;
  while (k < sim.truth.size() && sim.truth[k].t < t) ++k;
  return k;
}

// The largest squared causal yaw error over its variance from `from` on.
double worstYawNees(const testing::Trajectory& rt, const sim::SimOutput& sim, Timestamp from) {
  double worst = 0.0;
  for (std::size_t k = 0; k < rt.nav.size(); ++k) {
    if (rt.nav[k].t < from) continue;
    const NavState& truth = sim.truth[firstAtOrAfter(sim, rt.nav[k].t)];
    const double e = wrapPi(eulerFromQuat(rt.nav[k].q_n_b).z() - eulerFromQuat(truth.q_n_b).z());
    worst = std::max(worst, e * e / rt.var[k][ekf::kAtt + 2]);
  }
  return worst;
}

TEST(WindowHeadingFix, AStaticStartWithAnyYawIsTheTrueStart) {
  const sim::SimOutput sim = driveWithStaticStart();
  const SmootherOptions base = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  const Timestamp t_fix = sim.truth.front().t.plusSeconds(kFixAfterS);
  const NavState& at_fix = sim.truth[firstAtOrAfter(sim, t_fix)];
  ASSERT_EQ(at_fix.t, t_fix);
  const std::vector<std::pair<double, double>> not_aided = {{0.0, kFixAfterS}, {75.0, 95.0}};

  // Reference: the window from the true state at the static start (a small error, as driveStart).
  testing::Trajectory ref_lag, ref_rt;
  const WindowStats ref = runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                    testing::initialCovariance(base.noise), base, testing::collectInto(ref_lag),
                                    testing::collectInto(ref_rt));
  ASSERT_TRUE(ref.failure.empty()) << ref.failure;
  const double ref_outage = testing::scoreOutage(ref_lag, sim, 75.0, 95.0).max_error;
  const double ref_rms = testing::horizontalRmsOutside(ref_lag.nav, sim, not_aided);
  const double ref_yaw_nees = worstYawNees(ref_rt, sim, t_fix.plusSeconds(5.0));

  ekf::StateMatrix P0 = testing::initialCovariance(base.noise);
  P0(ekf::kAtt + 2, ekf::kAtt + 2) = units::kPi * units::kPi / 3.0;  // a uniform heading's variance
  SmootherOptions o = base;
  o.window_heading_fix = SmootherOptions::HeadingFix{t_fix, eulerFromQuat(at_fix.q_n_b).z() + 2.0 * units::kDegToRad};
  for (const double yaw_error_deg : {0.0, 150.0, -100.0, 180.0}) {
    // Levelled at rest at the start, the yaw off by yaw_error_deg; the fix (the heading
    // estimator's) 2 deg off the truth.
    const ins::FullState at_start =
        testing::perturbedStart(sim.truth.front(), Eigen::Vector3d(0.05, -0.05, 0.1),
                                Eigen::Vector3d(0.1, -0.1, yaw_error_deg) * units::kDegToRad);
    testing::Trajectory lag, rt;
    const WindowStats st = runWindow(sim.imu_measured, sim.gnss, at_start, P0, o, testing::collectInto(lag),
                                     testing::collectInto(rt));
    ASSERT_TRUE(st.failure.empty()) << st.failure;
    // No row before the fix; from there the reference's rows.
    ASSERT_FALSE(lag.nav.empty() || rt.nav.empty());
    EXPECT_GE(lag.nav.front().t, t_fix);
    EXPECT_GE(rt.nav.front().t, t_fix);
    EXPECT_EQ(lag.nav.back().t, ref_lag.nav.back().t);
    EXPECT_EQ(lag.nav.size(), static_cast<std::size_t>(std::count_if(ref_lag.nav.begin(), ref_lag.nav.end(),
                                                                    [&](const NavState& s) { return s.t >= t_fix; })));
    const double outage = testing::scoreOutage(lag, sim, 75.0, 95.0).max_error;
    const double rms = testing::horizontalRmsOutside(lag.nav, sim, not_aided);
    const double yaw_nees = worstYawNees(rt, sim, t_fix.plusSeconds(5.0));
    std::printf("yaw off %+.0f deg: outage max %.3f m (true start %.3f), aided RMS %.4f m (%.4f), worst causal "
                "yaw error^2/var from 5 s after the fix %.2f (%.2f)\n",
                yaw_error_deg, outage, ref_outage, rms, ref_rms, yaw_nees, ref_yaw_nees);
    // Measured (seed 11): 0.111-0.113 m against 0.112, RMS 0.014 against 0.015, yaw 10.8-11.5
    // against the reference's own (the window's causal yaw variance is optimistic in the turns).
    EXPECT_LT(std::abs(outage - ref_outage), 0.1 * ref_outage);
    EXPECT_LT(rms, 1.1 * ref_rms);
    EXPECT_LT(yaw_nees, 1.2 * ref_yaw_nees + 1.0);
  }
}

}  // namespace
}  // namespace tandem::smoother
