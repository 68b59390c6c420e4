#pragma once
// Noise coefficients read off Allan deviation curves (IEEE Std 952-1997,
// Annex C; El-Sheimy, Hou & Niu 2008, IEEE Trans. Instrum. Meas. 57(1)), per axis:
//
//   white noise (ARW / VRW) sigma(tau) = N / sqrt(tau)         slope -1/2, N = sigma(1 s)
//   bias instability        sigma_flat = sqrt(2 ln2 / pi) B    slope 0,    B = sigma_min / 0.664
//   rate / accel. random walk sigma(tau) = K sqrt(tau / 3)      slope +1/2, K = sigma(3 s)
//
// Units: N [rad/sqrt(s)] or [m/s/sqrt(s)], B [rad/s] or [m/s^2], K [rad/s/sqrt(s)]
// or [m/s^2/sqrt(s)] (SI; datasheet units only in calib_io).
//
// The -1/2 and +1/2 lines are fitted with their slope FIXED, by weighted least
// squares in log-log (weights 1/delta^2, delta the relative error bar) over a
// region grown point by point while each point stays within
// max(residual_sigmas * delta, residual_floor) of the line: the white region
// from the shortest tau that follows the slope, the random-walk region back
// from the longest tau. The flat (slope 0) region is the best-determined one
// (largest sum of weights) of the regions grown from each point, and
// sigma_min its weighted mean level, not the lowest point: the few-cluster
// points at long tau scatter with a heavy lower tail (chi-square with few
// degrees of freedom), so the lowest point is biased low and unstable.
// The terms' Allan variances add (IEEE 952 Annex C), so the flat region is
// sought on sigma^2 - N^2/tau - K^2 tau/3, and in a second pass N and K are
// re-estimated over their regions with the floor removed, then the floor
// again: each reading is then free of the others' leakage (a few % to 20 %
// in simulation otherwise).
//
// When a term is not visible in the log (too short, or hidden by another
// term) the figure is an UPPER BOUND, never a guess: every term's Allan
// variance adds to the others', so sigma(tau_i)(1 + 2 delta_i) bounds each one
// at every well-determined tau_i (delta_i <= valley_max_error; for B: the
// flicker floor is reached from below, so the bound is approximate). Statuses
// and notes say which.
#include <array>
#include <string>
#include <vector>

#include "tandem/calib/allan.h"
#include "tandem/imu/imu_model.h"

namespace tandem::calib {

// sqrt(2 ln 2 / pi): the flicker floor of the Allan deviation per unit B.
inline constexpr double kBiasInstabilityFactor = 0.6642824702679596;

struct AllanFitOptions {
  double residual_sigmas = 2.0;         // region membership, in error bars
  double residual_floor = 0.02;         // ... but never tighter than 2 % (log)
  double start_slope_tolerance = 0.15;  // the white region starts where the slope is -1/2 +- this
  double white_start_octaves = 4.0;     // ... within this many octaves of the shortest tau,
                                        //     or before white_read_tau
  int min_region_points = 3;            // fewer cannot show a slope
  double white_max_shortfall = 3.0;     // shorter-tau points at most this factor below the line
  double min_rw_rise_sigmas =
      2.0;  // the random-walk region must end this many error bars above the minimum
  double min_rw_slope = 0.25;         // ... and rise at least this steeply (free slope)
  double flat_slope_tolerance = 0.2;  // |free slope| of a flat region
  double valley_max_error = 0.25;     // points checked for lying below a flat region (and
                                      // used for bounds) ...
  double valley_sigmas = 3.0;         // ... by more than this many error bars
  double white_read_tau = 1.0;        // [s]
  double rw_read_tau = 3.0;           // [s]
  double default_corr_time = 3600.0;  // [s] when fewer channels than below show their minimum
  int min_corr_time_channels = 4;     // of the six
};

enum class FitStatus { kFit, kUpperBound };

struct TermFit {
  double value = 0.0;  // SI coefficient (N, B or K)
  FitStatus status = FitStatus::kUpperBound;
  double tau_lo = 0.0;  // tau range used [s]
  double tau_hi = 0.0;
  int points = 0;
  double free_slope = 0.0;    // weighted LS slope over the range (quality: compare to the nominal)
  double rms_residual = 0.0;  // rms of log(sigma) about the fitted line (relative, e.g. 0.01 = 1 %)
};

// The estimators' own bias model, fitted to the curve: white noise plus a
// first-order Gauss-Markov bias of std sigma and correlation time T, whose Allan
// variance is sigma^2 (T/tau)^2 (2 tau/T - 3 + 4 e^{-tau/T} - e^{-2 tau/T})
// (rising as a random walk for tau << T, peaking at 0.62 sigma near 1.89 T,
// falling as white noise beyond). Weighted least squares on sigma^2(tau) over
// the well-determined points for each T of a log-spaced grid, the best T kept.
// valid: the peak 1.89 T lies at least an octave inside the well-determined
// curve at both ends (else only sigma^2/T could be told, and a random walk
// could pass for it), it exceeds the white noise of the -1/2 line at its peak
// (a short-T one is white noise by another name) and the residuals are
// consistent with the error bars.
struct GaussMarkovFit {
  bool valid = false;
  double sigma = 0.0;         // [rad/s] or [m/s^2]
  double corr_time = 0.0;     // [s]
  double rms_residual = 0.0;  // of log(sigma), relative
};

struct AxisAllanFit {
  TermFit white;             // N
  TermFit bias_instability;  // B
  double tau_min = 0.0;      // tau of the lowest point [s]
  double adev_min = 0.0;     // sigma_min: the flat level (or the last point for a bound)
  TermFit random_walk;       // K
  GaussMarkovFit gauss_markov;
  std::vector<std::string> notes;
};

// One channel: tau [s], sigma(tau) and the relative error bars (equal sizes, >= 1 point).
AxisAllanFit fitAllanAxis(const std::vector<double>& tau, const std::vector<double>& adev,
                          const std::vector<double>& rel_error,
                          const AllanFitOptions& options = {});

// One sensor's in-run drift as read off its curves, per axis (SI): the bias instability as a
// first-order Gauss-Markov (std, correlation time) and the random-walk density. The instability:
// the Gauss-Markov fit (sigma, T) where valid; else, when the curve ends in a fitted random walk,
// none (gm_std 0: the floor before the walk is then mostly where white noise and walk cross, and
// counting it as a drift of 2 B^2 / tau_min too would count the same rise twice); else B (the flat
// floor, or its bound) with the tau of the lowest point as correlation time. The random walk: K
// where fitted, else 0 (one hidden under the floor has K^2 tau_min / 3 <= 0.44 B^2, i.e.
// K^2 <= 1.32 B^2 / tau_min, below the 2 B^2 / tau_min counted for B, which covers it).
// `instability` is the level s_gm (GM sigma or B) whatever the walk: the stationary in-run spread
// a bias calibrated at another time has (multi_position.yaml's prior).
struct DriftReading {
  Eigen::Vector3d instability = Eigen::Vector3d::Zero();
  Eigen::Vector3d gm_std = Eigen::Vector3d::Zero();
  Eigen::Vector3d gm_corr_time = Eigen::Vector3d::Constant(3600.0);  // [s]
  Eigen::Vector3d rrw = Eigen::Vector3d::Zero();
};

struct ImuAllanFit {
  std::array<AxisAllanFit, 3> gyro;
  std::array<AxisAllanFit, 3> accel;
  DriftReading gyro_drift, accel_drift;
  // The estimator noise model these give (the drift part of docs/ekf.md#sensor-error-model, the
  // formula of imu::noiseFromErrorModel): arw, vrw = N; corr_time = imu::driftCorrTime(the median
  // over the channels of the drift's correlation time where at least min_corr_time_channels of the
  // six show a floor or a valid Gauss-Markov, else options.default_corr_time), i.e. at least 10 h;
  // bias std = imu::driftNoise(gm_std, gm_corr_time, rrw, corr_time). The prior (initial) stds are
  // not set: a constant turn-on bias does not show in an Allan curve (multi-position or rate-table
  // test). Scale-factor stds keep the ImuNoise defaults (not observable from a static log).
  imu::ImuNoise noise;
  bool corr_time_from_data = false;
  std::vector<std::string> notes;
};

ImuAllanFit fitAllan(const AllanCurves& curves, const AllanFitOptions& options = {});

}  // namespace tandem::calib
