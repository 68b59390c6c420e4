// simulate() refuses bad scenarios with a message that says what is wrong.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "tandem/core/units.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"

namespace tandem::sim {
namespace {

using units::degToRad;

Scenario good() {
  Scenario s;
  s.p0_llh = Eigen::Vector3d(degToRad(30.0), degToRad(114.0), 10.0);
  s.segments = {staticFor(2), accelerateTo(10, 2), turn(degToRad(90), 3, degToRad(2)), stop(2)};
  return s;
}

void expectRejected(const std::function<void(Scenario&)>& spoil, const std::string& fragment) {
  Scenario s = good();
  spoil(s);
  const Result<SimOutput> out = simulate(s);
  ASSERT_FALSE(out.ok()) << "accepted; expected an error containing '" << fragment << "'";
  EXPECT_NE(out.error().message.find(fragment), std::string::npos) << out.error().message;
}

TEST(Validation, GoodScenarioRuns) {
  const Result<SimOutput> out = simulate(good());
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(out.value().truth.size(), 9u * 200u + 1u);
}

TEST(Validation, BadScenariosAreRefusedWithTheReason) {
  expectRejected([](Scenario& s) { s.segments.clear(); }, "no segments");
  expectRejected([](Scenario& s) { s.segments[1].duration = 0.0; },
                 "segment 2 (accelerate): duration must be positive");
  expectRejected([](Scenario& s) { s.segments[2].duration = -1.0; }, "segment 3 (turn)");
  expectRejected([](Scenario& s) { s.segments[1].target_speed = -3.0; },
                 "target speed must be >= 0");
  expectRejected(
      [](Scenario& s) {
        s.segments.push_back(staticFor(1));
        s.segments[3].type = SegmentType::kCruise;
      },
      "segment 5 (static): the vehicle is moving");
  expectRejected([](Scenario& s) { s.segments[2].bank = degToRad(95); }, "bank");
  expectRejected([](Scenario& s) { s.segments.push_back(climbTo(degToRad(90), 2)); }, "pitch");
  expectRejected([](Scenario& s) { s.p0_llh.x() = degToRad(90.0); }, "latitude");
  expectRejected([](Scenario& s) { s.p0_llh.x() = degToRad(-95.0); }, "latitude");
  expectRejected([](Scenario& s) { s.p0_llh.z() = std::nan(""); }, "not finite");
  expectRejected([](Scenario& s) { s.initial_speed = -1.0; }, "initial speed");
  expectRejected([](Scenario& s) { s.imu_rate_hz = 0.0; }, "IMU rate");
  expectRejected([](Scenario& s) { s.imu_rate_hz = -200.0; }, "IMU rate");
  expectRejected([](Scenario& s) { s.gnss.rate_hz = 0.0; }, "GNSS rate");
  expectRejected([](Scenario& s) { s.gnss.pos_std_n.x() = -1.0; }, "std");
  expectRejected([](Scenario& s) { s.gnss.outages = {{10.0, 5.0}}; }, "outage");
  expectRejected([](Scenario& s) { s.gnss.outlier_probability = 1.5; }, "outlier probability");
  expectRejected([](Scenario& s) { s.gnss.outlier_magnitude = -1.0; }, "outlier magnitude");
  expectRejected(
      [](Scenario& s) {
        Vibration v;
        v.angular_amplitude = Eigen::Vector3d(0.01, 0, 0);
        s.vibration = v;
      },
      "angular vibration frequency");
  expectRejected(
      [](Scenario& s) {
        Vibration v;
        v.speed_ref = -1.0;
        s.vibration = v;
      },
      "vibration reference speed");
  expectRejected([](Scenario& s) { s.mounting = ImuMounting{Eigen::Vector3d(0, std::nan(""), 0)}; },
                 "mounting angles");
  expectRejected(
      [](Scenario& s) {
        ImuMounting m;
        m.yaw_sway_amplitude = 0.1;
        s.mounting = m;
      },
      "sway period");
  expectRejected(
      [](Scenario& s) {
        ImuMounting m;
        m.yaw_sway_amplitude = -0.1;
        s.mounting = m;
      },
      "sway amplitude");
  expectRejected(
      [](Scenario& s) {
        imu::ImuErrorModel m;
        m.gm_corr_time = 0.0;
        s.imu_errors = m;
      },
      "correlation time");
  expectRejected(
      [](Scenario& s) {
        imu::ImuErrorModel m;
        m.arw.x() = -1e-4;
        s.imu_errors = m;
      },
      "std");
  expectRejected([](Scenario& s) { s.segments = {staticFor(0.001)}; },
                 "shorter than one IMU interval");
}

TEST(Validation, DisabledGnssIsNotChecked) {
  Scenario s = good();
  s.gnss.enabled = false;
  s.gnss.rate_hz = 0.0;
  const Result<SimOutput> out = simulate(s);
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_TRUE(out.value().gnss.empty());
}

TEST(Validation, TrajectoryOverThePoleIsAnError) {
  Scenario s = good();
  s.p0_llh.x() = degToRad(89.999);
  s.segments = {accelerateTo(30, 2), cruise(20)};
  const Result<SimOutput> out = simulate(s);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.error().message.find("pole"), std::string::npos) << out.error().message;
}

}  // namespace
}  // namespace tandem::sim
