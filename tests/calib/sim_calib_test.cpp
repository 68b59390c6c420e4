// `tandem sim` of calibration scenarios -> the printed `tandem calib` line ->
// recovered figures against the written truth (issue 6 tolerances): Allan
// ARW/VRW within 10 %, rate-table scale within 100 ppm and 3 stated sigma,
// six-position accelerometer bias within 1 mg and scale within 500 ppm.
// Scenarios: the committed data/scenarios/calib_rate_table.yaml and
// calib_six_position.yaml, and a 10-min static log (the 1 h one is slow).
#include <cmath>
#include <cstdio>

#include "sim_calib_support.h"

namespace tandem::testing {
namespace {

const std::string kScenarios = std::string(TANDEM_SOURCE_DIR) + "/data/scenarios/";

// The automotive preset (ADIS16465 class), white noise read at tau = 1 s.
const char* kStatic10Min = R"(kind: static
seed: 31
site: {lat_deg: 52.0, h_m: 40.0}
imu: {rate_hz: 100, grade: automotive}
static: {duration_s: 600, rpy_deg: [1.0, -2.0, 70.0]}
)";

void expectWhiteNoiseWithin10Percent(const SimCalibRun& run, const char* label) {
  const YAML::Node& n = run.truth["noise"];
  for (int a = 0; a < 3; ++a) {
    const double arw = at(run.report["arw_deg_sqrt_h"], a), arw_true = at(n["arw_deg_sqrt_h"], a);
    const double vrw = at(run.report["vrw_m_s_sqrt_h"], a), vrw_true = at(n["vrw_m_s_sqrt_h"], a);
    std::printf("[figure] %s axis %c: ARW %.4f vs %.4f deg/sqrt(h) (%+.1f %%), VRW %.5f vs %.5f "
                "m/s/sqrt(h) (%+.1f %%)\n",
                label, "xyz"[a], arw, arw_true, 100 * (arw / arw_true - 1), vrw, vrw_true,
                100 * (vrw / vrw_true - 1));
    EXPECT_NEAR(arw / arw_true, 1.0, 0.10) << "axis " << a;
    EXPECT_NEAR(vrw / vrw_true, 1.0, 0.10) << "axis " << a;
    EXPECT_EQ(run.report["status"]["arw"][a].as<std::string>(), "fit");
    EXPECT_EQ(run.report["status"]["vrw"][a].as<std::string>(), "fit");
  }
}

TEST(SimCalib, StaticLogAllanRecoversWhiteNoise) {
  const TempDir dir;
  const SimCalibRun run =
      simThenCalib(dir, dir.write("static.yaml", kStatic10Min), "allan.yaml", " --no-plot");
  ASSERT_TRUE(run.report.IsDefined());
  EXPECT_NE(run.calib_line.find("calib allan "), std::string::npos) << run.calib_line;
  expectWhiteNoiseWithin10Percent(run, "static 10 min automotive");
}

TEST(SimCalib, ThreeAxisRateTableRecoversScaleAndMisalignment) {
  const TempDir dir;
  const SimCalibRun run = simThenCalib(dir, kScenarios + "calib_rate_table.yaml", "rate_table.yaml");
  ASSERT_TRUE(run.report.IsDefined());
  EXPECT_NE(run.calib_line.find("--axis x,y,z --table-axis down --lat-deg 45"), std::string::npos);
  const YAML::Node& e = run.truth["errors"];
  for (int a = 0; a < 3; ++a) {
    const YAML::Node axis = run.report["axes"][std::string(1, "xyz"[a])];
    const double scale = axis["scale_ppm"].as<double>(), sigma = axis["scale_std_ppm"].as<double>();
    const double truth = at(e["gyro_scale_ppm"], a);
    std::printf("[figure] rate table axis %c: scale %.2f vs %.2f ppm (error %+.2f ppm, stated "
                "1-sigma %.2f ppm)\n",
                "xyz"[a], scale, truth, scale - truth, sigma);
    EXPECT_LE(std::abs(scale - truth), 100.0);
    EXPECT_LE(std::abs(scale - truth), 3.0 * sigma);
    // The run config's prior of the scale factor is the stated 1-sigma.
    EXPECT_NEAR(at(run.report["imu"]["noise"]["gyro_scale_initial_std_ppm"], a), sigma, 1e-3 * sigma);
  }
  EXPECT_TRUE(run.report["misalignment_complete"].as<bool>());
  double worst = 0.0, worst_sigmas = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (r == c) continue;
      const double err = run.report["misalignment_mrad"][r][c].as<double>() -
                         e["gyro_misalignment_mrad"][r][c].as<double>();
      worst = std::max(worst, std::abs(err));
      worst_sigmas = std::max(
          worst_sigmas, std::abs(err) / run.report["misalignment_std_mrad"][r][c].as<double>());
    }
  }
  std::printf("[figure] rate table misalignment: largest error %.4f mrad (%.2f stated sigma)\n",
              worst, worst_sigmas);
  EXPECT_LT(worst_sigmas, 3.0);
}

TEST(SimCalib, SixPositionRecoversAccelBiasAndScale) {
  const TempDir dir;
  const SimCalibRun run =
      simThenCalib(dir, kScenarios + "calib_six_position.yaml", "multi_position.yaml");
  ASSERT_TRUE(run.report.IsDefined());
  EXPECT_NE(run.calib_line.find("--positions xup:0:60,xdown:65:125,"), std::string::npos)
      << run.calib_line;
  const YAML::Node& e = run.truth["errors"];
  for (int a = 0; a < 3; ++a) {
    const double bias = at(run.report["accel_bias_mg"], a), bias_true = at(e["accel_bias_mg"], a);
    const double scale = at(run.report["accel_scale_ppm"], a);
    const double scale_true = at(e["accel_scale_ppm"], a);
    const double gyro = at(run.report["gyro_bias_deg_h"], a);
    const double gyro_true = at(e["gyro_bias_deg_h"], a);
    std::printf("[figure] six-position axis %c: accel bias %.4f vs %.4f mg, scale %.1f vs %.1f "
                "ppm, gyro bias %.2f vs %.2f deg/h (+- %.2f)\n",
                "xyz"[a], bias, bias_true, scale, scale_true, gyro, gyro_true,
                at(run.report["gyro_bias_std_deg_h"], a));
    EXPECT_LE(std::abs(bias - bias_true), 1.0);
    EXPECT_LE(std::abs(scale - scale_true), 500.0);
  }
}

TEST(SimCalib, BadScenarioIsAFileLineError) {
  const TempDir dir;
  const std::string path =
      dir.write("bad.yaml", "kind: static\nstatic: {duration_s: 600, rpy: [0, 0, 0]}\n");
  std::string out;
  EXPECT_NE(runTandem("sim '" + path + "' --out '" + dir.file("sim") + "'", dir.file("o.txt"), out),
            0);
  EXPECT_NE(out.find("bad.yaml:2: unknown key 'rpy' in 'static'"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("sim/imu.txt")));
}

}  // namespace
}  // namespace tandem::testing
