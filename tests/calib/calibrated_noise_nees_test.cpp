// Issue 6, closing item: "the calibrated noise model written by calib and read
// back by tandem run gives a consistent filter (NEES inside bounds) on a
// simulated drive with that sensor". Label `slow`.
//
// The sensor: the automotive preset (ADIS16465 class) with misalignment 0 (the
// 21-state filter does not model it, as in tests/ekf/sim_drives.h) and fixed
// turn-on biases: one unit. Through the executable:
//  (a) tandem sim of a 1 h, 100 Hz static log -> tandem calib allan -> allan.yaml
//      (imu.noise: ARW, VRW, in-run bias std, correlation time);
//  (b) tandem sim of a six-position log (120 s holds) -> tandem calib
//      multi-position -> multi_position.yaml (this unit's turn-on biases, 1-sigma).
// The run config: the imu.noise block of allan.yaml with bias stds
// sqrt(sigma_mp^2 + 2 B^2): the residual bias at a drive's start is the
// calibration's error plus the difference of two independent in-run
// (Gauss-Markov) values, then and now; the config has one std for the initial
// covariance and the process, so the process noise is sqrt(2) generous. Allan
// cannot see the turn-on bias; the multi-position test gives it for THIS unit,
// and the drives are simulated with the same unit (its turn-on biases; scale
// factors drawn per run with the preset's std, which the config's default
// 1000 ppm states). The multi-position biases are removed from the drive's
// increments (as a calibrated IMU driver would) and the filter starts at zero
// bias: the filter's sensor errors are zero-mean Gauss-Markov states whose
// ESTIMATE decays to zero with corr_time (ekf.cpp), so a 35-60 deg/h turn-on
// given as `initial.gyro_bias_deg_h` is pulled ~15 % towards zero over 600 s
// with T = 1 h, far beyond its std: that variant (the config's `initial`
// keys from multi_position.yaml, raw increments) is printed, not asserted.
// Loaded by io::loadRunConfig and run through the path of `tandem run`
// (filterSetup, runFilterInMemory).
//
// Monte Carlo: kRuns drives (tests/ekf/sim_drives.h drive600 at 100 Hz, two
// 60 s GNSS outages; fixed seeds), the start drawn from the config's initial
// covariance. NEES of [dr_n, dv_n, phi_n] (eval::errorSeries) every 5 s.
// The asserted statistic: each run's time-averaged NEES a_r (120 epochs); the
// runs are independent, and E[a_r] = 9 for a consistent filter whatever the
// correlation between epochs, so the test is two-sided Student-t at 95 % on
// the run-to-run spread: |mean(a) - 9| <= t_0.975(kRuns - 1) sd(a) / sqrt(kRuns).
// Printed, not asserted: the per-epoch run averages against their chi^2(9 kRuns)
// 95 % bounds (Bar-Shalom et al. 2001, Sect. 5.4.2) and the share inside, the
// criterion of tests/ekf/monte_carlo_test.cpp, which needs the filter's model
// to be the truth's: here the truth is the full preset (bias random walk and
// constant scale factors, outside the filter's Gauss-Markov model), and the
// share is ~80 % with the calibrated and with the true figures alike.
// Compared: the true noise figures (white noise, Gauss-Markov std and T of the
// preset, the same bias combination: printed, see the end of the test) and
// the calibrated noise divided by 3, which must fail.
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
#include "tandem/io/config.h"

namespace tandem::testing {
namespace {

namespace u = units;
constexpr int kRuns = 30;
constexpr double kStudentT975Dof29 = 2.0452296;  // t_0.975 with kRuns - 1 dof
constexpr double kCheckEvery = 5.0;  // [s]
constexpr double kImuRateHz = 100.0;
const Eigen::Vector3d kGyroTurnOnDegH(35.0, -60.0, 20.0);
const Eigen::Vector3d kAccelTurnOnUg(4000.0, -3000.0, 6000.0);

std::string vec(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof(text), "[%.12g, %.12g, %.12g]", v.x(), v.y(), v.z());
  return text;
}

std::string unitImuSection() {
  return "imu: {rate_hz: 100, grade: automotive, gyro_misalignment_std_deg: 0, "
         "accel_misalignment_std_deg: 0, gyro_bias_deg_h: " +
         vec(kGyroTurnOnDegH) + ", accel_bias_ug: " + vec(kAccelTurnOnUg) + "}\n";
}

imu::ImuErrorModel unitModel() {
  imu::ImuErrorModel m = imu::errorModelPreset(imu::ImuGrade::kAutomotive);
  m.gyro_misalignment_std = m.accel_misalignment_std = 0.0;
  m.gyro_bias = kGyroTurnOnDegH * u::kDegPerHourToRadPerSec;
  m.accel_bias = kAccelTurnOnUg * u::kMicroGToMPerSec2;
  return m;
}

Eigen::Vector3d vector3(const YAML::Node& n) { return {at(n, 0), at(n, 1), at(n, 2)}; }

struct Calibrated {
  YAML::Node noise;    // allan.yaml imu.noise (datasheet units)
  YAML::Node initial;  // multi_position.yaml initial
  Eigen::Vector3d gyro_bias_std_deg_h, accel_bias_std_mgal;  // multi-position 1-sigma
};

Calibrated calibrateUnit(const SimTempDir& dir) {
  Calibrated c;
  const SimTempDir static_dir, six_dir;
  const std::string head = "seed: 61\nsite: {lat_deg: 30.53, h_m: 25.0}\n" + unitImuSection();
  const SimCalibRun allan = simThenCalib(
      static_dir,
      dir.write("static.yaml", "kind: static\n" + head + "static: {duration_s: 3600}\n"),
      "allan.yaml", " --no-plot");
  const SimCalibRun six = simThenCalib(
      six_dir,
      dir.write("six.yaml", "kind: multi_position\n" + head +
                                "multi_position: {hold_s: 120, transition_s: 5}\n"),
      "multi_position.yaml");
  c.noise = allan.report["imu"]["noise"];
  c.initial = six.report["initial"];
  c.gyro_bias_std_deg_h = vector3(six.report["gyro_bias_std_deg_h"]);
  c.accel_bias_std_mgal =
      vector3(six.report["accel_bias_std_mg"]) * (u::kMilliGToMPerSec2 / u::kMilliGalToMPerSec2);
  return c;
}

// White noise, in-run bias std (per sensor) and correlation time, datasheet units.
struct NoiseFigures {
  Eigen::Vector3d arw_deg_sqrt_h, vrw_m_s_sqrt_h, gyro_bias_deg_h, accel_bias_mgal;
  double corr_time_h = 1.0;
};

NoiseFigures fromAllan(const YAML::Node& noise) {
  return {vector3(noise["arw_deg_sqrt_h"]), vector3(noise["vrw_m_s_sqrt_h"]),
          vector3(noise["gyro_bias_std_deg_h"]), vector3(noise["accel_bias_std_mgal"]),
          noise["corr_time_h"].as<double>()};
}

NoiseFigures trueFigures() {
  const imu::ImuErrorModel m = unitModel();
  return {m.arw / u::kDegPerSqrtHourToRadPerSqrtSec,
          m.vrw / u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec,
          m.gyro_gm_std / u::kDegPerHourToRadPerSec, m.accel_gm_std / u::kMilliGalToMPerSec2,
          m.gm_corr_time / u::kSecondsPerHour};
}

NoiseFigures scaled(NoiseFigures n, double factor) {
  n.arw_deg_sqrt_h *= factor;
  n.vrw_m_s_sqrt_h *= factor;
  n.gyro_bias_deg_h *= factor;
  n.accel_bias_mgal *= factor;
  return n;
}

Eigen::Vector3d combined(const Eigen::Vector3d& calibration_std, const Eigen::Vector3d& in_run) {
  return (calibration_std.array().square() + 2.0 * in_run.array().square()).sqrt();
}

// The run config text as a user would write it, read by io::loadRunConfig.
// With `initial_biases` the calibrated biases are the filter's initial estimate.
io::RunConfig runConfig(const SimTempDir& dir, const std::string& name, const NoiseFigures& n,
                        const Calibrated& c, bool initial_biases) {
  const std::string text =
      "imu:\n  file: imu.txt\n  format: increments\n  rate_hz: 100\n  noise:\n"
      "    arw_deg_sqrt_h: " + vec(n.arw_deg_sqrt_h) + "\n    vrw_m_s_sqrt_h: " +
      vec(n.vrw_m_s_sqrt_h) + "\n    gyro_bias_std_deg_h: " +
      vec(combined(c.gyro_bias_std_deg_h, n.gyro_bias_deg_h)) +
      "\n    accel_bias_std_mgal: " + vec(combined(c.accel_bias_std_mgal, n.accel_bias_mgal)) +
      "\n    corr_time_h: " + std::to_string(n.corr_time_h) +
      "\ngnss: {file: gnss.txt, format: i2nav, lever_arm_m: [1.72, 0.30, -1.49], "
      "use_velocity: true}\n"
      "initial:\n  pos_std_m: [0.1, 0.1, 0.2]\n  vel_std_m_s: [0.05, 0.05, 0.05]\n"
      "  rpy_std_deg: [0.2, 0.2, 1.0]\n" +
      (initial_biases ? "  gyro_bias_deg_h: " + vec(vector3(c.initial["gyro_bias_deg_h"])) +
                            "\n  accel_bias_mgal: " + vec(vector3(c.initial["accel_bias_mgal"])) + "\n"
                      : std::string()) +
      "ekf: {gate_probability: 0}\n";
  auto config = io::loadRunConfig(dir.write(name + ".yaml", text));
  EXPECT_TRUE(config.ok()) << (config.ok() ? "" : config.error().message);
  return config.ok() ? config.value() : io::RunConfig{};
}

struct Variant {
  std::string name;
  io::RunConfig config;
  bool compensate = true;  // remove the multi-position biases from the increments
  std::vector<double> nees_sum;   // per check epoch, over the runs
  std::vector<double> run_means;  // time-averaged NEES of each run
};

// The increments with the calibrated biases removed: dtheta - b_g dt, dv - b_a dt.
imu::ImuLog compensated(const imu::ImuLog& log, const Calibrated& c) {
  const Eigen::Vector3d b_g = vector3(c.initial["gyro_bias_deg_h"]) * u::kDegPerHourToRadPerSec;
  const Eigen::Vector3d b_a = vector3(c.initial["accel_bias_mgal"]) * u::kMilliGalToMPerSec2;
  imu::ImuLog out = log;
  for (imu::ImuSample& s : out) {
    s.dtheta_b -= b_g * s.dt;
    s.dv_b -= b_a * s.dt;
  }
  return out;
}

// The config's initial state: the truth moved by a draw from the initial covariance.
void perturbedInitial(const NavState& truth, std::mt19937_64& rng, io::RunConfig& config) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const io::InitialConfig& ini = config.initial;
  Eigen::Vector3d dr, dv, dphi;
  for (int i = 0; i < 3; ++i) {
    dr[i] = normal(rng) * ini.pos_std_n[i];
    dv[i] = normal(rng) * ini.vel_std_n[i];
    dphi[i] = normal(rng) * ini.rpy_std[i];
  }
  const ekf::FilterState start = perturbedStart(truth, dr, dphi);
  config.initial.time_s = truth.t.seconds();
  config.initial.p_llh = start.nav.p_llh;
  config.initial.v_n = start.nav.v_eb_n + dv;
  config.initial.rpy = eulerFromQuat(start.nav.q_n_b);
}

void addNees(const sim::SimOutput& o, const Calibrated& c, Variant& v, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  io::RunConfig config = v.config;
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
    if (v.nees_sum.size() <= k) v.nees_sum.resize(k + 1, 0.0);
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
  const SimTempDir dir;
  const Calibrated c = calibrateUnit(dir);
  ASSERT_TRUE(c.noise.IsDefined() && c.initial.IsDefined());
  const NoiseFigures allan = fromAllan(c.noise), truth = trueFigures();
  std::printf("[figure] calibrated unit: ARW %s deg/sqrt(h), VRW %s m/s/sqrt(h), in-run bias %s "
              "deg/h, %s mGal, T %.3f h (true: %s, %s, %s, %s, %.3f h); multi-position 1-sigma %s "
              "deg/h, %s mGal\n",
              vec(allan.arw_deg_sqrt_h).c_str(), vec(allan.vrw_m_s_sqrt_h).c_str(),
              vec(allan.gyro_bias_deg_h).c_str(), vec(allan.accel_bias_mgal).c_str(),
              allan.corr_time_h, vec(truth.arw_deg_sqrt_h).c_str(),
              vec(truth.vrw_m_s_sqrt_h).c_str(), vec(truth.gyro_bias_deg_h).c_str(),
              vec(truth.accel_bias_mgal).c_str(), truth.corr_time_h,
              vec(c.gyro_bias_std_deg_h).c_str(), vec(c.accel_bias_std_mgal).c_str());
  std::vector<Variant> variants = {
      {"calibrated", runConfig(dir, "calibrated", allan, c, false), true, {}, {}},
      {"true", runConfig(dir, "true", truth, c, false), true, {}, {}},
      {"calibrated / 3", runConfig(dir, "under", scaled(allan, 1.0 / 3.0), c, false), true, {}, {}},
      {"calibrated, biases as initial.* on the raw log:", runConfig(dir, "initial", allan, c, true),
       false, {}, {}}};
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
      for (std::size_t k = 0; k < v.nees_sum.size(); ++k) {
        std::printf("%zu:%.1f ", k * 5, v.nees_sum[k] / kRuns);
      }
      std::printf("\n");
    }
  }
  EXPECT_TRUE(verdicts[0].consistent()) << "calibrated noise";
  // verdicts[1] (true figures) is a comparison, not asserted: with the same
  // sqrt(sigma_mp^2 + 2 sigma^2) bias std its process noise is sqrt(2) generous,
  // and it comes out conservative (time-averaged NEES below 9).
  EXPECT_FALSE(verdicts[2].consistent()) << "under-stated noise must fail";
  EXPECT_GT(verdicts[2].mean, 9.0 + verdicts[2].half_width);
}

}  // namespace
}  // namespace tandem::testing
