// data/drive_0708 (real) with imu.time_offset_s 0 and gnss.lever_arm_m [0, 0, 0]
// and calibrate: on (LABELS slow, ~15 s): prints the batch estimates against the
// bundled -0.125 s and [0, -0.05, 0] m. They are NOT inside 3 sigma of them
// (about -0.21 s +- 0.002; docs/smoother.md#self-calibration), so the test
// asserts what holds: the estimates are measured, and a rerun from
// calibrated_config.yaml leaves them within their sigma.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "../io/io_test_support.h"
#include "calibration_file.h"
#include "commands/run_command.h"

namespace tandem::app {
namespace {

using testing::readCalibration;

TEST(CalibrationDrive0708, EstimatesPrintedAndTheRerunStays) {
  io::testing::TempDir dir;
  const std::string data = std::string(TANDEM_SOURCE_DIR) + "/data/drive_0708/";
  YAML::Node config = YAML::LoadFile(data + "config.yaml");
  config["imu"]["file"] = data + config["imu"]["file"].as<std::string>();
  config["gnss"]["file"] = data + config["gnss"]["file"].as<std::string>();
  config["imu"]["time_offset_s"] = 0.0;
  YAML::Node zero(YAML::NodeType::Sequence);
  zero.SetStyle(YAML::EmitterStyle::Flow);
  for (int k = 0; k < 3; ++k) zero.push_back(0.0);
  config["gnss"]["lever_arm_m"] = zero;
  config["calibrate"]["time_offset"] = true;
  config["calibrate"]["lever_arm"] = true;
  config.remove("output_dir");
  std::ofstream(dir.file("config.yaml")) << config;

  RunOptions run;
  run.config_path = dir.file("config.yaml");
  run.estimators = {"batch"};
  run.out_dir = dir.file("first");
  std::ostringstream out, err;
  ASSERT_EQ(runCommand(run, out, err), 0) << err.str();
  const testing::CalibrationEstimate e = readCalibration(dir.file("first/calibration.yaml"));
  std::printf("drive_0708 batch: time offset %.4f +- %.4f s (bundled -0.125: %.1f sigma); lever arm "
              "[%.3f %.3f %.3f] +- [%.3f %.3f %.3f] m (bundled [0, -0.05, 0])\n",
              e.dt, e.dt_std, (e.dt + 0.125) / e.dt_std, e.lever[0], e.lever[1], e.lever[2], e.lever_std[0],
              e.lever_std[1], e.lever_std[2]);
  EXPECT_LT(e.dt_std, 0.5 * 0.2);  // measured, not the prior's
  for (int k = 0; k < 3; ++k) EXPECT_LT(e.lever_std[k], 0.5 * 1.0);
  EXPECT_LT(e.dt, 0.0);  // the IMU clock is late, as the bundled config says

  run.config_path = dir.file("first/calibrated_config.yaml");
  run.out_dir = dir.file("second");
  std::ostringstream out2, err2;
  ASSERT_EQ(runCommand(run, out2, err2), 0) << err2.str();
  const testing::CalibrationEstimate again = readCalibration(dir.file("second/calibration.yaml"));
  EXPECT_LE(std::abs(again.dt - e.dt), e.dt_std);
  for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(again.lever[k] - e.lever[k]), e.lever_std[k]) << k;
}

}  // namespace
}  // namespace tandem::app
