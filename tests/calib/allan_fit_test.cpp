// Noise coefficients from Allan curves: analytic curves (exact terms), the
// bounds when a term is not visible, and simulated static logs with known
// parameters (fixed seeds). Figures are printed with a "[figure]" prefix.
#include "tandem/calib/allan_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tandem/core/units.h"
#include "tandem/sim/calibration_logs.h"

namespace tandem::calib {
namespace {

namespace u = units;

// sigma(tau) of N, B, K exactly, on a 4-per-octave grid, with the error bars
// of a log of `duration` seconds.
struct AnalyticCurve {
  std::vector<double> tau, adev, err;
};

AnalyticCurve analytic(double n, double b, double k, double tau0, double duration) {
  AnalyticCurve c;
  for (double t = tau0; duration / t >= 4.0; t *= std::pow(2.0, 0.25)) {
    const double var = n * n / t + std::pow(kBiasInstabilityFactor * b, 2) + k * k * t / 3.0;
    c.tau.push_back(t);
    c.adev.push_back(std::sqrt(var));
    c.err.push_back(1.0 / std::sqrt(2.0 * (duration / t - 1.0)));
  }
  return c;
}

TEST(AllanFit, ExactCurveGivesEveryTermBack) {
  const double n = 1e-4, b = 2e-5, k = 1e-7;  // rad/sqrt(s), rad/s, rad/s/sqrt(s)
  const AnalyticCurve c = analytic(n, b, k, 0.01, 1e6);
  const AxisAllanFit fit = fitAllanAxis(c.tau, c.adev, c.err);
  ASSERT_EQ(fit.white.status, FitStatus::kFit);
  ASSERT_EQ(fit.bias_instability.status, FitStatus::kFit);
  ASSERT_EQ(fit.random_walk.status, FitStatus::kFit);
  EXPECT_NEAR(fit.white.value / n, 1.0, 0.01);
  EXPECT_NEAR(fit.bias_instability.value / b, 1.0, 0.05);
  EXPECT_NEAR(fit.random_walk.value / k, 1.0, 0.05);
  EXPECT_NEAR(fit.white.free_slope, -0.5, 0.02);
  EXPECT_LE(fit.white.tau_lo, 0.011);
}

TEST(AllanFit, WhiteNoiseOnlyGivesTheOthersAsFiniteUpperBounds) {
  const double n = 3e-3;
  const AnalyticCurve c = analytic(n, 0.0, 0.0, 0.005, 600.0);
  const AxisAllanFit fit = fitAllanAxis(c.tau, c.adev, c.err);
  EXPECT_EQ(fit.white.status, FitStatus::kFit);
  EXPECT_NEAR(fit.white.value / n, 1.0, 1e-6);
  EXPECT_EQ(fit.bias_instability.status, FitStatus::kUpperBound);
  EXPECT_EQ(fit.random_walk.status, FitStatus::kUpperBound);
  // The bounds hold (the true values are 0) and are the tightest the curve allows.
  const double sigma_last = c.adev.back();
  EXPECT_TRUE(std::isfinite(fit.bias_instability.value));
  EXPECT_GT(fit.bias_instability.value, sigma_last / kBiasInstabilityFactor);
  EXPECT_LT(fit.bias_instability.value, 3.0 * sigma_last / kBiasInstabilityFactor);
  EXPECT_TRUE(std::isfinite(fit.random_walk.value));
  EXPECT_GT(fit.random_walk.value, 0.0);
}

TEST(AllanFit, AFlatFloorIsReadWithoutTheLowPointBias) {
  // Floor only (B), the last points scattered low as few-cluster points do.
  const double b = 1e-5;
  AnalyticCurve c = analytic(1e-4, b, 0.0, 0.01, 36000.0);
  for (std::size_t i = c.adev.size() - 3; i < c.adev.size(); ++i) c.adev[i] *= 0.6;
  const AxisAllanFit fit = fitAllanAxis(c.tau, c.adev, c.err);
  ASSERT_EQ(fit.bias_instability.status, FitStatus::kFit);
  EXPECT_NEAR(fit.bias_instability.value / b, 1.0, 0.05);
}

TEST(AllanFit, TheTopOfABumpIsNotAFlatMinimum) {
  // White noise, then a bump (Gauss-Markov-like) that falls again: no floor.
  AnalyticCurve c = analytic(1e-3, 0.0, 0.0, 0.01, 40.0);
  for (std::size_t i = 0; i < c.tau.size(); ++i) {
    const double x = c.tau[i] / 0.5;  // GM with T = 0.5 s, sigma 0.02
    const double gm = 4e-4 / (x * x) * (2 * x - 3 + 4 * std::exp(-x) - std::exp(-2 * x));
    c.adev[i] = std::sqrt(c.adev[i] * c.adev[i] + gm);
  }
  const AxisAllanFit fit = fitAllanAxis(c.tau, c.adev, c.err);
  EXPECT_EQ(fit.bias_instability.status, FitStatus::kUpperBound);
}

// The estimators' bias model: white noise + Gauss-Markov (sigma, T) read back
// from its exact curve, and from a simulated 4 h log of the legacy_consumer preset's
// Gauss-Markov bias (48 correlation times: sigma to ~15 %, one realisation).
TEST(AllanFit, GaussMarkovBiasIsIdentifiedFromItsPeak) {
  const double n = 3.0 * u::kDegPerSqrtHourToRadPerSqrtSec, q = 200.0 * u::kDegPerHourToRadPerSec;
  const double T = 300.0;
  AnalyticCurve c = analytic(n, 0.0, 0.0, 0.05, 4 * 3600.0);
  for (std::size_t i = 0; i < c.tau.size(); ++i) {
    const double x = c.tau[i] / T;
    c.adev[i] = std::sqrt(n * n / c.tau[i] +
                          q * q / (x * x) * (2 * x - 3 + 4 * std::exp(-x) - std::exp(-2 * x)));
  }
  const AxisAllanFit exact = fitAllanAxis(c.tau, c.adev, c.err);
  ASSERT_TRUE(exact.gauss_markov.valid);
  EXPECT_NEAR(exact.gauss_markov.sigma / q, 1.0, 0.03);
  EXPECT_NEAR(exact.gauss_markov.corr_time / T, 1.0, 0.1);
  EXPECT_NE(exact.bias_instability.status, FitStatus::kFit);  // a bump, not a floor

  sim::StaticLogOptions o;
  o.duration_s = 4 * 3600.0;
  o.common.rate_hz = 20.0;
  o.common.errors.model.arw.setConstant(n);
  o.common.errors.model.gyro_gm_std.setConstant(q);
  o.common.errors.model.gm_corr_time = T;
  o.common.errors.seed = 3;
  const ImuAllanFit fit = fitAllan(allanDeviation(sim::staticLog(o).measured));
  for (int a = 0; a < 3; ++a) {
    const GaussMarkovFit& gm = fit.gyro[a].gauss_markov;
    std::printf(
        "[figure] 4 h, GM sigma 200 deg/h, T 300 s, gyro %c: %s sigma %.0f deg/h, T %.0f s; "
        "imu.noise bias std %.0f deg/h\n",
        "xyz"[a], gm.valid ? "valid" : "not valid", gm.sigma / u::kDegPerHourToRadPerSec,
        gm.corr_time, fit.noise.gyro_bias_std[a] / u::kDegPerHourToRadPerSec);
    EXPECT_TRUE(gm.valid);
    EXPECT_NEAR(gm.sigma / q, 1.0, 0.3);
    EXPECT_NEAR(gm.corr_time / T, 1.0, 0.5);
    EXPECT_EQ(fit.gyro_drift.gm_std[a], gm.sigma);  // the drift reading prefers a valid GM
    EXPECT_EQ(fit.gyro_drift.gm_corr_time[a], gm.corr_time);
  }
}

struct StaticCase {
  double duration_s, rate_hz;
  double arw_deg_sqrt_h, vrw_m_s_sqrt_h, gyro_b_deg_h, accel_b_ug;
  double gyro_k_deg_h_sqrt_h = 0.0, accel_k_ug_sqrt_s = 0.0;
  std::uint64_t seed = 1;
};

sim::CalibrationLog staticCaseLog(const StaticCase& c) {
  sim::StaticLogOptions o;
  o.duration_s = c.duration_s;
  o.rpy = Eigen::Vector3d(0.1, -0.2, 0.7);
  o.common.rate_hz = c.rate_hz;
  o.common.site.lat = u::degToRad(30.5);
  o.common.errors.seed = c.seed;
  imu::ImuErrorModel& m = o.common.errors.model;
  m.arw.setConstant(c.arw_deg_sqrt_h * u::kDegPerSqrtHourToRadPerSqrtSec);
  m.vrw.setConstant(c.vrw_m_s_sqrt_h * u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
  m.gyro_rrw.setConstant(c.gyro_k_deg_h_sqrt_h * u::kDegPerHourToRadPerSec /
                         u::kSqrtSecondsPerHour);
  m.accel_rrw.setConstant(c.accel_k_ug_sqrt_s * u::kMicroGToMPerSec2);
  m.gyro_bias =
      Eigen::Vector3d(500.0, -300.0, 800.0) * u::kDegPerHourToRadPerSec;  // constant: invisible
  m.accel_bias = Eigen::Vector3d(0.05, -0.08, 0.1);
  o.common.errors.flicker.gyro.setConstant(c.gyro_b_deg_h * u::kDegPerHourToRadPerSec);
  o.common.errors.flicker.accel.setConstant(c.accel_b_ug * u::kMicroGToMPerSec2);
  o.common.errors.flicker.tau_lo = 0.01;
  return sim::staticLog(o);
}

// Largest relative error over the three axes of one term.
double worst(const std::array<AxisAllanFit, 3>& fits,
             const calib::TermFit& (*pick)(const AxisAllanFit&), double truth,
             bool require_fit = true) {
  double e = 0.0;
  for (const AxisAllanFit& f : fits) {
    EXPECT_TRUE(!require_fit || pick(f).status == FitStatus::kFit);
    e = std::max(e, std::abs(pick(f).value / truth - 1.0));
  }
  return e;
}
const TermFit& whiteOf(const AxisAllanFit& f) { return f.white; }
const TermFit& flatOf(const AxisAllanFit& f) { return f.bias_instability; }

// The default-suite figure: a 1 h log of a legacy consumer-grade part (ARW 3 deg/sqrt(h),
// VRW 0.12 m/s/sqrt(h), bias instability 200 deg/h and 2000 ug as flicker).
TEST(AllanFit, OneHourConsumerLogGivesArwVrwWithinTenAndBiasInstabilityWithinThirtyPercent) {
  const StaticCase c{3600.0, 100.0, 3.0, 0.12, 200.0, 2000.0};
  const ImuAllanFit fit = fitAllan(allanDeviation(staticCaseLog(c).measured));
  const double e_arw =
      worst(fit.gyro, whiteOf, c.arw_deg_sqrt_h * u::kDegPerSqrtHourToRadPerSqrtSec);
  // The consumer accelerometer's white noise is hidden below its floor beyond
  // 0.02 s: VRW comes out as an upper bound (checked below), not a fit.
  const double e_bg = worst(fit.gyro, flatOf, c.gyro_b_deg_h * u::kDegPerHourToRadPerSec);
  const double e_ba = worst(fit.accel, flatOf, c.accel_b_ug * u::kMicroGToMPerSec2);
  std::printf("[figure] 1 h consumer: ARW worst error %.2f %%, gyro BI %.1f %%, accel BI %.1f %%\n",
              100 * e_arw, 100 * e_bg, 100 * e_ba);
  EXPECT_LT(e_arw, 0.10);
  EXPECT_LT(e_bg, 0.30);
  EXPECT_LT(e_ba, 0.30);
  for (const AxisAllanFit& f : fit.accel) {
    if (f.white.status == FitStatus::kUpperBound) {
      EXPECT_GE(f.white.value, c.vrw_m_s_sqrt_h * u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
    }
  }
  EXPECT_TRUE(fit.corr_time_from_data);
}

// ARW and VRW both visible (automotive-grade white noise, weaker floor), 1 h.
TEST(AllanFit, OneHourAutomotiveLogGivesArwAndVrwWithinTenPercent) {
  const StaticCase c{3600.0, 100.0, 0.15, 0.037, 2.0, 30.0};
  const ImuAllanFit fit = fitAllan(allanDeviation(staticCaseLog(c).measured));
  const double e_arw =
      worst(fit.gyro, whiteOf, c.arw_deg_sqrt_h * u::kDegPerSqrtHourToRadPerSqrtSec);
  const double e_vrw =
      worst(fit.accel, whiteOf, c.vrw_m_s_sqrt_h * u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
  const double e_bg = worst(fit.gyro, flatOf, c.gyro_b_deg_h * u::kDegPerHourToRadPerSec, false);
  const double e_ba = worst(fit.accel, flatOf, c.accel_b_ug * u::kMicroGToMPerSec2, false);
  std::printf(
      "[figure] 1 h automotive: ARW %.2f %%, VRW %.2f %%, gyro BI %.1f %%, accel BI %.1f %%\n",
      100 * e_arw, 100 * e_vrw, 100 * e_bg, 100 * e_ba);
  EXPECT_LT(e_arw, 0.10);
  EXPECT_LT(e_vrw, 0.10);
}

// Short default-suite variant: 10 min. At tau = 1 s there are 600 clusters,
// delta = 1/sqrt(2 * 599) = 2.9 %, and the -1/2 fit uses the far better
// determined shorter tau: 10 % is > 3 delta(1 s).
TEST(AllanFit, TenMinuteLogGivesArwAndVrwWithinTenPercent) {
  const StaticCase c{600.0, 100.0, 0.15, 0.037, 2.0, 30.0, 0.0, 0.0, 7};
  const ImuAllanFit fit = fitAllan(allanDeviation(staticCaseLog(c).measured));
  const double e_arw =
      worst(fit.gyro, whiteOf, c.arw_deg_sqrt_h * u::kDegPerSqrtHourToRadPerSqrtSec);
  const double e_vrw =
      worst(fit.accel, whiteOf, c.vrw_m_s_sqrt_h * u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
  std::printf("[figure] 10 min automotive: ARW %.2f %%, VRW %.2f %%\n", 100 * e_arw, 100 * e_vrw);
  EXPECT_LT(e_arw, 0.10);
  EXPECT_LT(e_vrw, 0.10);
  for (const AxisAllanFit& f : fit.gyro)
    EXPECT_EQ(f.bias_instability.status, FitStatus::kUpperBound);
}

TEST(AllanFit, NoiseModelCarriesTheFigures) {
  const StaticCase c{1800.0, 50.0, 3.0, 0.12, 200.0, 2000.0};
  const ImuAllanFit fit = fitAllan(allanDeviation(staticCaseLog(c).measured));
  // The drift reading per channel: a valid Gauss-Markov, else B with the lowest point's tau unless
  // a random walk is fitted; the random walk where fitted.
  const auto expect_reading = [](const AxisAllanFit& f, const DriftReading& d, int a) {
    const bool gm = f.gauss_markov.valid;
    const bool walk = f.random_walk.status == FitStatus::kFit;
    EXPECT_EQ(d.gm_std[a], gm ? f.gauss_markov.sigma : walk ? 0.0 : f.bias_instability.value);
    EXPECT_EQ(d.gm_corr_time[a], gm ? f.gauss_markov.corr_time : f.tau_min);
    EXPECT_EQ(d.rrw[a], f.random_walk.status == FitStatus::kFit ? f.random_walk.value : 0.0);
  };
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(fit.noise.arw[a], fit.gyro[a].white.value);
    EXPECT_EQ(fit.noise.vrw[a], fit.accel[a].white.value);
    expect_reading(fit.gyro[a], fit.gyro_drift, a);
    expect_reading(fit.accel[a], fit.accel_drift, a);
  }
  // The imu.noise drift is the matched model's (imu::noiseFromErrorModel's formula).
  EXPECT_GE(fit.noise.corr_time, 36000.0);
  EXPECT_TRUE(std::isfinite(fit.noise.corr_time));
  const imu::ImuNoise& n = fit.noise;
  EXPECT_EQ(n.gyro_bias_std, imu::driftNoise(fit.gyro_drift.gm_std, fit.gyro_drift.gm_corr_time,
                                             fit.gyro_drift.rrw, n.corr_time));
  EXPECT_EQ(n.accel_bias_std, imu::driftNoise(fit.accel_drift.gm_std, fit.accel_drift.gm_corr_time,
                                              fit.accel_drift.rrw, n.corr_time));
  EXPECT_FALSE(n.gyro_bias_initial_std.has_value());  // not observable from a static log
}

}  // namespace
}  // namespace tandem::calib
