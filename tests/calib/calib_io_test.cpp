// The calib reports: the imu.noise block of allan.yaml loads through
// config::loadRunConfig to the same SI values, datasheet conversions, CSV
// curves, the `initial` blocks, and complete-or-nothing output.
#include "tandem/config/calib_io.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "../io/io_test_support.h"
#include "tandem/core/units.h"
#include "tandem/config/config.h"
#include "tandem/sim/calibration_logs.h"

namespace tandem::config {
namespace {

namespace fs = std::filesystem;
namespace u = units;

using io::testing::readAll;
using io::testing::TempDir;

struct AllanRun {
  calib::AllanCurves curves;
  calib::ImuAllanFit fit;
};

AllanRun allanRun() {
  sim::StaticLogOptions o;
  o.duration_s = 1200.0;
  o.common.rate_hz = 50.0;
  o.common.errors.model = imu::errorModelPreset(imu::ImuGrade::kAutomotive);
  o.common.errors.flicker.gyro.setConstant(5.0 * u::kDegPerHourToRadPerSec);
  o.common.errors.flicker.accel.setConstant(100.0 * u::kMicroGToMPerSec2);
  o.common.errors.flicker.tau_lo = 0.01;
  AllanRun run;
  run.curves = calib::allanDeviation(sim::staticLog(o).measured);
  run.fit = calib::fitAllan(run.curves);
  return run;
}

// A run config made of `root` plus an IMU file entry, written to dir and loaded back.
Result<RunConfig> loadAsRunConfig(const TempDir& dir, YAML::Node root) {
  root["imu"]["file"] = "imu.txt";
  root["imu"]["rate_hz"] = 50;
  YAML::Emitter config;
  config << root;
  std::ofstream(dir.file("config.yaml")) << config.c_str() << "\n";
  return loadRunConfig(dir.file("config.yaml"));
}

CalibSource source() {
  CalibSource s;
  s.file = "static.txt";
  s.format = "increments";
  s.rate_hz = 50.0;
  return s;
}

TEST(CalibIo, AllanNoiseBlockLoadsAsARunConfigWithTheSameSiValues) {
  const TempDir dir;
  const AllanRun run = allanRun();
  ASSERT_TRUE(writeAllanReport(dir.path().string(), source(), run.curves, run.fit).ok());
  // Paste the imu.noise block into a run config.
  const YAML::Node report = YAML::LoadFile(dir.file("allan.yaml"));
  YAML::Emitter config;
  config << YAML::BeginMap << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  config << YAML::Key << "file" << YAML::Value << "imu.txt" << YAML::Key << "rate_hz" << YAML::Value
         << 50;
  config << YAML::Key << "noise" << YAML::Value << report["imu"]["noise"];
  config << YAML::EndMap << YAML::EndMap;
  const std::string config_path = dir.file("config.yaml");
  std::ofstream(config_path) << config.c_str() << "\n";
  const Result<RunConfig> loaded = loadRunConfig(config_path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const imu::ImuNoise& got = loaded.value().imu.noise;
  const imu::ImuNoise& want = run.fit.noise;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got.arw[a] / want.arw[a], 1.0, 1e-13);
    EXPECT_NEAR(got.vrw[a] / want.vrw[a], 1.0, 1e-13);
    EXPECT_NEAR(got.gyro_bias_std[a] / want.gyro_bias_std[a], 1.0, 1e-13);
    EXPECT_NEAR(got.accel_bias_std[a] / want.accel_bias_std[a], 1.0, 1e-13);
  }
  EXPECT_NEAR(got.corr_time / want.corr_time, 1.0, 1e-13);
}

TEST(CalibIo, AllanYamlHoldsTheDatasheetFiguresAndTheCurves) {
  const TempDir dir;
  const AllanRun run = allanRun();
  ASSERT_TRUE(writeAllanReport(dir.path().string(), source(), run.curves, run.fit).ok());
  const YAML::Node y = YAML::LoadFile(dir.file("allan.yaml"));
  for (const char* key :
       {"arw_deg_sqrt_h", "vrw_m_s_sqrt_h", "gyro_bias_instability_deg_h",
        "accel_bias_instability_mgal", "gyro_rrw_deg_h_sqrt_h", "accel_rrw_m_s2_sqrt_s"}) {
    ASSERT_TRUE(y[key].IsSequence()) << key;
    ASSERT_EQ(y[key].size(), 3u) << key;
    for (int a = 0; a < 3; ++a) {
      const double v = y[key][a].as<double>();
      EXPECT_TRUE(std::isfinite(v) && v > 0.0) << key;
    }
  }
  EXPECT_NEAR(y["arw_deg_sqrt_h"][0].as<double>() * u::kDegPerSqrtHourToRadPerSqrtSec /
                  run.fit.gyro[0].white.value,
              1.0, 1e-5);
  EXPECT_NEAR(y["vrw_m_s_sqrt_h"][1].as<double>() * u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec /
                  run.fit.accel[1].white.value,
              1.0, 1e-5);
  EXPECT_NEAR(y["gyro_bias_instability_deg_h"][2].as<double>() * u::kDegPerHourToRadPerSec /
                  run.fit.gyro[2].bias_instability.value,
              1.0, 1e-5);
  EXPECT_NEAR(y["accel_bias_instability_mgal"][0].as<double>() * 1e-5 /
                  run.fit.accel[0].bias_instability.value,
              1.0, 1e-5);
  EXPECT_EQ(y["status"]["arw"][0].as<std::string>(), "fit");
  EXPECT_TRUE(y["fits"]["gyro_x"]["white"]["tau_s"].IsSequence());
  EXPECT_GT(y["fits"]["accel_z"]["notes"].size(), 0u);
  // Curves: a header with units, one row per tau, bands around the deviation.
  const std::string csv = readAll(dir.file("allan_gyro.csv"));
  EXPECT_EQ(csv.rfind("tau_s,clusters,rel_error,x_deg_h,y_deg_h,z_deg_h,x_lo_deg_h,x_hi_deg_h", 0),
            0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            run.curves.points.size() + 1);
  EXPECT_NE(readAll(dir.file("allan_accel.csv")).find("x_m_s2"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.file("allan.yaml.tmp")));
}

TEST(CalibIo, NonFiniteValuesAreRefusedAndNothingIsWritten) {
  const TempDir dir;
  AllanRun run = allanRun();
  run.fit.gyro[1].random_walk.value = std::numeric_limits<double>::quiet_NaN();
  const Status s = writeAllanReport(dir.path().string(), source(), run.curves, run.fit);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("non-finite value for gyro_rrw_deg_h_sqrt_h"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir.path().string()));
}

TEST(CalibIo, RateTableAndMultiPositionInitialBlocksLoadAsARunConfig) {
  const TempDir dir;
  calib::RateTableResult rate;
  calib::AxisRateFit z;
  z.axis = 2;
  z.scale = 4321e-6;
  z.bias = 123.4 * u::kDegPerHourToRadPerSec;
  rate.axes.push_back(z);
  calib::MultiPositionResult mp;
  mp.gravity = 9.8;
  mp.accel_bias = Eigen::Vector3d(0.01, -0.02, 0.03);
  mp.accel_scale = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
  ASSERT_TRUE(writeRateTableReport(dir.file("rate_table.yaml"), source(), rate,
                                   calib::TableAxisDirection::kDown)
                  .ok());
  ASSERT_TRUE(writeMultiPositionReport(dir.file("multi_position.yaml"), source(), mp).ok());
  const YAML::Node r = YAML::LoadFile(dir.file("rate_table.yaml"));
  const YAML::Node m = YAML::LoadFile(dir.file("multi_position.yaml"));
  EXPECT_NEAR(r["axes"]["z"]["scale_ppm"].as<double>(), 4321.0, 1e-9);
  YAML::Emitter config;
  YAML::Node initial;
  initial["gyro_bias_deg_h"] = r["initial"]["gyro_bias_deg_h"];
  initial["gyro_scale_ppm"] = r["initial"]["gyro_scale_ppm"];
  initial["accel_bias_mgal"] = m["initial"]["accel_bias_mgal"];
  initial["accel_scale_ppm"] = m["initial"]["accel_scale_ppm"];
  config << YAML::BeginMap << YAML::Key << "imu" << YAML::Value << YAML::BeginMap << YAML::Key
         << "file" << YAML::Value << "imu.txt" << YAML::Key << "rate_hz" << YAML::Value << 50
         << YAML::EndMap;
  config << YAML::Key << "initial" << YAML::Value << initial << YAML::EndMap;
  std::ofstream(dir.file("config.yaml")) << config.c_str() << "\n";
  const Result<RunConfig> loaded = loadRunConfig(dir.file("config.yaml"));
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const InitialConfig& init = loaded.value().initial;
  EXPECT_NEAR(init.gyro_scale.z(), 4321e-6, 1e-12);
  EXPECT_NEAR(init.gyro_bias.z() / z.bias, 1.0, 1e-7);
  EXPECT_EQ(init.gyro_bias.x(), 0.0);
  EXPECT_NEAR((init.accel_bias - mp.accel_bias).norm(), 0.0, 1e-9);
  EXPECT_NEAR((init.accel_scale - mp.accel_scale).norm(), 0.0, 1e-12);
  // One axis on the table: no gyro scale prior, and a note says why.
  EXPECT_FALSE(r["imu"]);
  EXPECT_NE(r["notes"][0].as<std::string>().find("imu.noise not written"), std::string::npos);
}

// All three axes on the table: rate_table.yaml's imu.noise holds the gyro scale prior (the fit's
// 1-sigma, drift a tenth of it) and loads as a run config.
TEST(CalibIo, ThreeAxisRateTableWritesTheGyroScalePrior) {
  const TempDir dir;
  calib::RateTableResult rate;
  for (int a = 0; a < 3; ++a) {
    calib::AxisRateFit f;
    f.axis = a;
    f.scale = 1e-3 * (a + 1);
    f.scale_std = 1e-6 * (a + 2);
    rate.axes.push_back(f);
  }
  ASSERT_TRUE(writeRateTableReport(dir.file("rate_table.yaml"), source(), rate,
                                   calib::TableAxisDirection::kUp)
                  .ok());
  const YAML::Node r = YAML::LoadFile(dir.file("rate_table.yaml"));
  YAML::Node root;
  root["imu"]["noise"] = r["imu"]["noise"];
  root["initial"]["gyro_scale_ppm"] = r["initial"]["gyro_scale_ppm"];
  const Result<RunConfig> loaded = loadAsRunConfig(dir, root);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const imu::ImuNoise& n = loaded.value().imu.noise;
  ASSERT_TRUE(n.gyro_scale_initial_std);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR((*n.gyro_scale_initial_std)[a], 1e-6 * (a + 2), 1e-13) << a;
    EXPECT_NEAR(n.gyro_scale_std[a], 1e-7 * (a + 2), 1e-14) << a;
    EXPECT_NEAR(loaded.value().initial.gyro_scale[a], 1e-3 * (a + 1), 1e-12) << a;
  }
}

// multi-position --allan: the drift read back from allan.yaml, and multi_position.yaml's imu.noise
// priors sqrt(sigma^2 + 2 B^2 + K^2 D / 3) loading as a run config.
TEST(CalibIo, MultiPositionPriorsFromTheAllanDriftLoadAsARunConfig) {
  const TempDir dir;
  const AllanRun run = allanRun();
  ASSERT_TRUE(writeAllanReport(dir.path().string(), source(), run.curves, run.fit).ok());
  const Result<InRunInstability> in_run = readAllanInstability(dir.file("allan.yaml"));
  ASSERT_TRUE(in_run.ok()) << in_run.error().message;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(in_run.value().gyro[a] / run.fit.gyro_drift.instability[a], 1.0, 1e-13);
    EXPECT_NEAR(in_run.value().accel[a] / run.fit.accel_drift.instability[a], 1.0, 1e-13);
    EXPECT_NEAR(in_run.value().accel_rrw[a], run.fit.accel_drift.rrw[a],
                1e-13 * run.fit.accel_drift.rrw[a]);
  }
  calib::MultiPositionResult mp;
  mp.gravity = 9.8;
  mp.gyro_bias_std = Eigen::Vector3d(1.0, 2.0, 3.0) * u::kDegPerHourToRadPerSec;
  mp.accel_bias_std = Eigen::Vector3d(1e-4, 2e-4, 3e-4);
  mp.accel_scale_std = Eigen::Vector3d(10e-6, 20e-6, 30e-6);
  calib::PositionSegment last;
  last.mean.t1 = Timestamp{}.plusSeconds(600.0);
  mp.segments.push_back(last);
  InRunInstability drift;
  drift.gyro = Eigen::Vector3d::Constant(2.0 * u::kDegPerHourToRadPerSec);
  drift.accel = Eigen::Vector3d::Constant(3e-4);
  drift.accel_rrw = Eigen::Vector3d::Constant(2e-5);
  ASSERT_TRUE(writeMultiPositionReport(dir.file("mp.yaml"), source(), mp, drift).ok());
  const YAML::Node m = YAML::LoadFile(dir.file("mp.yaml"));
  YAML::Node root;
  root["imu"]["noise"] = m["imu"]["noise"];
  const Result<RunConfig> loaded = loadAsRunConfig(dir, root);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const imu::ImuNoise& n = loaded.value().imu.noise;
  ASSERT_TRUE(n.gyro_bias_initial_std && n.accel_bias_initial_std && n.accel_scale_initial_std);
  EXPECT_NEAR(n.gyro_bias_initial_std->z() / u::kDegPerHourToRadPerSec, std::sqrt(9.0 + 8.0),
              1e-6);
  EXPECT_NEAR(n.accel_bias_initial_std->x(), std::sqrt(1e-8 + 18e-8 + 4e-10 * 600.0 / 3.0), 1e-11);
  EXPECT_NEAR(n.accel_scale_initial_std->y(), 20e-6, 1e-12);
  EXPECT_NEAR(n.accel_scale_std.y(), 2e-6, 1e-12);
  // Without --allan: no bias priors.
  ASSERT_TRUE(writeMultiPositionReport(dir.file("mp2.yaml"), source(), mp).ok());
  EXPECT_FALSE(YAML::LoadFile(dir.file("mp2.yaml"))["imu"]["noise"]["gyro_bias_initial_std_deg_h"]);
}

}  // namespace
}  // namespace tandem::config
