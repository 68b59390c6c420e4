// Exactness of the simulated IMU increments: the static closed form, and an
// independent, much finer integration of the same kinematics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"
#include "tandem/sim/trajectory.h"

namespace tandem::sim {
namespace {

using units::degToRad;

Scenario scenarioAt(double lat_deg, double lon_deg, double h, double yaw_deg) {
  Scenario s;
  s.start = Timestamp::fromSeconds(250000.0);
  s.p0_llh = Eigen::Vector3d(degToRad(lat_deg), degToRad(lon_deg), h);
  s.initial_yaw = degToRad(yaw_deg);
  s.imu_rate_hz = 200.0;
  s.gnss.enabled = false;
  return s;
}

TEST(Increments, StaticEqualsEarthRateAndGravity) {
  Scenario s = scenarioAt(45.0, 7.7, 300.0, 30.0);
  s.segments = {staticFor(20.0)};
  const SimOutput out = simulate(s).value();
  ASSERT_EQ(out.imu_true.size(), 4000u);
  const Eigen::Matrix3d R_b_n =
      quatFromEuler(Eigen::Vector3d(0, 0, degToRad(30.0))).toRotationMatrix().transpose();
  const Eigen::Vector3d w_ib_b = R_b_n * geodesy::earthRateNed(s.p0_llh.x());
  const Eigen::Vector3d f_ib_b = -R_b_n * geodesy::normalGravityNed(s.p0_llh.x(), s.p0_llh.z());
  for (const imu::ImuSample& sample : out.imu_true) {
    ASSERT_EQ(sample.dt, 0.005);
    EXPECT_LT((sample.dtheta_b - w_ib_b * sample.dt).norm(), 1e-15 * (w_ib_b * sample.dt).norm());
    EXPECT_LT((sample.dv_b - f_ib_b * sample.dt).norm(), 1e-15 * (f_ib_b * sample.dt).norm());
  }
  // Nothing moves.
  EXPECT_EQ(out.truth.back().p_llh, out.truth.front().p_llh);
  EXPECT_EQ(out.truth.back().v_eb_n, Eigen::Vector3d::Zero());
  EXPECT_EQ(out.imu_measured.back().dtheta_b, out.imu_true.back().dtheta_b);
}

// An independent integrator: plain RK4 with `sub_steps` equal steps on every
// piece of an IMU interval between segment boundaries (where the bank's angular
// acceleration jumps), no stationary shortcut, from the same kinematics.
struct Reference {
  imu::ImuLog increments;
  std::vector<Eigen::Vector3d> positions;
};

Reference referenceIncrements(const Scenario& s, std::size_t count, int sub_steps) {
  const Trajectory trajectory(s);
  const double dt = 1.0 / s.imu_rate_hz;
  Reference ref;
  Eigen::Vector3d p = s.p0_llh;
  Eigen::Vector3d lost = Eigen::Vector3d::Zero();  // Kahan summation of the position
  const auto deriv = [&](double tau, const Eigen::Vector3d& y, SensorRates* rates) {
    const Motion m = trajectory.motionAt(tau);
    *rates = Trajectory::sensorRates(m, y);
    return Trajectory::llhRate(y, m.v_eb_n);
  };
  for (std::size_t k = 0; k < count; ++k) {
    // Offsets into the interval, so the pieces add up to dt exactly.
    const double t0 = static_cast<double>(k) * dt;
    std::vector<double> cuts = {0.0};
    for (double b : trajectory.boundaries()) {
      if (b - t0 > 1e-12 && b - t0 < dt - 1e-12) cuts.push_back(b - t0);
    }
    cuts.push_back(dt);
    imu::ImuSample sample;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double h = (cuts[c + 1] - cuts[c]) / sub_steps;
      for (int i = 0; i < sub_steps; ++i) {
        const double tau = t0 + cuts[c] + i * h;
        SensorRates r1, r2, r3, r4;
        const Eigen::Vector3d k1 = deriv(tau, p, &r1);
        const Eigen::Vector3d k2 = deriv(tau + h / 2, p + h / 2 * k1, &r2);
        const Eigen::Vector3d k3 = deriv(tau + h / 2, p + h / 2 * k2, &r3);
        const Eigen::Vector3d k4 = deriv(tau + h, p + h * k3, &r4);
        const Eigen::Vector3d dp = h / 6 * (k1 + 2 * k2 + 2 * k3 + k4) - lost;
        const Eigen::Vector3d sum = p + dp;
        lost = (sum - p) - dp;
        p = sum;
        sample.dtheta_b += h / 6 * (r1.w_ib_b + 2 * r2.w_ib_b + 2 * r3.w_ib_b + r4.w_ib_b);
        sample.dv_b += h / 6 * (r1.f_ib_b + 2 * r2.f_ib_b + 2 * r3.f_ib_b + r4.f_ib_b);
      }
    }
    ref.increments.push_back(sample);
    ref.positions.push_back(p);
  }
  return ref;
}

struct MaxDifference {
  double dtheta = 0.0, dv = 0.0, position = 0.0;
};

MaxDifference compareWithReference(const Scenario& s, int sub_steps) {
  const SimOutput out = simulate(s).value();
  const Reference ref = referenceIncrements(s, out.imu_true.size(), sub_steps);
  MaxDifference d;
  for (std::size_t k = 0; k < out.imu_true.size(); ++k) {
    d.dtheta = std::max(d.dtheta, (out.imu_true[k].dtheta_b - ref.increments[k].dtheta_b).norm());
    d.dv = std::max(d.dv, (out.imu_true[k].dv_b - ref.increments[k].dv_b).norm());
    d.position = std::max(
        d.position, geodesy::nedFromLlhDelta(ref.positions[k], out.truth[k + 1].p_llh).norm());
  }
  std::printf("[increments] %s vs %d-sub-step RK4: dtheta %.2e rad, dv %.2e m/s, position %.2e m\n",
              s.name.c_str(), sub_steps, d.dtheta, d.dv, d.position);
  return d;
}

TEST(Increments, MatchAFinerIndependentIntegrationOnATurningDrive) {
  Scenario s = scenarioAt(30.5, 114.3, 20.0, 10.0);
  s.name = "turning_drive";
  s.segments = {staticFor(2),
                accelerateTo(18, 6),
                turn(degToRad(90), 5, degToRad(3)),
                climbTo(degToRad(4), 4),
                turn(degToRad(-135), 6, degToRad(-4)),
                climbTo(0, 4),
                accelerateTo(8, 4),
                turn(degToRad(200), 7, degToRad(2)),
                stop(5),
                staticFor(1.3)};
  // Measured: 1.3e-17 rad, 1.1e-16 m/s, 7e-15 m.
  const MaxDifference d = compareWithReference(s, 64);
  EXPECT_LT(d.dtheta, 1e-14);
  EXPECT_LT(d.dv, 1e-13);
  EXPECT_LT(d.position, 1e-11);
}

// Segment boundaries inside IMU intervals: the bank's angular acceleration
// jumps there (w_nb^b is only C^0), so the simulator splits its sub-steps at
// them. Without the split this case is off by 3e-9 rad.
TEST(Increments, MatchAFinerIndependentIntegrationWithOffGridBoundaries) {
  Scenario s = scenarioAt(64.1, -21.9, 40.0, 200.0);
  s.name = "off_grid_boundaries";
  s.segments = {staticFor(0.3021),
                accelerateTo(16, 2.0017),
                turn(degToRad(100), 1.9913, degToRad(8)),
                climbTo(degToRad(-5), 1.0061),
                turn(degToRad(-120), 2.4987, degToRad(-9)),
                stop(2.0029)};
  const MaxDifference d = compareWithReference(s, 256);
  EXPECT_LT(d.dtheta, 1e-14);
  EXPECT_LT(d.dv, 1e-13);
  EXPECT_LT(d.position, 1e-11);
}

TEST(Increments, MatchAFinerIndependentIntegrationWithVibration) {
  Scenario s = scenarioAt(-20.0, -47.0, 800.0, -100.0);
  s.name = "vibrating_drive";
  s.segments = {accelerateTo(12, 5), turn(degToRad(-70), 4, degToRad(-3)), cruise(3)};
  Vibration v;
  v.angular_amplitude = Eigen::Vector3d(0.05, 0.05, 0.02) * units::kDegToRad;
  v.angular_frequency_hz = 12.0;
  v.linear_amplitude = Eigen::Vector3d(0.0005, 0.0005, 0.002);
  v.linear_frequency_hz = 15.0;
  s.vibration = v;
  // The simulator takes 512 sub-steps per vibration period here (~40 per IMU
  // interval); the reference 256 per interval. dv ~ 0.09 m/s per interval.
  const MaxDifference d = compareWithReference(s, 256);
  EXPECT_LT(d.dtheta, 1e-14);
  EXPECT_LT(d.dv, 1e-12);
  EXPECT_LT(d.position, 1e-11);
}

// The IMU mounted at a constant ZYX rotation from the vehicle frame: the
// increments are those of the IMU frame, still exact.
TEST(Increments, MatchAFinerIndependentIntegrationWithAMountedImu) {
  Scenario s = scenarioAt(48.1, 11.6, 520.0, 35.0);
  s.name = "mounted_drive";
  s.segments = {staticFor(1.5), accelerateTo(14, 4), turn(degToRad(90), 4, degToRad(3)),
                climbTo(degToRad(3), 3), turn(degToRad(-135), 5, degToRad(-4)), stop(4)};
  ImuMounting mounting;
  mounting.rpy = Eigen::Vector3d(degToRad(4), degToRad(-7), degToRad(90));
  s.mounting = mounting;
  // Measured: 8e-18 rad, 1.1e-16 m/s, 1.2e-10 m (one ulp of the longitude, 0.2 rad, here).
  const MaxDifference d = compareWithReference(s, 64);
  EXPECT_LT(d.dtheta, 1e-14);
  EXPECT_LT(d.dv, 1e-13);
  EXPECT_LT(d.position, 5e-10);
}

// A handheld device: a yaw sway about the vehicle's vertical on top of the
// mounting, and a step vibration, both scaled with the walking speed.
TEST(Increments, MatchAFinerIndependentIntegrationWithASwayingImu) {
  Scenario s = scenarioAt(30.5, 114.3, 20.0, -60.0);
  s.name = "swaying_walk";
  s.imu_rate_hz = 100.0;
  s.segments = {staticFor(1.0), accelerateTo(1.3, 2), turn(degToRad(90), 2.5),
                cruise(3), turn(degToRad(-90), 2), stop(2), staticFor(0.5)};
  ImuMounting mounting;
  mounting.rpy = Eigen::Vector3d(degToRad(-10), degToRad(25), degToRad(30));
  mounting.yaw_sway_amplitude = degToRad(10);
  mounting.yaw_sway_period = 4.0;
  mounting.sway_speed_ref = 1.3;
  s.mounting = mounting;
  Vibration v;
  v.angular_amplitude = Eigen::Vector3d(2.0, 1.0, 2.0) * units::kDegToRad;
  v.angular_frequency_hz = 2.0;
  v.linear_amplitude = Eigen::Vector3d(0.0, 0.0, 0.03);
  v.linear_frequency_hz = 2.0;
  v.speed_ref = 1.3;
  s.vibration = v;
  // ~10 simulator sub-steps per interval against the reference's 256; the
  // increments are ~4e-3 rad and ~0.1 m/s. Measured: 4.0e-14 rad (1e-11
  // relative), 3.2e-13 m/s (3e-12 relative), 1.9e-13 m.
  const MaxDifference d = compareWithReference(s, 256);
  EXPECT_LT(d.dtheta, 1e-13);
  EXPECT_LT(d.dv, 1e-12);
  EXPECT_LT(d.position, 1e-11);
}

}  // namespace
}  // namespace tandem::sim
