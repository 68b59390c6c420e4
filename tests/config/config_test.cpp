#include "tandem/config/config.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "../io/io_test_support.h"
#include "tandem/core/units.h"

namespace tandem::config {
namespace {

using io::testing::TempDir;
namespace u = units;
namespace fs = std::filesystem;

constexpr const char* kFullTandem = R"(# a complete Tandem config
imu:
  file: imu.txt
  format: increments          # or: rates
  rate_hz: 200
  mounting_rpy_deg: [180, 0, 180]
  time_offset_s: -0.125
  noise: {arw_deg_sqrt_h: 0.2, vrw_m_s_sqrt_h: 0.1, gyro_bias_std_deg_h: 20, accel_bias_std_mgal: 3000,
          gyro_scale_std_ppm: 1000, accel_scale_std_ppm: [1000, 2000, 3000], corr_time_h: 1.0}
gnss:
  file: gnss.pos
  format: rtklib
  lever_arm_m: [1.72, 0.30, -1.49]
  use_velocity: false
initial:
  time_s: 0.005
  lat_deg: 51.0964178
  lon_deg: -114.3630803
  h_m: 1182.908
  vel_ned_m_s: [8.57, 5.13, -0.44]
  rpy_deg: [-0.34, 2.52, 30.88]
  pos_std_m: [0.5, 0.5, 1.0]
  vel_std_m_s: 0.1
  rpy_std_deg: [0.5, 0.5, 1.0]
  align: motion
  gyro_bias_deg_h: [1, 2, 3]
  accel_bias_mgal: 100
  gyro_scale_ppm: [0, 0, 0]
  accel_scale_ppm: [10, 20, 30]
end_time_s: 1000.0
output_dir: out
ekf:
  mode: feedforward
  gate_probability: 0.999
  nhc: true
  nhc_std_m_s: [0.2, 0.5]
  nhc_mounting_rpy_deg: [0, 1.5, -2]
smoother: {window_s: 20, robust_loss: cauchy}
calibrate: {time_offset: true, mounting_std_deg: 2}
)";

TEST(LoadRunConfig, TandemDialectAllKeysInSi) {
  TempDir dir;
  const std::string path = dir.write("run.yaml", kFullTandem);
  const Result<RunConfig> loaded = loadRunConfig(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const RunConfig& c = loaded.value();
  EXPECT_EQ(c.dialect, "tandem");
  EXPECT_EQ(c.source_path, path);
  EXPECT_EQ(c.imu.file, (dir.path() / "imu.txt").string());  // relative to the config file
  EXPECT_EQ(c.imu.format, ImuConfig::Format::kIncrements);
  EXPECT_DOUBLE_EQ(c.imu.rate_hz, 200.0);
  EXPECT_TRUE(c.imu.mounting_rpy.isApprox(Eigen::Vector3d(u::kPi, 0.0, u::kPi)));
  EXPECT_DOUBLE_EQ(c.imu.time_offset_s, -0.125);
  const imu::ImuNoise& n = c.imu.noise;
  EXPECT_DOUBLE_EQ(n.arw.x(), 0.2 * u::kDegToRad / 60.0);           // rad/sqrt(s)
  EXPECT_DOUBLE_EQ(n.vrw.y(), 0.1 / 60.0);                           // m/s/sqrt(s)
  EXPECT_DOUBLE_EQ(n.gyro_bias_std.z(), 20.0 * u::kDegToRad / 3600.0);  // rad/s
  EXPECT_DOUBLE_EQ(n.accel_bias_std.x(), 3000.0 * 1e-5);             // m/s^2
  EXPECT_DOUBLE_EQ(n.gyro_scale_std.x(), 1e-3);
  EXPECT_EQ(n.accel_scale_std, Eigen::Vector3d(1e-3, 2e-3, 3e-3));
  EXPECT_DOUBLE_EQ(n.corr_time, 3600.0);
  ASSERT_TRUE(c.gnss.has_value());
  EXPECT_EQ(c.gnss->file, (dir.path() / "gnss.pos").string());
  EXPECT_EQ(c.gnss->format, GnssConfig::Format::kRtklib);
  EXPECT_EQ(c.gnss->p_b_a_b, Eigen::Vector3d(1.72, 0.30, -1.49));
  EXPECT_FALSE(c.gnss->use_velocity);
  const InitialConfig& i = c.initial;
  EXPECT_DOUBLE_EQ(*i.time_s, 0.005);
  EXPECT_DOUBLE_EQ(i.p_llh->x(), 51.0964178 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(i.p_llh->y(), -114.3630803 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(i.p_llh->z(), 1182.908);
  EXPECT_EQ(*i.v_n, Eigen::Vector3d(8.57, 5.13, -0.44));
  EXPECT_DOUBLE_EQ(i.rpy->z(), 30.88 * u::kDegToRad);
  EXPECT_EQ(i.vel_std_n, Eigen::Vector3d::Constant(0.1));  // scalar for all axes
  EXPECT_DOUBLE_EQ(i.rpy_std.z(), 1.0 * u::kDegToRad);
  EXPECT_EQ(i.align, "motion");
  EXPECT_DOUBLE_EQ(i.gyro_bias.y(), 2.0 * u::kDegToRad / 3600.0);
  EXPECT_EQ(i.accel_bias, Eigen::Vector3d::Constant(100.0 * 1e-5));
  EXPECT_DOUBLE_EQ(i.accel_scale.z(), 30e-6);
  EXPECT_DOUBLE_EQ(*c.end_time_s, 1000.0);
  EXPECT_EQ(c.output_dir, (dir.path() / "out").string());
  EXPECT_EQ(c.ekf.mode, "feedforward");
  EXPECT_EQ(c.ekf.gate_probability, 0.999);
  EXPECT_TRUE(c.ekf.nhc);
  EXPECT_EQ(c.ekf.nhc_std, Eigen::Vector2d(0.2, 0.5));
  EXPECT_DOUBLE_EQ(c.ekf.nhc_mounting_rpy.y(), 1.5 * u::kDegToRad);
  EXPECT_EQ(c.smoother.window_s, 20.0);
  EXPECT_EQ(c.smoother.robust_loss, "cauchy");
  EXPECT_TRUE(c.calibrate.time_offset);
  EXPECT_FALSE(c.calibrate.lever_arm);
  EXPECT_DOUBLE_EQ(c.calibrate.mounting_std, 2.0 * u::kDegToRad);
}

TEST(LoadRunConfig, MinimalConfigUsesDefaultsWithANote) {
  TempDir dir;
  const std::string path = dir.write("min.yaml", "imu: {file: /abs/imu.txt, rate_hz: 100}\n");
  const Result<RunConfig> loaded = loadRunConfig(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded.value().imu.file, "/abs/imu.txt");
  EXPECT_FALSE(loaded.value().gnss.has_value());
  EXPECT_FALSE(loaded.value().initial.p_llh.has_value());
  EXPECT_FALSE(loaded.value().end_time_s.has_value());
  EXPECT_EQ(loaded.value().initial.align, "none");
  ASSERT_EQ(loaded.value().notes.size(), 1u);
  EXPECT_NE(loaded.value().notes[0].find("imu.noise not given"), std::string::npos);
}

struct BadConfig {
  const char* name;
  const char* yaml;
  std::vector<const char*> expected;
};

class RunConfigBadInput : public ::testing::TestWithParam<BadConfig> {};

TEST_P(RunConfigBadInput, FailsWithFileLineAndExpectation) {
  TempDir dir;
  const BadConfig& c = GetParam();
  const std::string path = dir.write("bad.yaml", c.yaml);
  const Result<RunConfig> loaded = loadRunConfig(path);
  ASSERT_FALSE(loaded.ok()) << c.name;
  EXPECT_NE(loaded.error().message.find("bad.yaml"), std::string::npos) << loaded.error().message;
  for (const char* part : c.expected) {
    EXPECT_NE(loaded.error().message.find(part), std::string::npos)
        << c.name << ": '" << loaded.error().message << "' lacks '" << part << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(
    FailureModes, RunConfigBadInput,
    ::testing::Values(
        BadConfig{"unknown_nested", "imu:\n  file: a\n  rate_hz: 200\n  foo: 1\n",
                  {"bad.yaml:4:", "unknown key 'foo' in 'imu'", "expected one of: file, format, rate_hz"}},
        BadConfig{"unknown_top", "imu: {file: a, rate_hz: 1}\nimu_file: x\n",
                  {"bad.yaml:2:", "unknown key 'imu_file' in the top level"}},
        BadConfig{"unknown_noise", "imu:\n  file: a\n  rate_hz: 1\n  noise:\n    arw: 0.1\n",
                  {"bad.yaml:5:", "unknown key 'arw' in 'imu.noise'", "arw_deg_sqrt_h"}},
        BadConfig{"missing_file", "imu:\n  rate_hz: 200\n", {"bad.yaml:2:", "missing required key 'file' in 'imu'"}},
        BadConfig{"missing_rate", "imu:\n  file: a\n", {"bad.yaml:2:", "missing required key 'rate_hz'"}},
        BadConfig{"missing_imu", "gnss: {file: g}\n", {"bad.yaml:1:", "missing required section 'imu'"}},
        BadConfig{"wrong_type", "imu:\n  file: a\n  rate_hz: fast\n",
                  {"bad.yaml:3:", "imu.rate_hz: expected a finite number", "'fast'"}},
        BadConfig{"negative_rate", "imu:\n  file: a\n  rate_hz: -200\n", {"bad.yaml:3:", "expected a value > 0"}},
        BadConfig{"vector_length", "imu: {file: a, rate_hz: 1}\ninitial:\n  rpy_deg: [1, 2]\n",
                  {"bad.yaml:3:", "initial.rpy_deg: expected a sequence of 3 numbers", "found 2 elements"}},
        BadConfig{"vector_element", "imu: {file: a, rate_hz: 1}\ninitial:\n  vel_ned_m_s:\n    - 1\n    - x\n    - 3\n",
                  {"bad.yaml:5:", "initial.vel_ned_m_s[1]: expected a finite number", "'x'"}},
        BadConfig{"negative_std", "imu: {file: a, rate_hz: 1}\ninitial:\n  pos_std_m: [1, -1, 1]\n",
                  {"bad.yaml:3:", "initial.pos_std_m[1]: expected a value >= 0", "-1"}},
        BadConfig{"negative_noise", "imu:\n  file: a\n  rate_hz: 1\n  noise: {vrw_m_s_sqrt_h: -0.1}\n",
                  {"bad.yaml:4:", "imu.noise.vrw_m_s_sqrt_h: expected a value >= 0"}},
        BadConfig{"bad_choice", "imu: {file: a, rate_hz: 1, format: binary}\n",
                  {"bad.yaml:1:", "imu.format: expected one of increments, rates", "'binary'"}},
        BadConfig{"bad_align", "imu: {file: a, rate_hz: 1}\ninitial: {align: maybe}\n",
                  {"bad.yaml:2:", "initial.align: expected one of none, static, motion"}},
        BadConfig{"bad_bool", "imu: {file: a, rate_hz: 1}\ngnss: {file: g, use_velocity: 2}\n",
                  {"bad.yaml:2:", "gnss.use_velocity: expected true or false"}},
        BadConfig{"partial_position", "imu: {file: a, rate_hz: 1}\ninitial:\n  lat_deg: 51\n",
                  {"bad.yaml:3:", "missing required key 'lon_deg' in 'initial'"}},
        BadConfig{"latitude_range", "imu: {file: a, rate_hz: 1}\ninitial: {lat_deg: 91, lon_deg: 0, h_m: 0}\n",
                  {"bad.yaml:2:", "latitude in [-89.9, 89.9]"}},
        BadConfig{"duplicate", "imu:\n  file: a\n  rate_hz: 1\n  rate_hz: 2\n", {"bad.yaml:4:", "duplicate key 'rate_hz'"}},
        BadConfig{"section_not_map", "imu: imu.txt\n", {"bad.yaml:1:", "expected 'imu' to be a map"}},
        BadConfig{"reserved_not_map", "imu: {file: a, rate_hz: 1}\nekf: 3\n", {"bad.yaml:2:", "'ekf' to be a map"}},
        // The estimators' sections are checked by the same load (these keys were once kept unread).
        BadConfig{"ekf_unknown", "imu: {file: a, rate_hz: 1}\nekf:\n  nhc: true\n  feedback: closed\n",
                  {"bad.yaml:4:", "unknown key 'feedback' in 'ekf'"}},
        BadConfig{"ekf_old_key", "imu: {file: a, rate_hz: 1}\nekf: {gnss_gate_sigma: 5}\n",
                  {"bad.yaml:2:", "unknown key 'gnss_gate_sigma' in 'ekf'"}},
        BadConfig{"smoother_unknown", "imu: {file: a, rate_hz: 1}\nsmoother:\n  window_seconds: 30\n",
                  {"bad.yaml:3:", "unknown key 'window_seconds' in 'smoother'"}},
        BadConfig{"calibrate_unknown", "imu: {file: a, rate_hz: 1}\ncalibrate:\n  time_ofset: true\n",
                  {"bad.yaml:3:", "unknown key 'time_ofset' in 'calibrate'"}},
        BadConfig{"ekf_bad_value", "imu: {file: a, rate_hz: 1}\nekf:\n  gate_probability: 1\n",
                  {"bad.yaml:3:", "ekf.gate_probability must be below 1"}},
        BadConfig{"syntax", "imu:\n  file: a\n  rate_hz: [1, 2\n", {"bad.yaml:", "YAML syntax error"}},
        BadConfig{"syntax_line", "imu: {file: a, rate_hz: 1}\ninitial:\n  h_m: 1\n   lat_deg: 2\n",
                  {"bad.yaml:4:", "YAML syntax error"}},
        BadConfig{"empty", "", {"bad.yaml", "empty config"}},
        BadConfig{"not_a_map", "- 1\n- 2\n", {"bad.yaml:1:", "expected the top level to be a map"}},
        BadConfig{"kfgins_unknown", "imupath: a\nimudatarate: 200\nwindows: 30\n",
                  {"bad.yaml:3:", "unknown key 'windows' in the top level", "imupath"}},
        BadConfig{"kfgins_rate", "imupath: a\n", {"bad.yaml:1:", "missing required key 'imudatarate'"}},
        BadConfig{"kfgins_noise", "imupath: a\nimudatarate: 200\nimunoise:\n  arw: [1, 2]\n",
                  {"bad.yaml:4:", "imunoise.arw: expected a number or a sequence of 3 numbers"}}));

TEST(LoadRunConfig, MissingFile) {
  EXPECT_ERROR_HAS(loadRunConfig("/nonexistent/run.yaml"), "/nonexistent/run.yaml", "cannot open");
}

// The KF-GINS sample configuration (i2Nav-WHU/KF-GINS dataset/kf-gins.yaml), abridged comments.
constexpr const char* kKfGins = R"(# KF-GINS configuration file
imupath: "./dataset/Leador-A15.txt"
gnsspath: "./dataset/GNSS-RTK.txt"
outputpath: "./dataset"
imudatalen: 7
imudatarate: 200
starttime: 456300
endtime: -1
initpos: [ 30.4447873701, 114.4718632047, 20.899 ]
initvel: [ 0.0, 0.0, 0.0 ]
initatt: [ 0.85421502, -2.03480295, 185.70235133 ]
initgyrbias: [ 0, 0, 0 ]    # [deg/h]
initaccbias: [ 0, 0, 0 ]    # [mGal]
initgyrscale: [ 0, 0, 0 ]   # [ppm]
initaccscale: [ 0, 0, 0 ]   # [ppm]
initposstd: [ 0.005, 0.004, 0.008 ]
initvelstd: [ 0.003, 0.004, 0.004 ]
initattstd: [ 0.003, 0.003, 0.023 ]
initbgstd: [ 1, 1, 1 ]
imunoise:
  arw: [0.003, 0.003, 0.003]          # [deg/sqrt(hr)]
  vrw: [0.03, 0.03, 0.03]          # [m/s/sqrt(hr)]
  gbstd: [0.027, 0.027, 0.027]        # [deg/hr]
  abstd: [15.0, 15.0, 15.0]     # [mGal]
  gsstd: [300.0, 300.0, 300.0]  # [ppm]
  asstd: [300.0, 300.0, 300.0]  # [ppm]
  corrtime: 4.0                    # [hr]
antlever:  [ 0.136, -0.301, -0.184 ]
isuseoutage: true
outagetime: 357900
outagelen: 60
outageperiod: 150
)";

TEST(LoadRunConfig, KfGinsDialect) {
  TempDir dir;
  fs::create_directories(dir.path() / "dataset");
  const std::string path = dir.write("kf-gins.yaml", kKfGins);
  std::ofstream(dir.file("dataset/Leador-A15.txt")) << "";
  const Result<RunConfig> loaded = loadRunConfig(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const RunConfig& c = loaded.value();
  EXPECT_EQ(c.dialect, "kf-gins");
  EXPECT_EQ(c.imu.file, (dir.path() / "dataset/Leador-A15.txt").string());
  EXPECT_EQ(c.imu.format, ImuConfig::Format::kIncrements);
  EXPECT_DOUBLE_EQ(c.imu.rate_hz, 200.0);
  EXPECT_EQ(c.imu.mounting_rpy, Eigen::Vector3d::Zero());
  ASSERT_TRUE(c.gnss.has_value());
  EXPECT_EQ(c.gnss->file, (dir.path() / "dataset/GNSS-RTK.txt").string());
  EXPECT_EQ(c.gnss->format, GnssConfig::Format::kI2nav);
  EXPECT_FALSE(c.gnss->use_velocity);
  EXPECT_EQ(c.gnss->p_b_a_b, Eigen::Vector3d(0.136, -0.301, -0.184));
  EXPECT_EQ(c.output_dir, (dir.path() / "dataset").string());
  EXPECT_DOUBLE_EQ(*c.initial.time_s, 456300.0);
  EXPECT_FALSE(c.end_time_s.has_value());  // -1: to the end
  EXPECT_DOUBLE_EQ(c.initial.p_llh->x(), 30.4447873701 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(c.initial.rpy->z(), 185.70235133 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(c.initial.pos_std_n.y(), 0.004);
  EXPECT_DOUBLE_EQ(c.initial.rpy_std.z(), 0.023 * u::kDegToRad);
  EXPECT_DOUBLE_EQ(c.imu.noise.arw.x(), 0.003 * u::kDegToRad / 60.0);
  EXPECT_DOUBLE_EQ(c.imu.noise.vrw.x(), 0.03 / 60.0);
  EXPECT_DOUBLE_EQ(c.imu.noise.gyro_bias_std.x(), 0.027 * u::kDegToRad / 3600.0);
  EXPECT_DOUBLE_EQ(c.imu.noise.accel_bias_std.x(), 15.0e-5);
  EXPECT_DOUBLE_EQ(c.imu.noise.gyro_scale_std.x(), 300e-6);
  EXPECT_DOUBLE_EQ(c.imu.noise.corr_time, 4.0 * 3600.0);
  // initbgstd and the four OB_GINS outage keys are accepted and noted.
  std::size_t ignored = 0;
  for (const std::string& note : c.notes) ignored += note.find("accepted and ignored") != std::string::npos;
  EXPECT_EQ(ignored, 5u);
}

TEST(LoadRunConfig, KfGinsPathsFallBackToTheWorkingDirectory) {
  TempDir dir;
  fs::create_directories(dir.path() / "cfg");
  fs::create_directories(dir.path() / "dataset");
  std::ofstream(dir.file("dataset/imu.txt")) << "";
  const std::string path = dir.write("cfg/k.yaml", "imupath: ./dataset/imu.txt\nimudatarate: 200\n");
  const fs::path old_cwd = fs::current_path();
  fs::current_path(dir.path());
  const Result<RunConfig> loaded = loadRunConfig(path);
  fs::current_path(old_cwd);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded.value().imu.file, "dataset/imu.txt");
  ASSERT_FALSE(loaded.value().notes.empty());
  EXPECT_NE(loaded.value().notes[0].find("working directory"), std::string::npos);
  EXPECT_NE(loaded.value().notes[0].find("k.yaml:1"), std::string::npos);
}

void expectVectorNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-14 * std::max(1.0, b.cwiseAbs().maxCoeff())) << a.transpose() << " vs " << b.transpose();
}

TEST(WriteRunConfig, RoundTripReadsBackTheSameValues) {
  TempDir dir;
  const Result<RunConfig> original = loadRunConfig(dir.write("in.yaml", kFullTandem));
  ASSERT_TRUE(original.ok()) << original.error().message;
  RunConfig to_write = original.value();
  to_write.imu.file = "imu.txt";  // as `tandem sim` writes them: relative to the new config
  to_write.gnss->file = "gnss.pos";
  to_write.output_dir = "out";
  to_write.smoother.num_threads = 3;  // changed in memory: written from the typed value
  fs::create_directories(dir.path() / "case");
  const std::string path = dir.file("case/run.yaml");
  ASSERT_TRUE(writeRunConfig(path, to_write).ok());
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Result<RunConfig> back = loadRunConfig(path);
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << io::testing::readAll(path);
  const RunConfig& a = original.value();
  const RunConfig& b = back.value();
  EXPECT_EQ(b.imu.file, (dir.path() / "case/imu.txt").string());
  EXPECT_EQ(b.gnss->file, (dir.path() / "case/gnss.pos").string());
  EXPECT_EQ(b.output_dir, (dir.path() / "case/out").string());
  EXPECT_EQ(b.imu.format, a.imu.format);
  EXPECT_EQ(b.imu.rate_hz, a.imu.rate_hz);
  expectVectorNear(b.imu.mounting_rpy, a.imu.mounting_rpy);
  EXPECT_EQ(b.imu.time_offset_s, a.imu.time_offset_s);
  expectVectorNear(b.imu.noise.arw, a.imu.noise.arw);
  expectVectorNear(b.imu.noise.vrw, a.imu.noise.vrw);
  expectVectorNear(b.imu.noise.gyro_bias_std, a.imu.noise.gyro_bias_std);
  expectVectorNear(b.imu.noise.accel_bias_std, a.imu.noise.accel_bias_std);
  expectVectorNear(b.imu.noise.gyro_scale_std, a.imu.noise.gyro_scale_std);
  expectVectorNear(b.imu.noise.accel_scale_std, a.imu.noise.accel_scale_std);
  EXPECT_NEAR(b.imu.noise.corr_time, a.imu.noise.corr_time, 1e-10);
  EXPECT_EQ(b.gnss->format, a.gnss->format);
  EXPECT_EQ(b.gnss->p_b_a_b, a.gnss->p_b_a_b);
  EXPECT_EQ(b.gnss->use_velocity, a.gnss->use_velocity);
  EXPECT_EQ(*b.initial.time_s, *a.initial.time_s);
  expectVectorNear(*b.initial.p_llh, *a.initial.p_llh);
  expectVectorNear(*b.initial.v_n, *a.initial.v_n);
  expectVectorNear(*b.initial.rpy, *a.initial.rpy);
  expectVectorNear(b.initial.pos_std_n, a.initial.pos_std_n);
  expectVectorNear(b.initial.vel_std_n, a.initial.vel_std_n);
  expectVectorNear(b.initial.rpy_std, a.initial.rpy_std);
  EXPECT_EQ(b.initial.align, a.initial.align);
  expectVectorNear(b.initial.gyro_bias, a.initial.gyro_bias);
  expectVectorNear(b.initial.accel_bias, a.initial.accel_bias);
  expectVectorNear(b.initial.gyro_scale, a.initial.gyro_scale);
  expectVectorNear(b.initial.accel_scale, a.initial.accel_scale);
  EXPECT_EQ(*b.end_time_s, *a.end_time_s);
  EXPECT_EQ(b.ekf.mode, a.ekf.mode);
  EXPECT_EQ(b.ekf.gate_probability, a.ekf.gate_probability);
  EXPECT_EQ(b.ekf.nhc, a.ekf.nhc);
  EXPECT_EQ(b.ekf.nhc_std, a.ekf.nhc_std);
  expectVectorNear(b.ekf.nhc_mounting_rpy, a.ekf.nhc_mounting_rpy);
  EXPECT_EQ(b.ekf.gsf_yaw_std, a.ekf.gsf_yaw_std);  // a default: not written, read back as the default
  EXPECT_EQ(b.smoother.window_s, a.smoother.window_s);
  EXPECT_EQ(b.smoother.robust_loss, a.smoother.robust_loss);
  EXPECT_EQ(b.smoother.max_iterations, a.smoother.max_iterations);
  EXPECT_EQ(b.smoother.num_threads, 3);
  EXPECT_EQ(b.calibrate.time_offset, a.calibrate.time_offset);
  EXPECT_EQ(b.calibrate.lever_arm, a.calibrate.lever_arm);
  EXPECT_NEAR(b.calibrate.mounting_std, a.calibrate.mounting_std, 1e-16);
  // Human-readable numbers, not 17-digit noise.
  const std::string text = io::testing::readAll(path);
  EXPECT_NE(text.find("30.88"), std::string::npos) << text;
  EXPECT_EQ(text.find("30.880000000000003"), std::string::npos) << text;
}

// Every key of the ekf:, smoother: and calibrate: tables set away from its default is written and
// read back (one key table per section serves the parser and the writer).
TEST(WriteRunConfig, EverySectionKeyRoundTrips) {
  TempDir dir;
  const Result<RunConfig> base = loadRunConfig(dir.write("in.yaml", kFullTandem));
  ASSERT_TRUE(base.ok()) << base.error().message;
  RunConfig c = base.value();
  EkfConfig& e = c.ekf;
  e.mode = "feedforward";
  e.gate_probability = 0.99;
  e.gate_reopen_after = 7;
  e.float_std_factor = 2.5;
  e.single_std_factor = 12.0;
  e.lever_rate_window = 0.04;
  e.align_min_speed = 2.0;
  e.align_static_speed = 0.3;
  e.align_max_static = 40.0;
  e.gyrocompass = true;
  e.gsf_models = 12;
  e.gsf_yaw_std = 0.05;
  e.gsf_nhc = true;
  e.nhc = true;
  e.nhc_std = Eigen::Vector2d(0.2, 0.3);
  e.nhc_rate_hz = 5.0;
  e.nhc_p_b_c_b = Eigen::Vector3d(-1.0, 0.1, 0.5);
  e.nhc_mounting_rpy = Eigen::Vector3d(0.01, -0.02, 0.03);
  e.zupt = true;
  e.zupt_rate_hz = 2.0;
  e.zupt_std = 0.03;
  e.zaru_std = 0.001;
  e.static_window = 0.5;
  e.static_gyro_std = 0.02;
  e.static_accel_std = 0.07;
  e.static_max_rate = 0.03;
  SmootherConfig& m = c.smoother;
  m.window_s = 20.0;
  m.window_max_iterations = 4;
  m.window_function_tolerance = 1e-5;
  m.window_solve_every = 3;
  m.window_model_stop = true;
  m.window_newton_stop = false;
  m.outage_node_spacing_s = 0.5;
  m.robust_loss = "cauchy";
  m.loss_scale = 2.0;
  m.chi2_probability = 0.999;
  m.outlier_action = "reweight";
  m.max_iterations = 40;
  m.function_tolerance = 1e-9;
  m.covariance = "ceres";
  m.initializer = "dead_reckoning";
  m.num_threads = 2;
  CalibrateConfig& k = c.calibrate;
  k.time_offset = true;
  k.lever_arm = true;
  k.mounting = true;
  k.time_offset_std = 0.1;
  k.lever_arm_std = 0.5;
  k.mounting_std = 0.04;
  const std::string path = dir.file("run.yaml");
  ASSERT_TRUE(writeRunConfig(path, c).ok());
  const Result<RunConfig> back = loadRunConfig(path);
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << io::testing::readAll(path);
  const EkfConfig& be = back.value().ekf;
  EXPECT_EQ(be.mode, e.mode);
  EXPECT_EQ(be.gate_probability, e.gate_probability);
  EXPECT_EQ(be.gate_reopen_after, e.gate_reopen_after);
  EXPECT_EQ(be.float_std_factor, e.float_std_factor);
  EXPECT_EQ(be.single_std_factor, e.single_std_factor);
  EXPECT_EQ(be.lever_rate_window, e.lever_rate_window);
  EXPECT_EQ(be.align_min_speed, e.align_min_speed);
  EXPECT_EQ(be.align_static_speed, e.align_static_speed);
  EXPECT_EQ(be.align_max_static, e.align_max_static);
  EXPECT_EQ(be.gyrocompass, e.gyrocompass);
  EXPECT_EQ(be.gsf_models, e.gsf_models);
  EXPECT_NEAR(be.gsf_yaw_std, e.gsf_yaw_std, 1e-15);
  EXPECT_EQ(be.gsf_nhc, e.gsf_nhc);
  EXPECT_EQ(be.nhc, e.nhc);
  EXPECT_EQ(be.nhc_std, e.nhc_std);
  EXPECT_EQ(be.nhc_rate_hz, e.nhc_rate_hz);
  EXPECT_EQ(be.nhc_p_b_c_b, e.nhc_p_b_c_b);
  expectVectorNear(be.nhc_mounting_rpy, e.nhc_mounting_rpy);
  EXPECT_EQ(be.zupt, e.zupt);
  EXPECT_EQ(be.zupt_rate_hz, e.zupt_rate_hz);
  EXPECT_EQ(be.zupt_std, e.zupt_std);
  EXPECT_NEAR(be.zaru_std, e.zaru_std, 1e-15);
  EXPECT_EQ(be.static_window, e.static_window);
  EXPECT_NEAR(be.static_gyro_std, e.static_gyro_std, 1e-15);
  EXPECT_EQ(be.static_accel_std, e.static_accel_std);
  EXPECT_NEAR(be.static_max_rate, e.static_max_rate, 1e-15);
  const SmootherConfig& bm = back.value().smoother;
  EXPECT_EQ(bm.window_s, m.window_s);
  EXPECT_EQ(bm.window_max_iterations, m.window_max_iterations);
  EXPECT_EQ(bm.window_function_tolerance, m.window_function_tolerance);
  EXPECT_EQ(bm.window_solve_every, m.window_solve_every);
  EXPECT_EQ(bm.window_model_stop, m.window_model_stop);
  EXPECT_EQ(bm.window_newton_stop, m.window_newton_stop);
  EXPECT_EQ(bm.outage_node_spacing_s, m.outage_node_spacing_s);
  EXPECT_EQ(bm.robust_loss, m.robust_loss);
  EXPECT_EQ(bm.loss_scale, m.loss_scale);
  EXPECT_EQ(bm.chi2_probability, m.chi2_probability);
  EXPECT_EQ(bm.outlier_action, m.outlier_action);
  EXPECT_EQ(bm.max_iterations, m.max_iterations);
  EXPECT_EQ(bm.function_tolerance, m.function_tolerance);
  EXPECT_EQ(bm.covariance, m.covariance);
  EXPECT_EQ(bm.initializer, m.initializer);
  EXPECT_EQ(bm.num_threads, m.num_threads);
  const CalibrateConfig& bk = back.value().calibrate;
  EXPECT_EQ(bk.time_offset, k.time_offset);
  EXPECT_EQ(bk.lever_arm, k.lever_arm);
  EXPECT_EQ(bk.mounting, k.mounting);
  EXPECT_EQ(bk.time_offset_std, k.time_offset_std);
  EXPECT_EQ(bk.lever_arm_std, k.lever_arm_std);
  EXPECT_NEAR(bk.mounting_std, k.mounting_std, 1e-15);
}

TEST(WriteRunConfig, MinimalConfigRoundTripAndCompleteOrNothing) {
  TempDir dir;
  RunConfig config;
  config.imu.file = "imu.txt";
  config.imu.rate_hz = 100.0;
  const std::string path = dir.file("min.yaml");
  ASSERT_TRUE(writeRunConfig(path, config).ok());
  const Result<RunConfig> back = loadRunConfig(path);
  ASSERT_TRUE(back.ok()) << back.error().message << "\n" << io::testing::readAll(path);
  EXPECT_FALSE(back.value().gnss.has_value());
  EXPECT_FALSE(back.value().initial.p_llh.has_value());
  EXPECT_FALSE(back.value().initial.time_s.has_value());
  expectVectorNear(back.value().imu.noise.arw, config.imu.noise.arw);
  expectVectorNear(back.value().initial.rpy_std, config.initial.rpy_std);
  EXPECT_ERROR_HAS(writeRunConfig("/nonexistent/dir/run.yaml", config), "/nonexistent/dir/run.yaml",
                   "cannot open for writing");
}

}  // namespace
}  // namespace tandem::config

namespace tandem::config {
namespace {

// The config shipped next to the real dataset loads, and its files read.
TEST(LoadRunConfig, ShippedDrive0708Config) {
  const std::string path = io::testing::dataPath("data/drive_0708/config.yaml");
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const Result<RunConfig> loaded = loadRunConfig(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const RunConfig& c = loaded.value();
  EXPECT_EQ(c.imu.format, ImuConfig::Format::kRates);
  ASSERT_TRUE(c.gnss.has_value());
  EXPECT_EQ(c.gnss->format, GnssConfig::Format::kRtklib);
  EXPECT_TRUE(fs::exists(c.imu.file)) << c.imu.file;
  EXPECT_TRUE(fs::exists(c.gnss->file)) << c.gnss->file;
}

}  // namespace
}  // namespace tandem::config
