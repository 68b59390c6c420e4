// `tandem run -e batch` (and `-e ekf,rts`: the filter's calibration states) with `calibrate:` end to end on a `tandem sim` case
// (drive_mems.yaml: true time offset 0, lever arm [1.72, 0.30, -1.49] m) whose
// config is made wrong (imu.time_offset_s -0.1 s, lever arm off by ~1 m):
// calibration.yaml recovers the truth inside 3 sigma, calibrated_config.yaml
// runs and leaves the estimates within their sigma, the summary says what moved.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "../io/io_test_support.h"
#include "calibration_file.h"
#include "commands/run_command.h"
#include "commands/sim_command.h"

namespace tandem::app {
namespace {

using testing::readCalibration;

class CalibrationApp : public ::testing::TestWithParam<std::string> {};

TEST_P(CalibrationApp, RecoversTheSimulatedValuesAndTheCalibratedConfigStays) {
  const std::string estimator = GetParam();
  io::testing::TempDir dir;
  SimOptions sim;
  sim.scenario_path = std::string(TANDEM_SOURCE_DIR) + "/data/scenarios/drive_mems.yaml";
  sim.out_dir = dir.path().string();
  std::ostringstream sim_out, sim_err;
  ASSERT_EQ(simCommand(sim, sim_out, sim_err), 0) << sim_err.str();
  YAML::Node config = YAML::LoadFile(dir.file("config.yaml"));
  config["imu"]["time_offset_s"] = -0.1;  // wrong by -0.1 s (IMU stamps early: the start stays inside the log)
  YAML::Node lever(YAML::NodeType::Sequence);
  lever.SetStyle(YAML::EmitterStyle::Flow);
  for (double v : {1.0, 1.0, -1.0}) lever.push_back(v);  // wrong by [-0.72, 0.70, 0.49] m
  config["gnss"]["lever_arm_m"] = lever;
  config["calibrate"]["time_offset"] = true;
  config["calibrate"]["lever_arm"] = true;
  std::ofstream(dir.file("wrong.yaml")) << config;

  RunOptions run;
  run.config_path = dir.file("wrong.yaml");
  run.estimators = {estimator};
  if (estimator == "ekf") run.estimators.push_back("rts");  // rts smooths a second run with the ekf's estimates
  run.out_dir = dir.file("first");
  std::ostringstream out, err;
  ASSERT_EQ(runCommand(run, out, err), 0) << err.str();
  std::printf("%s", out.str().c_str());
  EXPECT_NE(out.str().find("calibration (" + estimator + "): time offset"), std::string::npos);
  EXPECT_EQ(YAML::LoadFile(dir.file("first/calibration.yaml"))["estimator"].as<std::string>(), estimator);
  if (estimator == "ekf") {
    EXPECT_NE(out.str().find("rts: a second forward run with the ekf's calibration"), std::string::npos);
    EXPECT_TRUE(std::ifstream(dir.file("first/rts.csv")).good());
  }
  EXPECT_NE(out.str().find("moved"), std::string::npos);
  const testing::CalibrationEstimate first = readCalibration(dir.file("first/calibration.yaml"));
  const Eigen::Vector3d lever_true(1.72, 0.30, -1.49);
  EXPECT_LE(std::abs(first.dt), 3.0 * first.dt_std) << first.dt;
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(first.lever[k] - lever_true[k]), 3.0 * first.lever_std[k]) << "axis " << k;
  }

  run.config_path = dir.file("first/calibrated_config.yaml");
  run.out_dir = dir.file("second");
  std::ostringstream out2, err2;
  ASSERT_EQ(runCommand(run, out2, err2), 0) << err2.str();
  std::printf("%s", out2.str().c_str());
  const testing::CalibrationEstimate second = readCalibration(dir.file("second/calibration.yaml"));
  EXPECT_LE(std::abs(second.dt - first.dt), first.dt_std);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(second.lever[k] - first.lever[k]), first.lever_std[k]) << "axis " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Estimators, CalibrationApp, ::testing::Values("batch", "ekf"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace tandem::app
