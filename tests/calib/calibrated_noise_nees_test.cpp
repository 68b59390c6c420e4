// Issue 6, closing item: "the calibrated noise model written by calib and read
// back by tandem run gives a consistent filter (NEES inside bounds) on a
// simulated drive with that sensor". Label `slow`.
//
// The sensor: the automotive preset (ADIS16465 class) with misalignment 0 (the
// 21-state filter does not model it, as in tests/ekf/sim_drives.h), fixed
// turn-on biases and accelerometer scale factors: one unit (gyro scale factors,
// which the multi-position test does not measure, are drawn per drive with the
// preset's std, the config's default prior). Through the executable:
//  (a) tandem sim of a 1 h, 100 Hz static log -> tandem calib allan -> allan.yaml
//      (imu.noise: ARW, VRW, the drift std and corr_time of the matched model);
//  (b) tandem sim of a six-position log (120 s holds) -> tandem calib
//      multi-position --allan allan.yaml -> multi_position.yaml: this unit's
//      biases and accelerometer scale factors as `initial.*`, and their prior
//      stds imu.noise.*_initial_std_* (bias: sqrt(sigma_mp^2 + 2 B^2)).
// The run config is exactly these: allan.yaml's imu.noise with
// multi_position.yaml's imu.noise keys added, and (variant "initial.*")
// multi_position.yaml's `initial` block, read by config::loadRunConfig and run
// through the path of `tandem run` (filterSetup, runFilterInMemory). The drives
// are simulated with the same unit. Variant "calibrated": the calibrated errors
// removed from the increments (imu::compensate, a calibrated IMU driver) and no
// `initial` block; variant "initial.*": the raw increments with the `initial`
// block (the filter's Gauss-Markov mean is its prior mean, ekf.cpp).
//
// Monte Carlo: kRuns drives (tests/ekf/sim_drives.h drive600 at 100 Hz, two
// 60 s GNSS outages; fixed seeds), the start drawn from the config's initial
// covariance. NEES of [dr_n, dv_n, phi_n] (eval::errorSeries) every 5 s.
// Asserted, two statistics:
//  - each run's time-averaged NEES a_r (120 epochs): the runs are independent and
//    E[a_r] = 9 for a consistent filter whatever the correlation between epochs,
//    so a two-sided Student-t test at 95 % on the run-to-run spread,
//    |mean(a) - 9| <= t_0.975(kRuns - 1) sd(a) / sqrt(kRuns);
//  - the criterion of tests/ekf/monte_carlo_test.cpp: the share of check epochs
//    whose run average lies inside the two-sided chi^2(9 kRuns)/kRuns 95 % bounds
//    (Bar-Shalom et al. 2001, Sect. 5.4.2) > 0.90.
// Both variants are asserted. Compared: the true figures (noiseFromErrorModel of
// the unit, the same prior combination with the true instability and walk),
// printed; the calibrated noise divided by 3 (white noise, drift and bias
// priors), which must fail.
// TANDEM_NEES_DUMP=1 prints, per check epoch, the run-averaged NEES and its
// position, velocity (diagonal) and attitude blocks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "../ekf/sim_drives.h"
#include "commands/filter_estimators.h"
#include "sim_calib_support.h"
#include "tandem/core/chi2.h"
#include "tandem/core/rotation.h"
#include "tandem/eval/metrics.h"
#include "tandem/imu/sensor_errors.h"
#include "tandem/config/config.h"

namespace tandem::testing {
namespace {

namespace u = units;
constexpr int kRuns = 30;
constexpr double kStudentT975Dof29 = 2.0452296;  // t_0.975 with kRuns - 1 dof
constexpr double kCheckEvery = 5.0;  // [s]
constexpr double kImuRateHz = 100.0;
const Eigen::Vector3d kGyroTurnOnDegH(35.0, -60.0, 20.0);
const Eigen::Vector3d kAccelTurnOnUg(4000.0, -3000.0, 6000.0);
const Eigen::Vector3d kAccelScalePpm(-500.0, 800.0, 300.0);

std::string vec(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof(text), "[%.12g, %.12g, %.12g]", v.x(), v.y(), v.z());
  return text;
}

std::string unitImuSection() {
  return "imu: {rate_hz: 100, grade: automotive, gyro_misalignment_std_deg: 0, "
         "accel_misalignment_std_deg: 0, gyro_bias_deg_h: " +
         vec(kGyroTurnOnDegH) + ", accel_bias_ug: " + vec(kAccelTurnOnUg) +
         ", accel_scale_ppm: " + vec(kAccelScalePpm) + "}\n";
}

imu::ImuErrorModel unitModel() {
  imu::ImuErrorModel m = imu::errorModelPreset(imu::ImuGrade::kAutomotive);
  m.gyro_misalignment_std = m.accel_misalignment_std = 0.0;
  m.gyro_bias = kGyroTurnOnDegH * u::kDegPerHourToRadPerSec;
  m.accel_bias = kAccelTurnOnUg * u::kMicroGToMPerSec2;
  m.accel_scale = kAccelScalePpm * u::kPpm;
  return m;
}

Eigen::Vector3d vector3(const YAML::Node& n) { return {at(n, 0), at(n, 1), at(n, 2)}; }

// What calib wrote, datasheet units.
struct Calibrated {
  YAML::Node noise;    // allan.yaml imu.noise with multi_position.yaml imu.noise added
  YAML::Node initial;  // multi_position.yaml initial
  YAML::Node drift;    // allan.yaml drift (printed)
  Eigen::Vector3d gyro_bias_std_deg_h, accel_bias_std_mgal;  // multi-position 1-sigma
  double test_span_s = 0.0;  // log start to the end of the last position
};

Calibrated calibrateUnit(const TempDir& dir, const TempDir& static_dir,
                         const TempDir& six_dir) {
  Calibrated c;
  const std::string head = "seed: 61\nsite: {lat_deg: 30.53, h_m: 25.0}\n" + unitImuSection();
  const SimCalibRun allan = simThenCalib(
      static_dir,
      dir.write("static.yaml", "kind: static\n" + head + "static: {duration_s: 3600}\n"),
      "allan.yaml", " --no-plot");
  const SimCalibRun six = simThenCalib(
      six_dir,
      dir.write("six.yaml", "kind: multi_position\n" + head +
                                "multi_position: {hold_s: 120, transition_s: 5}\n"),
      "multi_position.yaml", " --allan '" + static_dir.file("sim") + "/calib/allan.yaml'");
  c.noise = YAML::Clone(allan.report["imu"]["noise"]);
  for (const auto& kv : six.report["imu"]["noise"]) c.noise[kv.first.as<std::string>()] = kv.second;
  c.initial = six.report["initial"];
  c.drift = allan.report["drift"];
  const YAML::Node positions = six.report["positions"];
  c.test_span_s = positions[positions.size() - 1]["t1_s"].as<double>();
  c.gyro_bias_std_deg_h = vector3(six.report["gyro_bias_std_deg_h"]);
  c.accel_bias_std_mgal =
      vector3(six.report["accel_bias_std_mg"]) * (u::kMilliGToMPerSec2 / u::kMilliGalToMPerSec2);
  return c;
}

YAML::Node flowVector(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int k = 0; k < 3; ++k) n.push_back(v[k]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

// The unit's true figures in the calibrated block's keys: the matched model
// (imu::noiseFromErrorModel) of its white noise and drift, and the bias prior
// sqrt(sigma_mp^2 + 2 s_gm^2 + K^2 D / 3) with the true instability and walk; scale keys as
// calibrated.
YAML::Node trueNoise(const Calibrated& c) {
  const imu::ImuErrorModel m = unitModel();
  const imu::ImuNoise n = imu::noiseFromErrorModel(m);
  YAML::Node out = YAML::Clone(c.noise);
  const double span = c.test_span_s;
  const auto prior = [span](const Eigen::Vector3d& sigma, const Eigen::Vector3d& s_gm,
                            const Eigen::Vector3d& k) {
    return Eigen::Vector3d(
        (sigma.array().square() + 2.0 * s_gm.array().square() + k.array().square() * span / 3.0)
            .sqrt());
  };
  const double gyro_rrw_unit = u::kDegPerHourToRadPerSec;  // deg/h/sqrt(s)
  const double accel_rrw_unit = u::kMilliGalToMPerSec2;    // mGal/sqrt(s)
  out["arw_deg_sqrt_h"] = flowVector(n.arw / u::kDegPerSqrtHourToRadPerSqrtSec);
  out["vrw_m_s_sqrt_h"] = flowVector(n.vrw / u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
  out["gyro_bias_std_deg_h"] = flowVector(n.gyro_bias_std / u::kDegPerHourToRadPerSec);
  out["accel_bias_std_mgal"] = flowVector(n.accel_bias_std / u::kMilliGalToMPerSec2);
  out["corr_time_h"] = n.corr_time / u::kSecondsPerHour;
  out["gyro_bias_initial_std_deg_h"] =
      flowVector(prior(c.gyro_bias_std_deg_h, m.gyro_gm_std / u::kDegPerHourToRadPerSec,
                       m.gyro_rrw / gyro_rrw_unit));
  out["accel_bias_initial_std_mgal"] =
      flowVector(prior(c.accel_bias_std_mgal, m.accel_gm_std / u::kMilliGalToMPerSec2,
                       m.accel_rrw / accel_rrw_unit));
  return out;
}

// The calibrated block with white noise, drift and bias priors divided by `factor`.
YAML::Node understated(const Calibrated& c, double factor) {
  YAML::Node out = YAML::Clone(c.noise);
  for (const char* key : {"arw_deg_sqrt_h", "vrw_m_s_sqrt_h", "gyro_bias_std_deg_h",
                          "accel_bias_std_mgal", "gyro_bias_initial_std_deg_h",
                          "accel_bias_initial_std_mgal"}) {
    out[key] = flowVector(vector3(c.noise[key]) / factor);
  }
  return out;
}

// The run config as a user would paste it, read by config::loadRunConfig. With
// `initial_errors` multi_position.yaml's `initial` block is the filter's initial estimate.
config::RunConfig runConfig(const TempDir& dir, const std::string& name, const YAML::Node& noise,
                        const Calibrated& c, bool initial_errors) {
  YAML::Node root;
  root["imu"]["file"] = "imu.txt";
  root["imu"]["format"] = "increments";
  root["imu"]["rate_hz"] = 100;
  root["imu"]["noise"] = noise;
  root["gnss"] = YAML::Load(
      "{file: gnss.txt, format: i2nav, lever_arm_m: [1.72, 0.30, -1.49], use_velocity: true}");
  root["initial"] = YAML::Load(
      "{pos_std_m: [0.1, 0.1, 0.2], vel_std_m_s: [0.05, 0.05, 0.05], rpy_std_deg: [0.2, 0.2, 1.0]}");
  if (initial_errors) {
    for (const auto& kv : c.initial) root["initial"][kv.first.as<std::string>()] = kv.second;
  }
  root["ekf"]["gate_probability"] = 0;
  YAML::Emitter text;
  text << root;
  auto config = config::loadRunConfig(dir.write(name + ".yaml", std::string(text.c_str()) + "\n"));
  EXPECT_TRUE(config.ok()) << (config.ok() ? "" : config.error().message);
  return config.ok() ? config.value() : config::RunConfig{};
}

struct Variant {
  std::string name;
  config::RunConfig config;
  bool compensate = true;  // remove the calibrated errors from the increments
  std::vector<double> nees_sum;   // per check epoch, over the runs
  std::vector<double> block_sum[3];  // position, velocity (diagonal), attitude
  std::vector<double> run_means;  // time-averaged NEES of each run
};

// The increments with the calibrated errors (multi_position.yaml `initial`) removed.
imu::ImuLog compensated(const imu::ImuLog& log, const Calibrated& c) {
  imu::SensorErrors e;
  e.gyro_bias = vector3(c.initial["gyro_bias_deg_h"]) * u::kDegPerHourToRadPerSec;
  e.accel_bias = vector3(c.initial["accel_bias_mgal"]) * u::kMilliGalToMPerSec2;
  e.accel_scale = vector3(c.initial["accel_scale_ppm"]) * u::kPpm;
  imu::ImuLog out = log;
  for (imu::ImuSample& s : out) s = imu::compensate(s, e);
  return out;
}

// The config's initial state: the truth moved by a draw from the initial covariance.
void perturbedInitial(const NavState& truth, std::mt19937_64& rng, config::RunConfig& config) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const config::InitialConfig& ini = config.initial;
  Eigen::Vector3d dr, dv, dphi;
  for (int i = 0; i < 3; ++i) {
    dr[i] = normal(rng) * ini.pos_std_n[i];
    dv[i] = normal(rng) * ini.vel_std_n[i];
    dphi[i] = normal(rng) * ini.rpy_std[i];
  }
  const ins::FullState start = perturbedStart(truth, dr, dphi);
  config.initial.time_s = truth.t.seconds();
  config.initial.p_llh = start.nav.p_llh;
  config.initial.v_n = start.nav.v_eb_n + dv;
  config.initial.rpy = eulerFromQuat(start.nav.q_n_b);
}

void addNees(const sim::SimOutput& o, const Calibrated& c, Variant& v, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  config::RunConfig config = v.config;
  perturbedInitial(o.truth.front(), rng, config);
  app::RunInputs inputs;
  inputs.imu = v.compensate ? compensated(o.imu_measured, c) : o.imu_measured;
  inputs.gnss = o.gnss;
  auto setup = app::filterSetup(config, inputs);
  ASSERT_TRUE(setup.ok()) << setup.error().message;
  auto run = app::runFilterInMemory(setup.value(), inputs, app::FilterRunRequest{});
  ASSERT_TRUE(run.ok()) << run.error().message;
  eval::Reference truth;
  truth.states = o.truth;
  const eval::ErrorSeries series = eval::errorSeries(*run.value().ekf, truth);
  ASSERT_TRUE(series.has_nees);
  std::size_t k = 0;
  double run_sum = 0.0;
  for (const eval::ErrorSample& s : series.samples) {
    const double t = secondsBetween(o.truth.front().t, s.error.t);
    if (std::fmod(t + 1e-6, kCheckEvery) > 2e-6) continue;
    if (v.nees_sum.size() <= k) {
      v.nees_sum.resize(k + 1, 0.0);
      for (auto& b : v.block_sum) b.resize(k + 1, 0.0);
    }
    const Eigen::Vector3d z_v = s.error.dv_n.cwiseQuotient(s.std.segment<3>(3));
    v.block_sum[0][k] += s.nees_position;
    v.block_sum[1][k] += z_v.squaredNorm();
    v.block_sum[2][k] += s.nees_attitude;
    v.nees_sum[k++] += s.nees;
    run_sum += s.nees;
  }
  v.run_means.push_back(run_sum / static_cast<double>(k));
}

struct Verdict {
  double mean = 0.0;        // over runs and epochs
  double half_width = 0.0;  // of the 95 % interval of the mean of the run averages
  double inside = 0.0;      // share of check epochs whose run average is in the chi^2 bounds
  bool consistent() const { return std::abs(mean - 9.0) <= half_width; }
};

Verdict judge(const Variant& v, double lo, double hi) {
  static_assert(kRuns == 30, "kStudentT975Dof29 is for 30 runs");
  Verdict out;
  for (double a : v.run_means) out.mean += a / kRuns;
  double var = 0.0;
  for (double a : v.run_means) var += (a - out.mean) * (a - out.mean) / (kRuns - 1);
  out.half_width = kStudentT975Dof29 * std::sqrt(var / kRuns);
  for (double sum : v.nees_sum) {
    const double m = sum / kRuns;
    out.inside += (m >= lo && m <= hi) ? 1.0 / static_cast<double>(v.nees_sum.size()) : 0.0;
  }
  return out;
}

TEST(CalibratedNoiseNees, CalibratedNoiseGivesAConsistentFilter) {
  const TempDir dir, static_dir, six_dir;
  const Calibrated c = calibrateUnit(dir, static_dir, six_dir);
  ASSERT_TRUE(c.noise.IsMap() && c.initial.IsMap() && c.drift.IsMap());
  ASSERT_TRUE(c.noise["gyro_bias_initial_std_deg_h"].IsDefined()) << "multi-position --allan";
  YAML::Emitter shown;
  shown << YAML::Flow << c.noise << c.drift << c.initial;
  std::printf("[figure] calibrated unit: imu.noise, drift, initial: %s\n", shown.c_str());
  std::vector<Variant> variants = {
      {"calibrated", runConfig(dir, "calibrated", c.noise, c, false), true, {}, {}, {}},
      {"true", runConfig(dir, "true", trueNoise(c), c, false), true, {}, {}, {}},
      {"calibrated / 3", runConfig(dir, "under", understated(c, 3.0), c, false), true, {}, {}, {}},
      {"calibrated, errors as initial.* on the raw log:", runConfig(dir, "initial", c.noise, c, true),
       false, {}, {}, {}}};
  for (int run = 0; run < kRuns; ++run) {
    sim::Scenario s = drive600(imu::ImuGrade::kAutomotive, 6100 + run);
    s.imu_rate_hz = kImuRateHz;
    s.imu_errors = unitModel();
    auto sim = sim::simulate(s);
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    for (Variant& v : variants) addNees(sim.value(), c, v, 900 + run);
  }
  const double lo = chi2Quantile(0.025, 9.0 * kRuns) / kRuns;
  const double hi = chi2Quantile(0.975, 9.0 * kRuns) / kRuns;
  std::vector<Verdict> verdicts;
  for (const Variant& v : variants) {
    verdicts.push_back(judge(v, lo, hi));
    const Verdict& r = verdicts.back();
    std::printf("[figure] NEES, %s noise, %d drives x 600 s: time-averaged %.2f +- %.2f (95 %%, "
                "dof 9: %s); per epoch %.1f %% of %zu inside the chi2 95 %% bounds [%.2f, %.2f]\n",
                v.name.c_str(), kRuns, r.mean, r.half_width,
                r.consistent() ? "consistent" : "inconsistent", 100.0 * r.inside,
                v.nees_sum.size(), lo, hi);
    if (std::getenv("TANDEM_NEES_DUMP") != nullptr) {
      std::printf("  t_s nees pos vel(diag) att\n");
      for (std::size_t k = 0; k < v.nees_sum.size(); ++k) {
        std::printf("  %zu %.2f %.2f %.2f %.2f\n", k * 5, v.nees_sum[k] / kRuns,
                    v.block_sum[0][k] / kRuns, v.block_sum[1][k] / kRuns, v.block_sum[2][k] / kRuns);
      }
    }
  }
  EXPECT_TRUE(verdicts[0].consistent()) << "calibrated noise, time-averaged";
  EXPECT_GT(verdicts[0].inside, 0.90) << "calibrated noise, per epoch";
  // verdicts[1] (true figures) is a comparison, printed.
  EXPECT_FALSE(verdicts[2].consistent()) << "under-stated noise must fail";
  EXPECT_GT(verdicts[2].mean, 9.0 + verdicts[2].half_width);
  EXPECT_LT(verdicts[2].inside, 0.90);
  // The calibrated errors as the filter's initial estimate on the raw log: consistent since the
  // Gauss-Markov mean is the prior mean (ekf.cpp).
  EXPECT_TRUE(verdicts[3].consistent()) << "initial.* on the raw log, time-averaged";
  EXPECT_GT(verdicts[3].inside, 0.90) << "initial.* on the raw log, per epoch";
}

}  // namespace
}  // namespace tandem::testing
