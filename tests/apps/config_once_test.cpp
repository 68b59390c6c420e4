// The run config is read once (issue 15, item 4): loadRunConfig checks every section (ekf,
// smoother, calibrate) before any data is read, and nothing after it goes back to the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "commands/calibration_outputs.h"
#include "commands/filter_estimators.h"
#include "commands/inputs.h"
#include "commands/run_command.h"
#include "commands/smoother_estimators.h"
#include "tandem/core/rotation.h"

#include "../io/io_test_support.h"
#include "app_test_support.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

using io::testing::TempDir;

// A typo under smoother: fails `run -e ekf` at its line before the (missing) data files are opened.
TEST(ConfigReadOnce, ASmootherTypoFailsRunEkfBeforeAnyDataIsRead) {
  const TempDir dir;
  const std::string path = dir.write("cfg.yaml",
                                     "imu: {file: no_such_imu.txt, rate_hz: 100}\n"
                                     "gnss: {file: no_such_gnss.txt}\n"
                                     "ekf: {nhc: true}\n"
                                     "smoother:\n"
                                     "  window_s: 10\n"
                                     "  max_iteratons: 5\n");
  RunOptions o;
  o.config_path = path;
  o.estimators = {"ekf"};
  o.out_dir = dir.file("out");
  std::ostringstream out, err;
  EXPECT_NE(runCommand(o, out, err), 0);
  EXPECT_NE(err.str().find("cfg.yaml:6:"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("max_iteratons"), std::string::npos) << err.str();
  EXPECT_EQ(err.str().find("no_such"), std::string::npos) << err.str();  // the data files were not looked at
  EXPECT_FALSE(fs::exists(dir.file("out")));
}

// After the load, the file may be gone: the filter and smoother setups, the recalibrated run and the
// calibrated config all use the config in memory (a mounting changed in memory is what they see).
TEST(ConfigReadOnce, EverythingAfterTheLoadUsesTheConfigInMemory) {
  const TempDir tmp;
  const fs::path data = testing::smallCase(tmp.path());
  const fs::path config_path = data / "config.yaml";
  std::ofstream(config_path, std::ios::app) << "ekf: {nhc: true, nhc_mounting_rpy_deg: [0, 1, 2]}\n"
                                               "smoother: {window_s: 12}\n"
                                               "calibrate: {time_offset: true, mounting: true}\n";
  auto config = config::loadRunConfig(config_path.string());
  ASSERT_TRUE(config.ok()) << config.error().message;
  auto inputs = loadInputs(config.value());
  ASSERT_TRUE(inputs.ok()) << inputs.error().message;
  fs::rename(config_path, data / "moved.yaml");

  auto setup = filterSetup(config.value(), inputs.value());
  ASSERT_TRUE(setup.ok()) << setup.error().message;
  EXPECT_TRUE(setup.value().options.nhc);
  EXPECT_TRUE(setup.value().options.calibrate.time_offset && setup.value().options.calibrate.mounting);
  auto options = smootherOptions(config.value(), setup.value());
  ASSERT_TRUE(options.ok()) << options.error().message;
  EXPECT_EQ(options.value().window_s, 12.0);
  EXPECT_TRUE(options.value().calibrate.time_offset);

  config::CalibrationEstimates estimates;
  estimates.estimator = "ekf";
  estimates.time_offset_s = -0.01;
  estimates.mounting_rpy = Eigen::Vector3d(0.0, 0.03, -0.04);
  estimates.mounting_rpy_std = Eigen::Vector3d::Constant(0.001);
  auto recalibrated = recalibratedRun(config.value(), inputs.value(), estimates);
  ASSERT_TRUE(recalibrated.ok()) << recalibrated.error().message;
  EXPECT_EQ(recalibrated.value().config.ekf.nhc_mounting_rpy, *estimates.mounting_rpy);
  const Eigen::Matrix3d R_v_b = quatFromEuler(*estimates.mounting_rpy).toRotationMatrix();
  EXPECT_TRUE(recalibrated.value().setup.options.nhc_R_v_b.isApprox(R_v_b, 1e-15));
  EXPECT_FALSE(recalibrated.value().setup.options.calibrate.mounting);  // the second run estimates nothing

  const std::string calibrated = (tmp.path() / "calibrated_config.yaml").string();
  ASSERT_TRUE(writeCalibrationOutputs(config.value(), estimates, (tmp.path() / "calibration.yaml").string(),
                                      calibrated)
                  .ok());
  auto back = config::loadRunConfig(calibrated);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back.value().ekf.nhc);
  EXPECT_LE((back.value().ekf.nhc_mounting_rpy - *estimates.mounting_rpy).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(back.value().imu.time_offset_s, -0.01);
  EXPECT_EQ(back.value().smoother.window_s, 12.0);
  EXPECT_TRUE(back.value().calibrate.mounting);
}

}  // namespace
}  // namespace tandem::app
