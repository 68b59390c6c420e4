// Calibration scenario YAML (kind: static | rate_table | multi_position): SI
// conversion, the kind dispatch, and errors with file:line, as config::loadScenario.
#include "tandem/config/calib_scenario_config.h"

#include <gtest/gtest.h>

#include "../io/io_test_support.h"
#include "tandem/core/units.h"
#include "tandem/config/scenario_config.h"

namespace tandem::config {
namespace {

namespace u = units;
using io::testing::dataPath;
using io::testing::TempDir;

const char* kRateTable = R"(kind: rate_table
name: table
seed: 5
start_time_s: 200
site: {lat_deg: 30, h_m: 50}
imu:
  rate_hz: 100
  grade: automotive
  gyro_scale_ppm: [800, -1200, 400]
  gyro_misalignment_mrad: [[0, 0.5, -0.3], [0.2, 0, 0.4], [-0.6, 0.1, 0]]
flicker: {gyro_deg_h: 1.5, accel_ug: 20}
rate_table:
  axes: [y, z]
  rates_deg_s: [10, -10, 100]
  table_axis: up
  segment_s: 30
  ramp_s: 1
)";

const char* kSixPosition = R"(kind: multi_position
imu: {rate_hz: 50}
multi_position:
  positions: [xup, xdown, yup, ydown, zup, {rpy_deg: [30, 20, 10]}]
  yaw_deg: 15
  hold_s: 20
)";

// Replaces `from` by `to` in `text`, writes it and expects an error naming the
// file and containing `fragment` (":LINE: ...").
void expectError(const std::string& text, const std::string& from, const std::string& to,
                 const std::string& fragment) {
  const TempDir dir;
  std::string changed = text;
  const std::size_t at = changed.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  changed.replace(at, from.size(), to);
  const std::string path = dir.write("bad.yaml", changed);
  const auto r = loadCalibScenario(path);
  ASSERT_FALSE(r.ok()) << "accepted; expected " << fragment;
  EXPECT_EQ(r.error().message.rfind(path, 0), 0u) << r.error().message;
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().message;
}

TEST(CalibScenarioConfig, RateTableInSiUnits) {
  const TempDir dir;
  const std::string path = dir.write("table.yaml", kRateTable);
  ASSERT_EQ(loadScenarioKind(path).value(), ScenarioKind::kRateTable);
  const auto r = loadCalibScenario(path);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const CalibScenario& s = r.value();
  EXPECT_EQ(s.name, "table");
  EXPECT_EQ(s.grade, imu::ImuGrade::kAutomotive);
  const sim::RateTableLogOptions& t = s.rate_table;
  EXPECT_EQ(t.common.errors.seed, 5u);
  EXPECT_EQ(t.common.start.ns(), 200000000000);
  EXPECT_DOUBLE_EQ(t.common.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(t.common.site.lat, 30.0 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(t.common.site.h, 50.0);
  EXPECT_EQ(t.axes, (std::vector<int>{1, 2}));
  ASSERT_EQ(t.rates.size(), 3u);
  EXPECT_DOUBLE_EQ(t.rates[2], 100.0 * u::kDegToRad);
  EXPECT_FALSE(t.axis_down);
  EXPECT_DOUBLE_EQ(t.segment_s, 30.0);
  EXPECT_DOUBLE_EQ(t.ramp_s, 1.0);
  const imu::ImuErrorModel& m = t.common.errors.model;
  EXPECT_DOUBLE_EQ(m.gyro_scale->y(), -1200e-6);
  EXPECT_DOUBLE_EQ((*m.gyro_misalignment)(2, 0), -0.6e-3);
  EXPECT_DOUBLE_EQ(m.arw.x(), imu::errorModelPreset(imu::ImuGrade::kAutomotive).arw.x());
  EXPECT_DOUBLE_EQ(t.common.errors.flicker.gyro.z(), 1.5 * u::kDegPerHourToRadPerSec);
  EXPECT_DOUBLE_EQ(t.common.errors.flicker.accel.x(), 20.0 * u::kMicroGToMPerSec2);
}

TEST(CalibScenarioConfig, PositionsAsAxisTokensAndAttitudes) {
  const TempDir dir;
  const auto r = loadCalibScenario(dir.write("six.yaml", kSixPosition));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const CalibScenario& s = r.value();
  EXPECT_EQ(s.name, "six");
  EXPECT_FALSE(s.common().errors.model.arw.any());  // no grade: exact increments
  ASSERT_EQ(s.multi_position.attitudes.size(), 6u);
  EXPECT_EQ(s.position_labels[1], "xdown");
  EXPECT_EQ(s.position_labels[5], "30/20/10");
  // x down: body x along +D; the next axis (y) horizontal at the 15 deg heading.
  const Eigen::Matrix3d& R = s.multi_position.attitudes[1];
  EXPECT_NEAR(R(2, 0), 1.0, 1e-15);
  EXPECT_NEAR(std::atan2(R(1, 1), R(0, 1)), 15.0 * u::kDegToRad, 1e-15);
  EXPECT_DOUBLE_EQ(s.multi_position.hold_s, 20.0);
}

TEST(CalibScenarioConfig, KindDispatch) {
  const TempDir dir;
  EXPECT_EQ(loadScenarioKind(dataPath("data/scenarios/drive_mems.yaml")).value(),
            ScenarioKind::kDrive);
  EXPECT_ERROR_HAS(loadScenarioKind(dir.write("k.yaml", "name: x\nkind: spin\n")),
                   "k.yaml:2: kind: expected one of drive, static, rate_table, multi_position, "
                   "found 'spin'");
  // A calibration kind is not a drive, and `kind: drive` is not a calibration.
  const std::string six = dir.write("six.yaml", kSixPosition);
  EXPECT_ERROR_HAS(loadScenario(six), "six.yaml:1: kind 'multi_position' is a calibration");
  EXPECT_ERROR_HAS(loadCalibScenario(dir.write("d.yaml", "kind: drive\n")),
                   "d.yaml:1: kind: expected one of static, rate_table, multi_position, found "
                   "'drive'");
  const std::string drive = dir.write(
      "drive.yaml",
      "kind: drive\ninitial: {lat_deg: 30, lon_deg: 114}\nsegments:\n  - {type: static, "
      "duration_s: 10}\n");
  EXPECT_TRUE(loadScenario(drive).ok());
}

TEST(CalibScenarioConfig, ErrorsNameFileLineAndWhatWasExpected) {
  expectError(kRateTable, "seed: 5", "seed: 5\nsed: 3",
              ":4: unknown key 'sed' in the top level (expected one of: kind, name, seed, "
              "start_time_s, site, imu, flicker, rate_table)");
  expectError(kRateTable, "  ramp_s: 1", "  ramp_s: 1\n  rates: [1]",
              ":18: unknown key 'rates' in 'rate_table' (expected one of: axes, rates_deg_s");
  expectError(kRateTable, "segment_s: 30", "segment_s: abc",
              ":16: rate_table.segment_s: expected a finite number, found 'abc'");
  expectError(kRateTable, "segment_s: 30", "segment_s: 1",
              ":16: rate_table.segment_s: expected more than ramp_s");
  expectError(kRateTable, "[10, -10, 100]", "[10, fast, 100]",
              ":14: rate_table.rates_deg_s: expected a number, found 'fast'");
  expectError(kRateTable, "axes: [y, z]", "axes: [y, y]",
              ":13: rate_table.axes: expected a list of x, y, z without repeats, found 'y'");
  expectError(kRateTable, "table_axis: up", "table_axis: sideways",
              ":15: rate_table.table_axis: expected one of down, up, found 'sideways'");
  expectError(kRateTable, "[[0, 0.5, -0.3]", "[[1, 0.5, -0.3]",
              ":10: imu.gyro_misalignment_mrad: expected a zero diagonal");
  expectError(kRateTable, "[-0.6, 0.1, 0]]", "[-0.6, 0.1]]",
              ":10: imu.gyro_misalignment_mrad: expected three rows of three numbers");
  expectError(kRateTable, "lat_deg: 30", "lat_deg: 95",
              ":5: site.lat_deg: expected a latitude within (-90, 90) deg");
  expectError(kRateTable, "accel_ug: 20}", "accel_ug: 20, tau_s: 3}",
              ":11: unknown key 'tau_s' in 'flicker'");
  expectError(kRateTable, "grade: automotive", "grade: navigation",
              ":8: imu.grade: expected one of none, consumer, automotive, tactical");
  expectError(kRateTable, "rate_table:\n", "static:\n",
              ":12: unknown key 'static' in the top level");
  expectError(kSixPosition, "ydown, zup", "ydown, zsideways",
              ":4: multi_position.positions: expected xup, xdown, yup, ydown, zup, zdown or "
              "{rpy_deg: [roll, pitch, yaw]}, found 'zsideways'");
  expectError(kSixPosition, "{rpy_deg: [30, 20, 10]}", "{rpy: [30, 20, 10]}",
              ":4: unknown key 'rpy' in 'multi_position.positions[]'");
  expectError(kSixPosition, "[xup, xdown, yup, ydown, zup, {rpy_deg: [30, 20, 10]}]",
              "[xup, xdown]", ":4: multi_position.positions: expected a list of at least 4");
  expectError(kSixPosition, "hold_s: 20", "hold_s: 0.1",
              ":6: multi_position.hold_s: shorter than 10 IMU intervals");
  expectError(kSixPosition, "  hold_s: 20\n", "  hold_s: 20\n  hold_s: 30\n",
              ":7: duplicate key 'hold_s'");
  expectError(kSixPosition, "kind: multi_position", "kind: static",
              ":3: unknown key 'multi_position' in the top level");
}

TEST(CalibScenarioConfig, CommittedCalibrationScenariosLoad) {
  const std::filesystem::path dir = std::filesystem::path(TANDEM_SOURCE_DIR) / "data" / "scenarios";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".yaml" || stem.rfind("calib_", 0) != 0) continue;
    ++files;
    const auto r = loadCalibScenario(entry.path().string());
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r.value().name, stem);
  }
  EXPECT_GE(files, 3);
}

}  // namespace
}  // namespace tandem::config
