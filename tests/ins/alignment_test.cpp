#include "tandem/ins/alignment.h"

#include <gtest/gtest.h>

#include "tandem/core/perturbation.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/imu/imu_model.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"

namespace tandem::ins {
namespace {

using units::degToRad;
using units::radToDeg;

sim::Scenario staticThenDrive(double lat_deg, double yaw_deg, bool drive) {
  sim::Scenario s;
  s.seed = 5;
  s.start = Timestamp::fromSeconds(5000.0);
  s.p0_llh = Eigen::Vector3d(degToRad(lat_deg), degToRad(-105.0), 1600.0);
  s.initial_yaw = degToRad(yaw_deg);
  s.imu_rate_hz = 100.0;
  s.segments = {sim::staticFor(60)};
  if (drive) {
    s.segments.push_back(sim::accelerateTo(10, 8));
    s.segments.push_back(sim::turn(degToRad(60), 6, degToRad(1)));
    s.segments.push_back(sim::cruise(10));
  }
  s.gnss.rate_hz = 4.0;
  s.gnss.p_b_a_b = Eigen::Vector3d(0.5, 0.2, -1.0);
  s.gnss.pos_std_n = Eigen::Vector3d::Constant(1e-6);
  s.gnss.vel_std_n = Eigen::Vector3d::Constant(1e-6);
  return s;
}

TEST(Levelling, RecoversRollAndPitchFromGravity) {
  for (double roll_deg : {-20.0, 0.0, 5.0, 170.0}) {
    const Eigen::Vector3d rpy(degToRad(roll_deg), degToRad(-7.0), degToRad(123.0));
    const Eigen::Vector3d f_b = -(quatFromEuler(rpy).conjugate() * Eigen::Vector3d(0, 0, 9.8));
    const Eigen::Vector2d level = levelFromSpecificForce(f_b);
    EXPECT_NEAR(wrapPi(level.x() - rpy.x()), 0.0, 1e-12);
    EXPECT_NEAR(level.y(), rpy.y(), 1e-12);
  }
}

TEST(Gyrocompass, NoiseFreeStaticGivesTheTrueHeading) {
  for (double yaw_deg : {-170.0, -45.0, 10.0, 135.0}) {
    auto sim = sim::simulate(staticThenDrive(40.0, yaw_deg, false));
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    AlignmentOptions o;
    o.method = AlignmentOptions::Method::kStatic;
    o.gyrocompass = true;
    o.p_b_a_b = Eigen::Vector3d(0.5, 0.2, -1.0);
    auto a = align(sim.value().imu_measured, sim.value().gnss, o);
    ASSERT_TRUE(a.ok()) << a.error().message;
    const Eigen::Vector3d rpy = eulerFromQuat(a.value().state.q_n_b);
    // Levelling takes the plumb line as the ellipsoid normal; at h = 1600 m normal
    // gravity's north component (-8e-9 h sin 2L) tilts it by 1.3e-6 rad = 7e-5 deg.
    EXPECT_NEAR(radToDeg(wrapPi(rpy.z() - degToRad(yaw_deg))), 0.0, 2e-4) << yaw_deg;
    EXPECT_NEAR(radToDeg(rpy.x()), 0.0, 1e-4);
    EXPECT_NEAR(radToDeg(rpy.y()), 0.0, 1e-4);
    // Position: the antenna moved back to the IMU with the lever arm.
    EXPECT_LT(geodesy::nedFromLlhExact(sim.value().truth.front().p_llh, a.value().state.p_llh).norm(), 1e-4);
  }
}

TEST(TrackAlignment, HeadingFromGnssVelocityAfterStaticLevelling) {
  for (double yaw_deg : {-150.0, 30.0, 100.0}) {
    auto sim = sim::simulate(staticThenDrive(40.0, yaw_deg, true));
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    const sim::SimOutput& o = sim.value();
    AlignmentOptions opt;
    opt.method = AlignmentOptions::Method::kTrack;
    opt.min_speed = 3.0;
    opt.p_b_a_b = Eigen::Vector3d(0.5, 0.2, -1.0);
    auto a = align(o.imu_measured, o.gnss, opt);
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_GT(a.value().static_duration, 55.0);
    // Compare with the truth at the alignment epoch.
    const NavState* truth = nullptr;
    for (const NavState& s : o.truth) {
      if (s.t == a.value().state.t) truth = &s;
    }
    ASSERT_NE(truth, nullptr);
    const double att_err = radToDeg(attitudeMinus(truth->q_n_b, a.value().state.q_n_b).norm());
    // Noise-free: the only error is the antenna-vs-body velocity direction (lever-arm rotation term).
    EXPECT_LT(att_err, 0.1) << yaw_deg;
    EXPECT_LT((truth->v_eb_n - a.value().state.v_eb_n).norm(), 0.05);
  }
}

TEST(Gyrocompass, OnlyGradesThatSeeEarthRate) {
  const double lat = degToRad(45.0);
  const imu::ImuNoise tactical = imu::noisePreset(imu::ImuGrade::kTactical);
  const imu::ImuNoise automotive = imu::noisePreset(imu::ImuGrade::kAutomotive);
  // LN-200 class bias at turn-on (turn-on and instability) against 10.6 deg/h of horizontal Earth rate at 45 deg.
  const double tactical_bias = imu::initialSensorStd(tactical)[0];
  const double yaw_std_tactical = gyrocompassYawStd(tactical_bias, tactical.arw.x(), 300.0, lat);
  EXPECT_NEAR(radToDeg(yaw_std_tactical), radToDeg(std::hypot(tactical_bias,
                                                               tactical.arw.x() / std::sqrt(300.0)) /
                                                    (geodesy::kEarthRate * std::cos(lat))),
              1e-9);
  EXPECT_FALSE(canGyrocompass(imu::initialSensorStd(automotive)[0], automotive.arw.x(), 300.0, lat));
  EXPECT_TRUE(canGyrocompass(0.1 * units::kDegPerHourToRadPerSec, tactical.arw.x(), 300.0, lat));
  EXPECT_FALSE(canGyrocompass(0.1 * units::kDegPerHourToRadPerSec, tactical.arw.x(), 300.0, degToRad(89.9)));
}

TEST(Alignment, ClearErrorsWithoutTheNeededData) {
  auto sim = sim::simulate(staticThenDrive(40.0, 0.0, false));
  ASSERT_TRUE(sim.ok());
  AlignmentOptions opt;  // heading from the track: never moves
  opt.method = AlignmentOptions::Method::kTrack;
  auto a = align(sim.value().imu_measured, sim.value().gnss, opt);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("never exceeds"), std::string::npos);
  EXPECT_FALSE(align(sim.value().imu_measured, {}, opt).ok());
}

}  // namespace
}  // namespace tandem::ins
