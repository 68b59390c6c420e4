// Scenario YAML: SI conversion, errors with file:line, the committed scenarios.
#include "tandem/config/scenario_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tandem/core/units.h"
#include "tandem/sim/simulator.h"

namespace tandem::config {
namespace {

namespace u = units;

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "scenario_config_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

const char* kGood = R"(name: square_drive
seed: 42
start_time_s: 100000.5
initial: {lat_deg: 30.5, lon_deg: -114.3, h_m: 20.0, yaw_deg: 90.0, speed_m_s: 0.0}
imu:
  rate_hz: 100
  grade: tactical
  arw_deg_sqrt_h: [0.1, 0.2, 0.3]
  accel_bias_ug: [100, -200, 300]
  bias_corr_time_s: 500
gnss: {rate_hz: 2, lever_arm_m: [0.5, 0.2, -1.0], pos_std_m: [0.02, 0.02, 0.05], vel_std_m_s: 0.01,
       velocity: false, outages_s: [[200, 260], [400, 460]], outlier_probability: 0.01, outlier_m: 5}
vibration: {angular_deg: [0.05, 0.05, 0.02], angular_hz: 12, linear_m: 0.002, linear_hz: 15}
segments:
  - {type: static, duration_s: 60}
  - {type: accelerate, duration_s: 10, speed_m_s: 15}
  - repeat: 2
    segments:
      - {type: turn, duration_s: 8, angle_deg: 90, bank_deg: 2}
      - {type: cruise, duration_s: 30}
  - {type: climb, duration_s: 10, pitch_deg: 3}
  - {type: stop, duration_s: 8}
)";

TEST(ScenarioConfig, GoodFileInSiUnits) {
  const std::string path = writeTemp("good.yaml", kGood);
  const Result<sim::Scenario> r = loadScenario(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const sim::Scenario& s = r.value();
  EXPECT_EQ(s.name, "square_drive");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.start.ns(), 100000500000000);
  EXPECT_DOUBLE_EQ(s.p0_llh.x(), 30.5 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(s.p0_llh.y(), -114.3 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(s.p0_llh.z(), 20.0);
  EXPECT_DOUBLE_EQ(s.initial_yaw, 0.5 * u::kPi);
  EXPECT_DOUBLE_EQ(s.imu_rate_hz, 100.0);
  ASSERT_TRUE(s.imu_grade.has_value());
  EXPECT_EQ(*s.imu_grade, imu::ImuGrade::kTactical);
  ASSERT_TRUE(s.imu_errors.has_value());
  const imu::ImuErrorModel& m = *s.imu_errors;
  EXPECT_DOUBLE_EQ(m.arw.z(), 0.3 * u::kDegToRad / 60.0);
  ASSERT_TRUE(m.accel_bias.has_value());
  EXPECT_DOUBLE_EQ(m.accel_bias->y(), -200e-6 * u::kStandardGravity);
  EXPECT_DOUBLE_EQ(m.gm_corr_time, 500.0);
  // The rest of the tactical preset is kept.
  EXPECT_EQ(m.vrw, imu::errorModelPreset(imu::ImuGrade::kTactical).vrw);
  EXPECT_TRUE(s.gnss.enabled);
  EXPECT_DOUBLE_EQ(s.gnss.rate_hz, 2.0);
  EXPECT_EQ(s.gnss.p_b_a_b, Eigen::Vector3d(0.5, 0.2, -1.0));
  EXPECT_EQ(s.gnss.vel_std_n, Eigen::Vector3d::Constant(0.01));
  EXPECT_FALSE(s.gnss.with_velocity);
  ASSERT_EQ(s.gnss.outages.size(), 2u);
  EXPECT_EQ(s.gnss.outages[1], std::make_pair(400.0, 460.0));
  EXPECT_DOUBLE_EQ(s.gnss.outlier_magnitude, 5.0);
  ASSERT_TRUE(s.vibration.has_value());
  EXPECT_DOUBLE_EQ(s.vibration->angular_amplitude.x(), 0.05 * u::kDegToRad);
  EXPECT_EQ(s.vibration->linear_amplitude, Eigen::Vector3d::Constant(0.002));
  ASSERT_EQ(s.segments.size(), 8u);  // the repeat group twice
  EXPECT_EQ(s.segments[2].type, sim::SegmentType::kTurn);
  EXPECT_EQ(s.segments[4].type, sim::SegmentType::kTurn);
  EXPECT_DOUBLE_EQ(s.segments[4].turn_angle, 0.5 * u::kPi);
  EXPECT_DOUBLE_EQ(s.segments[4].bank, 2.0 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(s.segments[1].target_speed, 15.0);
  EXPECT_DOUBLE_EQ(s.segments[6].target_pitch, 3.0 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(s.segments[7].duration, 8.0);
}

TEST(ScenarioConfig, MinimalFileHasNoGnssAndNoErrors) {
  const std::string path = writeTemp("minimal_drive.yaml",
                                     "initial: {lat_deg: 10, lon_deg: 20}\n"
                                     "segments: [{type: static, duration_s: 5}]\n");
  const Result<sim::Scenario> r = loadScenario(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().name, "minimal_drive");
  EXPECT_FALSE(r.value().gnss.enabled);
  EXPECT_FALSE(r.value().imu_errors.has_value());
  EXPECT_FALSE(r.value().imu_grade.has_value());
}

// Replaces `from` in the good file by `to` and expects an error with `fragment`.
void expectError(const std::string& name, const std::string& from, const std::string& to,
                 const std::string& fragment) {
  std::string text = kGood;
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = writeTemp(name, text);
  const Result<sim::Scenario> r = loadScenario(path);
  ASSERT_FALSE(r.ok()) << "accepted; expected " << fragment;
  EXPECT_EQ(r.error().message.rfind(path, 0), 0u) << r.error().message;  // starts with the file
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
}

TEST(ScenarioConfig, ErrorsNameFileLineAndWhatWasExpected) {
  expectError("unknown_top.yaml", "seed: 42", "seed: 42\nsed: 3",
              ":3: unknown key 'sed' in the top level (expected one of: name, seed, start_time_s, "
              "initial, imu, gnss, vibration, mounting, segments)");
  expectError("unknown_imu.yaml", "  grade: tactical", "  grade: tactical\n  arw: 0.1",
              ":8: unknown key 'arw' in 'imu' (expected one of: rate_hz, grade, arw_deg_sqrt_h");
  expectError("unknown_segment_key.yaml", "{type: static, duration_s: 60}",
              "{type: static, duration_s: 60, speed_m_s: 3}",
              ":15: unknown key 'speed_m_s' in 'segments[1] (static)' (expected one of: type, "
              "duration_s)");
  expectError("unknown_nested_key.yaml", "{type: cruise, duration_s: 30}",
              "{type: cruise, duration_s: 30, bank_deg: 1}",
              ":20: unknown key 'bank_deg' in 'segments[3].segments[2] (cruise)'");
  expectError("wrong_type.yaml", "{type: stop, duration_s: 8}", "{type: stop, duration_s: abc}",
              ":22: segments[5].duration_s: expected a finite number, found 'abc'");
  expectError("wrong_vector.yaml", "lever_arm_m: [0.5, 0.2, -1.0]", "lever_arm_m: [0.5, 0.2]",
              ":11: gnss.lever_arm_m: expected a sequence of 3 numbers, found 2 elements");
  expectError("bad_segment_type.yaml", "{type: climb,", "{type: fly,",
              ":21: segments[4].type: expected one of static, accelerate, cruise, turn, climb, "
              "stop, found 'fly'");
  expectError("not_a_segment.yaml", "  - {type: stop, duration_s: 8}", "  - stop",
              ":22: segments[5]: expected a map like {type: cruise, duration_s: 10}");
  expectError("bad_grade.yaml", "grade: tactical", "grade: navigation",
              ":7: imu.grade: expected one of none, consumer, automotive, tactical, legacy_consumer, "
              "found 'navigation'");
  expectError("bad_bool.yaml", "velocity: false", "velocity: maybe",
              ":12: gnss.velocity: expected true or false, found 'maybe'");
  expectError("missing_speed.yaml", "{type: accelerate, duration_s: 10, speed_m_s: 15}",
              "{type: accelerate, duration_s: 10}",
              ":16: missing required key 'speed_m_s' in 'segments[2]'");
  expectError("negative_duration.yaml", "{type: cruise, duration_s: 30}",
              "{type: cruise, duration_s: -30}",
              ":20: segments[3].segments[2].duration_s: expected a value > 0, found -30");
  expectError("negative_std.yaml", "arw_deg_sqrt_h: [0.1, 0.2, 0.3]",
              "arw_deg_sqrt_h: [0.1, -0.2, 0.3]",
              ":8: imu.arw_deg_sqrt_h[1]: expected a value >= 0");
  expectError("duplicate.yaml", "seed: 42", "seed: 42\nseed: 43",
              ":3: duplicate key 'seed' in the top level");
  expectError("bad_seed.yaml", "seed: 42", "seed: -1",
              ":2: seed: expected a non-negative integer, found '-1'");
  expectError("bad_repeat.yaml", "repeat: 2", "repeat: 0",
              ":17: segments[3].repeat: expected 1 .. 100000");
  expectError("pole.yaml", "lat_deg: 30.5", "lat_deg: 90",
              ":4: initial.lat_deg: expected a latitude within (-90, 90) deg");
  expectError("bad_outage.yaml", "[400, 460]", "[460, 400]",
              ":12: gnss.outages_s: expected 0 <= start < end");
  expectError("syntax.yaml", "segments:\n", "segments: [\n", ":");
  // Whole-scenario checks point at the segment's line: static while moving.
  expectError("moving_static.yaml", "  - {type: stop, duration_s: 8}\n",
              "  - {type: static, duration_s: 8}\n",
              ":22: segment 8 (static): the vehicle is moving at 15 m/s");
}

// The mounting block and the speed-scaled vibration: degrees to radians, the
// sway period required with a sway, unknown keys refused.
TEST(ScenarioConfig, MountingAndSpeedScaledVibration) {
  std::string text = kGood;
  const std::string vibration = "linear_hz: 15}";
  text.replace(text.find(vibration), vibration.size(),
               "linear_hz: 15, speed_ref_m_s: 1.3}\n"
               "mounting: {rpy_deg: [1, -2, 90], yaw_sway_deg: 10, yaw_sway_period_s: 12,\n"
               "           sway_speed_ref_m_s: 1.4}");
  const Result<sim::Scenario> r = loadScenario(writeTemp("mounted.yaml", text));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const sim::Scenario& s = r.value();
  ASSERT_TRUE(s.mounting.has_value());
  EXPECT_EQ(s.mounting->rpy, Eigen::Vector3d(1.0, -2.0, 90.0) * u::kDegToRad);
  EXPECT_DOUBLE_EQ(s.mounting->yaw_sway_amplitude, 10.0 * u::kDegToRad);
  EXPECT_EQ(s.mounting->yaw_sway_period, 12.0);
  EXPECT_EQ(s.mounting->sway_speed_ref, 1.4);
  EXPECT_EQ(s.vibration->speed_ref, 1.3);
  EXPECT_FALSE(loadScenario(writeTemp("plain.yaml", kGood)).value().mounting.has_value());

  expectError("sway_without_period.yaml", "linear_hz: 15}",
              "linear_hz: 15}\nmounting: {yaw_sway_deg: 10}",
              ":14: missing required key 'yaw_sway_period_s' in 'mounting'");
  expectError("unknown_mounting_key.yaml", "linear_hz: 15}",
              "linear_hz: 15}\nmounting: {rpy: [0, 0, 90]}",
              ":14: unknown key 'rpy' in 'mounting' (expected one of: rpy_deg, yaw_sway_deg, "
              "yaw_sway_period_s, sway_speed_ref_m_s)");
  expectError("negative_sway.yaml", "linear_hz: 15}",
              "linear_hz: 15}\nmounting: {yaw_sway_deg: -3, yaw_sway_period_s: 5}",
              ":14: mounting.yaw_sway_deg: expected a value >= 0");
}

TEST(ScenarioConfig, MissingFile) {
  const Result<sim::Scenario> r = loadScenario("/nonexistent/scenario.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/scenario.yaml: cannot open the scenario file");
}

// Every committed scenario loads and is valid; the drive_mems contract holds.
TEST(ScenarioConfig, CommittedScenariosLoad) {
  const std::filesystem::path dir = std::filesystem::path(TANDEM_SOURCE_DIR) / "data" / "scenarios";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    // calib_*.yaml are calibration scenarios (calib_scenario_config_test.cpp).
    if (entry.path().stem().string().rfind("calib_", 0) == 0) continue;
    ++files;
    const Result<sim::Scenario> r = loadScenario(entry.path().string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().name, entry.path().stem().string());
  }
  EXPECT_GE(files, 5);
  const sim::Scenario mems = loadScenario((dir / "drive_mems.yaml").string()).value();
  double duration = 0.0;
  for (const sim::Segment& g : mems.segments) duration += g.duration;
  EXPECT_DOUBLE_EQ(duration, 600.0);
  EXPECT_EQ(*mems.imu_grade, imu::ImuGrade::kAutomotive);
  EXPECT_EQ(mems.gnss.p_b_a_b, Eigen::Vector3d(1.72, 0.30, -1.49));
  EXPECT_EQ(mems.gnss.outages.size(), 2u);
  const sim::Scenario still = loadScenario((dir / "static_1h.yaml").string()).value();
  EXPECT_FALSE(still.imu_errors.has_value());
}

}  // namespace
}  // namespace tandem::config
