// Truth consistency: the controls follow their profiles, the attitude is the
// Euler construction, the position is the integral of the velocity, and the
// sensed rates agree with an independent ECEF derivation by finite differences.
#include "tandem/sim/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"
#include "tandem/sim/truth_integrator.h"

namespace tandem::sim {
namespace {

using units::degToRad;

Scenario drive(bool vibration) {
  Scenario s;
  s.start = Timestamp::fromSeconds(3000.0);
  s.p0_llh = Eigen::Vector3d(degToRad(52.0), degToRad(-1.3), 120.0);
  s.initial_yaw = degToRad(-170.0);
  s.gnss.enabled = false;
  s.segments = {staticFor(1),
                accelerateTo(20, 4),
                turn(degToRad(120), 6, degToRad(4)),
                climbTo(degToRad(6), 3),
                cruise(2),
                turn(degToRad(-80), 4, degToRad(-3)),
                climbTo(0, 3),
                stop(5)};
  if (vibration) {
    Vibration v;
    v.angular_amplitude = Eigen::Vector3d(0.1, 0.08, 0.03) * units::kDegToRad;
    v.angular_frequency_hz = 9.0;
    v.linear_amplitude = Eigen::Vector3d(0.001, 0.002, 0.003);
    v.linear_frequency_hz = 7.0;
    s.vibration = v;
  }
  return s;
}

// drive(true) with a mounted, swaying IMU and the vibration scaled with the speed.
Scenario mountedDrive() {
  Scenario s = drive(true);
  s.vibration->speed_ref = 15.0;
  ImuMounting m;
  m.rpy = Eigen::Vector3d(degToRad(20), degToRad(-35), degToRad(135));
  m.yaw_sway_amplitude = degToRad(15);
  m.yaw_sway_period = 3.0;
  m.sway_speed_ref = 10.0;
  s.mounting = m;
  return s;
}

TEST(Trajectory, ControlsReachTheirSegmentTargets) {
  const Trajectory t(drive(false));
  EXPECT_DOUBLE_EQ(t.duration(), 28.0);
  const Motion after_accel = t.motionAt(5.0);
  EXPECT_NEAR(after_accel.v_eb_n.norm(), 20.0, 1e-12);
  EXPECT_NEAR(after_accel.a_eb_n.norm(), 0.0, 1e-12);
  const Motion mid_turn = t.motionAt(8.0);
  EXPECT_NEAR(mid_turn.rpy.x(), degToRad(4), 1e-15);  // bank peaks mid-turn
  EXPECT_NEAR(mid_turn.rpy.z(), degToRad(-170 + 60), 1e-12);
  const Motion after_turn = t.motionAt(11.0);
  EXPECT_NEAR(after_turn.rpy.x(), 0.0, 1e-15);
  EXPECT_NEAR(wrapPi(after_turn.rpy.z() - degToRad(-50)), 0.0, 1e-12);
  EXPECT_NEAR(after_turn.w_nb_b.norm(), 0.0, 1e-15);
  const Motion climbing = t.motionAt(14.0);
  EXPECT_NEAR(climbing.rpy.y(), degToRad(6), 1e-12);
  EXPECT_NEAR(climbing.v_eb_n.z(), -20.0 * std::sin(degToRad(6)), 1e-12);
  // Velocity along body x without vibration.
  for (double tau : {3.0, 7.3, 12.5, 16.1, 20.9}) {
    const Motion m = t.motionAt(tau);
    const Eigen::Vector3d v_b = m.R_n_b.transpose() * m.v_eb_n;
    EXPECT_NEAR(v_b.y(), 0.0, 1e-12);
    EXPECT_NEAR(v_b.z(), 0.0, 1e-12);
  }
  const Motion end = t.motionAt(28.0);
  EXPECT_NEAR(end.v_eb_n.norm(), 0.0, 1e-12);
}

TEST(Trajectory, AttitudeIsTheEulerConstruction) {
  const Scenario s = drive(true);
  const SimOutput out = simulate(s).value();
  const Trajectory t(s);
  for (std::size_t k = 0; k < out.truth.size(); k += 97) {
    const double tau = secondsBetween(s.start, out.truth[k].t);
    const Eigen::Vector3d rpy = t.motionAt(tau).rpy;
    const Eigen::Quaterniond q_expected = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
    EXPECT_LT(q_expected.angularDistance(out.truth[k].q_n_b), 1e-14) << "tau " << tau;
    EXPECT_LT((t.motionAt(tau).R_n_b - q_expected.toRotationMatrix()).norm(), 1e-15);
  }
}

// Per IMU interval: the curvilinear displacement of the truth position equals
// Simpson's rule on the truth velocity (exact to O(dt^5)).
TEST(Trajectory, PositionIsTheIntegralOfTheVelocity) {
  const Scenario s = drive(true);
  const SimOutput out = simulate(s).value();
  const Trajectory t(s);
  double worst = 0.0;
  for (std::size_t k = 1; k < out.truth.size(); ++k) {
    const NavState& a = out.truth[k - 1];
    const NavState& b = out.truth[k];
    const double dt = secondsBetween(a.t, b.t);
    const double tau_mid = secondsBetween(s.start, a.t) + 0.5 * dt;
    const Eigen::Vector3d simpson =
        (a.v_eb_n + 4.0 * t.motionAt(tau_mid).v_eb_n + b.v_eb_n) * dt / 6.0;
    const Eigen::Vector3d mid = 0.5 * (a.p_llh + b.p_llh);
    const Eigen::Vector3d dr_n = (b.p_llh - a.p_llh).cwiseQuotient(geodesy::llhPerNed(mid));
    worst = std::max(worst, (dr_n - simpson).norm());
  }
  EXPECT_LT(worst, 5e-9);
}

// Independent check of w_ib^b, f_ib^b and the position ODE in ECEF:
//   v^e = R_e_n v_n = d r^e / dt,   w_ib^b = w_eb^b + R_b_e w_ie^e,
//   f_ib^b = R_b_e (d v^e / dt - g^e + 2 w_ie^e x v^e)      (Groves 2013, Sect. 5.3)
// with central differences over +-h around tau, the truth integrated to each point.
// Truncation of the differences: h^2/6 times the third derivative of the
// attitude and of the velocity; rounding: ~1e-9 m / 2h on the ECEF position.
struct EcefTolerance {
  std::int64_t h_ns;
  double velocity, w, f;
};

void checkAgainstEcef(const Scenario& s, const EcefTolerance& tol) {
  const Trajectory trajectory(s);
  const std::int64_t kH = tol.h_ns;
  const double h = static_cast<double>(kH) * 1e-9;
  const Eigen::Vector3d w_ie_e(0.0, 0.0, geodesy::kEarthRate);
  for (double tau_s : {0.5, 2.7, 6.1, 8.0, 11.5, 13.9, 17.2, 20.05, 24.4}) {
    const std::int64_t tau_ns = static_cast<std::int64_t>(tau_s * 1e9);
    TruthIntegrator integrator(trajectory, s.p0_llh, defaultMaxStep(s, trajectory));
    TruthSample at[3];
    for (int i = 0; i < 3; ++i) {
      integrator.advanceTo(tau_ns + (i - 1) * kH);
      at[i] = integrator.sample(s.start);
    }
    Eigen::Vector3d r_e[3], v_e[3];
    Eigen::Matrix3d R_e_b[3];
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& p = at[i].state.p_llh;
      const Eigen::Matrix3d R_e_n = geodesy::rotationEcefFromNed(p.x(), p.y());
      r_e[i] = geodesy::llhToEcef(p);
      v_e[i] = R_e_n * at[i].state.v_eb_n;
      R_e_b[i] = R_e_n * at[i].state.q_n_b.toRotationMatrix();
    }
    EXPECT_LT(((r_e[2] - r_e[0]) / (2 * h) - v_e[1]).norm(), tol.velocity) << "tau " << tau_s;
    const Eigen::Matrix3d R_b_e = R_e_b[1].transpose();
    const Eigen::Vector3d w_eb_b = rotLog(R_e_b[0].transpose() * R_e_b[2]) / (2 * h);
    EXPECT_LT((w_eb_b + R_b_e * w_ie_e - at[1].w_ib_b).norm(), tol.w) << "tau " << tau_s;
    const Eigen::Vector3d& p = at[1].state.p_llh;
    const Eigen::Vector3d g_e =
        geodesy::rotationEcefFromNed(p.x(), p.y()) * geodesy::normalGravityNed(p.x(), p.z());
    const Eigen::Vector3d a_e = (v_e[2] - v_e[0]) / (2 * h);
    const Eigen::Vector3d f_b = R_b_e * (a_e - g_e + 2.0 * w_ie_e.cross(v_e[1]));
    EXPECT_LT((f_b - at[1].f_ib_b).norm(), tol.f) << "tau " << tau_s;
  }
}

// The transport-rate terms are ~6e-5 m/s^2 and ~3e-6 rad/s here, the Coriolis
// term ~3e-3 m/s^2: each is far above the tolerance.
TEST(Trajectory, SensedRatesAgreeWithAnEcefDerivation) {
  checkAgainstEcef(drive(false), {100000, 2e-5, 1e-9, 1e-7});
}

TEST(Trajectory, SensedRatesAgreeWithAnEcefDerivationUnderVibration) {
  // Third derivatives A (2 pi f)^3 ~ 300 rad/s^3 and A (2 pi f)^4 ~ 1e4 m/s^4:
  // a 10 us step keeps the truncation at 5e-9 rad/s and 2e-7 m/s^2.
  checkAgainstEcef(drive(true), {10000, 2e-4, 2e-8, 5e-7});
}

TEST(Trajectory, SensedRatesAgreeWithAnEcefDerivationWithAMountedSwayingImu) {
  checkAgainstEcef(mountedDrive(), {10000, 2e-4, 2e-8, 5e-7});
}

// R_n_b = R_n_v Rz(sway) R_v_b0, and nothing moves while the vehicle stands
// when the sway and the vibration scale with the speed.
TEST(Trajectory, MountingComposesWithTheVehicleAttitude) {
  const Scenario s = mountedDrive();
  const Trajectory t(s);
  const Eigen::Matrix3d R_v_b0 = dcmFromEuler(s.mounting->rpy);
  for (double tau : {0.5, 3.3, 7.9, 15.2}) {
    const Motion m = t.motionAt(tau);
    const Eigen::Matrix3d R_n_v = dcmFromEuler(m.rpy);
    const Eigen::Matrix3d R_v_b = R_n_v.transpose() * m.R_n_b;
    // The sway is about the vehicle's z axis only: R_v_b R_v_b0^T is a pure yaw.
    const Eigen::Matrix3d sway = R_v_b * R_v_b0.transpose();
    EXPECT_NEAR(sway(2, 2), 1.0, 1e-15) << tau;
    EXPECT_LT((Trajectory::attitude(m).toRotationMatrix() - m.R_n_b).norm(), 1e-15) << tau;
  }
  EXPECT_TRUE(t.isStationary(0.5));  // the static first second
  const Motion a = t.motionAt(0.2), b = t.motionAt(0.9);
  EXPECT_EQ(a.R_n_b, b.R_n_b);
  EXPECT_EQ(a.w_nb_b, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace tandem::sim
