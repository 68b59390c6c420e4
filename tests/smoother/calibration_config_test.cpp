// The `calibrate:` section (every key, defaults, file:line errors), calibration.yaml (keys, std, observability notes) and the
// calibrated config (estimates applied, read back by loadRunConfig).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../io/io_test_support.h"
#include "tandem/config/calibration_config.h"

namespace tandem::config {
namespace {

using io::testing::TempDir;

TEST(CalibrateConfig, AllKeysAndDefaults) {
  TempDir dir;
  auto run = loadRunConfig(dir.write("run.yaml", R"(imu: {file: /abs/imu.txt, rate_hz: 200}
calibrate:
  time_offset: true
  lever_arm: true
  mounting: false
  time_offset_std_s: 0.05
  lever_arm_std_m: 0.5
  mounting_std_deg: 2
)"));
  ASSERT_TRUE(run.ok()) << run.error().message;
  const CalibrateConfig& c = run.value().calibrate;
  EXPECT_TRUE(c.time_offset);
  EXPECT_TRUE(c.lever_arm);
  EXPECT_FALSE(c.mounting);
  EXPECT_EQ(c.time_offset_std, 0.05);
  EXPECT_EQ(c.lever_arm_std, 0.5);
  EXPECT_NEAR(c.mounting_std, 2.0 * 0.017453292519943295, 1e-15);

  auto plain = loadRunConfig(dir.write("plain.yaml", "imu: {file: /abs/imu.txt, rate_hz: 200}\n"));
  ASSERT_TRUE(plain.ok());
  const CalibrateConfig& d = plain.value().calibrate;
  EXPECT_FALSE(d.any());
  EXPECT_EQ(d.time_offset_std, 0.2);
  EXPECT_EQ(d.lever_arm_std, 1.0);
}

TEST(CalibrateConfig, ErrorsNameFileAndLine) {
  const std::vector<std::string> cases = {
      "calibrate:\n  time_ofset: true\n", "calibrate:\n  lever_arm: maybe\n",
      "calibrate:\n  time_offset_std_s: 0\n", "calibrate:\n  lever_arm_std_m: -1\n",
      "calibrate:\n  mounting_std_deg: 0\n"};
  for (const std::string& text : cases) {
    TempDir dir;
    auto c = loadRunConfig(dir.write("bad.yaml", "imu: {file: /abs/imu.txt, rate_hz: 200}\n" + text));
    ASSERT_FALSE(c.ok()) << text;
    EXPECT_NE(c.error().message.find("bad.yaml:3:"), std::string::npos) << c.error().message;
  }
  TempDir dir;
  auto run = loadRunConfig(dir.write("m.yaml", "imu: {file: /abs/imu.txt, rate_hz: 200}\ncalibrate: {mounting: true}\n"));
  ASSERT_TRUE(run.ok()) << run.error().message;  // the ekf estimates the mounting (through the NHC)
  EXPECT_TRUE(run.value().calibrate.mounting);
}

TEST(CalibrationFile, KeysStdAndObservability) {
  TempDir dir;
  CalibrationEstimates e;
  e.estimator = "batch";
  e.time_offset_s = -0.12;
  e.time_offset_std_s = 0.002;
  e.time_offset_prior_std_s = 0.2;
  e.lever_arm_m = Eigen::Vector3d(0.1, -0.05, 0.3);
  e.lever_arm_std_m = Eigen::Vector3d(0.01, 0.02, 0.9);  // z: the data barely reduced the prior (1 m)
  e.lever_arm_prior_std_m = 1.0;
  const std::string path = dir.file("calibration.yaml");
  ASSERT_TRUE(writeCalibrationFile(path, e).ok());
  const YAML::Node y = YAML::LoadFile(path);
  EXPECT_EQ(y["estimator"].as<std::string>(), "batch");
  EXPECT_EQ(y["imu"]["time_offset_s"].as<double>(), -0.12);
  EXPECT_EQ(y["gnss"]["lever_arm_m"][2].as<double>(), 0.3);
  EXPECT_EQ(y["std"]["imu"]["time_offset_s"].as<double>(), 0.002);
  EXPECT_EQ(y["std"]["gnss"]["lever_arm_m"][1].as<double>(), 0.02);
  EXPECT_EQ(y["observability"]["imu"]["time_offset_s"].as<std::string>(), "measured");
  EXPECT_EQ(y["observability"]["gnss"]["lever_arm_m"][0].as<std::string>(), "measured");
  EXPECT_EQ(y["observability"]["gnss"]["lever_arm_m"][2].as<std::string>(), "prior-dominated");
  // The mounting under the ekf's key, in degrees; its roll at the prior.
  e.estimator = "ekf";
  e.mounting_rpy = Eigen::Vector3d(0.1, 2.0, -3.0) * 0.017453292519943295;
  e.mounting_rpy_std = Eigen::Vector3d(4.0, 0.05, 0.1) * 0.017453292519943295;
  e.mounting_prior_std = 5.0 * 0.017453292519943295;
  ASSERT_TRUE(writeCalibrationFile(path, e).ok());
  const YAML::Node m = YAML::LoadFile(path);
  EXPECT_NEAR(m["ekf"]["nhc_mounting_rpy_deg"][1].as<double>(), 2.0, 1e-12);
  EXPECT_NEAR(m["std"]["ekf"]["nhc_mounting_rpy_deg"][2].as<double>(), 0.1, 1e-12);
  EXPECT_NEAR(m["prior"]["ekf"]["mounting_std_deg"].as<double>(), 5.0, 1e-12);
  EXPECT_EQ(m["observability"]["ekf"]["nhc_mounting_rpy_deg"][0].as<std::string>(), "prior-dominated");
  EXPECT_EQ(m["observability"]["ekf"]["nhc_mounting_rpy_deg"][1].as<std::string>(), "measured");
}

TEST(CalibratedConfig, EstimatesAppliedAndReadBack) {
  TempDir dir;
  dir.write("imu.txt", "");
  dir.write("gnss.pos", "");
  auto run = loadRunConfig(dir.write("run.yaml", R"(imu: {file: imu.txt, rate_hz: 200, time_offset_s: 0}
gnss: {file: gnss.pos, lever_arm_m: [0, 0, 0]}
calibrate: {time_offset: true, lever_arm: true}
)"));
  ASSERT_TRUE(run.ok()) << run.error().message;
  CalibrationEstimates e;
  e.estimator = "batch";
  e.time_offset_s = -0.125;
  e.lever_arm_m = Eigen::Vector3d(0.0, -0.05, 0.0);
  const std::string out = dir.file("sub_calibrated.yaml");
  ASSERT_TRUE(writeRunConfig(out, calibratedConfig(run.value(), e)).ok());
  auto back = loadRunConfig(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().imu.time_offset_s, -0.125);
  EXPECT_EQ(back.value().gnss->p_b_a_b, Eigen::Vector3d(0.0, -0.05, 0.0));
  EXPECT_EQ(back.value().imu.file, run.value().imu.file);
  // The mounting goes into the ekf: section (kept with its other keys) and is read back with it.
  e.mounting_rpy = Eigen::Vector3d(0.0, 0.02, -0.05);
  const std::string out2 = dir.file("sub_mounted.yaml");
  config::RunConfig with_ekf = run.value();
  with_ekf.ekf.nhc = true;
  ASSERT_TRUE(writeRunConfig(out2, calibratedConfig(with_ekf, e)).ok());
  auto mounted = loadRunConfig(out2);
  ASSERT_TRUE(mounted.ok()) << mounted.error().message;
  const EkfConfig& ekf = mounted.value().ekf;
  EXPECT_TRUE(ekf.nhc);
  EXPECT_NEAR(ekf.nhc_mounting_rpy.y(), 0.02, 1e-12);
  EXPECT_NEAR(ekf.nhc_mounting_rpy.z(), -0.05, 1e-12);
  const CalibrateConfig& cal = back.value().calibrate;  // the section is kept: a second run calibrates again
  EXPECT_TRUE(cal.time_offset && cal.lever_arm);
}

}  // namespace
}  // namespace tandem::config
