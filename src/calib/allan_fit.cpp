// Reading the noise terms off Allan deviation curves (see allan_fit.h).
#include "tandem/calib/allan_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "allan_lines.h"
#include "tandem/core/assert.h"

namespace tandem::calib {
namespace {

using detail::consistent;
using detail::describeLine;
using detail::fitGaussMarkov;
using detail::fixedIntercept;
using detail::freeSlope;
using detail::LogCurve;
using detail::onLine;
using detail::upperBound;

std::string fmt(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

std::string tauRange(const TermFit& f) {
  return "tau " + fmt(f.tau_lo) + "-" + fmt(f.tau_hi) + " s (" + std::to_string(f.points) +
         " points)";
}

// White region: of the regions that start within the first
// white_start_octaves or before white_read_tau (white noise, when visible,
// dominates the short tau; vibration may hide the very shortest)
// and grow while the points stay on the -1/2 line, the longest with at least
// min_region_points points, a free slope within start_slope_tolerance of -1/2
// and residuals consistent with the error bars, and no shorter-tau point more
// than white_max_shortfall below its line. Returns its last index, or -1
// (upper bound).
int fitWhite(const LogCurve& c, int i_min, const AllanFitOptions& o, AxisAllanFit& out) {
  constexpr double p = -0.5;
  const double start_limit =
      std::max(c.x[0] + o.white_start_octaves * std::log(2.0), std::log(o.white_read_tau));
  int best_a = -1, best_b = -1;
  for (int a = 0; a + 1 < c.size() && a < i_min && c.x[a] <= start_limit; ++a) {
    int b = a;
    while (b + 1 < c.size() && onLine(c, b + 1, p, fixedIntercept(c, a, b, p), o)) ++b;
    // Shrink from the long end until the region is a clean -1/2 line.
    while (b - a + 1 >= o.min_region_points &&
           (std::abs(freeSlope(c, a, b) - p) > o.start_slope_tolerance ||
            !consistent(c, a, b, p, o))) {
      --b;
    }
    if (b - a + 1 < o.min_region_points) continue;
    // Band-limited white noise lies somewhat below the line at shorter tau;
    // far below, the "-1/2" stretch is the fall after a bump (vibration, a
    // short Gauss-Markov), not white noise.
    const double intercept = fixedIntercept(c, a, b, p);
    bool far_below = false;
    for (int j = 0; j < a && !far_below; ++j) {
      far_below = c.y[j] < intercept + p * c.x[j] - std::log(o.white_max_shortfall);
    }
    if (far_below) continue;
    if (b - a > best_b - best_a) {
      best_a = a;
      best_b = b;
    }
  }
  TermFit& fit = out.white;
  if (best_a < 0) {
    fit.status = FitStatus::kUpperBound;
    fit.value = upperBound(c, p, o.valley_max_error);
    out.notes.push_back("white noise: upper bound: no -1/2 slope region of " +
                        std::to_string(o.min_region_points) + "+ points starting below tau " +
                        fmt(std::exp(start_limit)) + " s (hidden by another term)");
    return -1;
  }
  const double amplitude = describeLine(c, best_a, best_b, p, fit);
  fit.value = amplitude * std::pow(o.white_read_tau, p) * std::sqrt(o.white_read_tau);
  fit.status = FitStatus::kFit;
  std::string note = "white noise: slope -1/2 fitted over " + tauRange(fit) + ", free slope " +
                     fmt(fit.free_slope) + ", rms residual " + fmt(100.0 * fit.rms_residual) + " %";
  if (o.white_read_tau < fit.tau_lo || o.white_read_tau > fit.tau_hi) {
    note += "; read at tau = " + fmt(o.white_read_tau) + " s by extrapolation";
  }
  const double intercept = std::log(amplitude);
  for (int j = 0; j < best_a; ++j) {
    if (c.y[j] < intercept + p * c.x[j] - std::max(o.residual_sigmas * c.d[j], o.residual_floor)) {
      note +=
          "; the curve at shorter tau lies below the line (band-limited noise, vibration or a "
          "periodic term): an effective white noise for tau >= " +
          fmt(fit.tau_lo) + " s";
      break;
    }
  }
  out.notes.push_back(note);
  return best_b;
}

// A zero-slope region grown from `seed` while the neighbours stay on the line
// through the region's weighted mean.
struct FlatRegion {
  int lo = 0, hi = 0;
  double level = 0.0, weight = 0.0;
};

FlatRegion growFlat(const LogCurve& c, int seed, const AllanFitOptions& o) {
  FlatRegion r{seed, seed, c.y[seed], 0.0};
  // An extension is kept while the region stays flat and consistent.
  const auto acceptable = [&](int lo, int hi) {
    if (hi - lo < 2) return true;
    return std::abs(freeSlope(c, lo, hi)) <= o.flat_slope_tolerance &&
           consistent(c, lo, hi, 0.0, o);
  };
  for (bool grown = true; grown;) {
    grown = false;
    if (r.lo > 0 && onLine(c, r.lo - 1, 0.0, r.level, o) && acceptable(r.lo - 1, r.hi)) {
      --r.lo;
      grown = true;
      r.level = fixedIntercept(c, r.lo, r.hi, 0.0);
    }
    if (r.hi + 1 < c.size() && onLine(c, r.hi + 1, 0.0, r.level, o) && acceptable(r.lo, r.hi + 1)) {
      ++r.hi;
      grown = true;
      r.level = fixedIntercept(c, r.lo, r.hi, 0.0);
    }
  }
  for (int i = r.lo; i <= r.hi; ++i) r.weight += c.weight(i);
  return r;
}

// The points with the fitted white noise and random walk removed,
// sigma'^2 = sigma^2 - N^2/tau - K^2 tau/3 (the terms' Allan variances add),
// where that removes at most three quarters of sigma^2;
// delta' = delta sigma^2 / sigma'^2 (the same absolute error of sigma^2).
LogCurve withoutWhiteAndWalk(const LogCurve& c, const AxisAllanFit& fit, std::vector<int>& index) {
  LogCurve floor;
  const double n2 = fit.white.status == FitStatus::kFit ? fit.white.value * fit.white.value : 0.0;
  const double k2 = fit.random_walk.status == FitStatus::kFit
                        ? fit.random_walk.value * fit.random_walk.value
                        : 0.0;
  for (int i = 0; i < c.size(); ++i) {
    const double var = std::exp(2.0 * c.y[i]);
    const double tau = std::exp(c.x[i]);
    const double rest = var - n2 / tau - k2 * tau / 3.0;
    if (rest < 0.25 * var) continue;
    floor.x.push_back(c.x[i]);
    floor.y.push_back(0.5 * std::log(rest));
    floor.d.push_back(c.d[i] * var / rest);
    index.push_back(i);
  }
  return floor;
}

// The flat region: on the curve without white noise and random walk, of the regions grown
// from every point, the best-determined (largest sum of weights) that is flat
// (at least min_region_points, |free slope| <= flat_slope_tolerance) and a
// valley (no point past the white region clearly below its level: the top of
// a bump, e.g. a Gauss-Markov or periodic term, is not a minimum).
void fitFlat(const LogCurve& c, int i_raw, int white_end, const AllanFitOptions& o,
             AxisAllanFit& out) {
  std::vector<int> index;
  const LogCurve f = withoutWhiteAndWalk(c, out, index);
  FlatRegion best;
  bool found = false;
  const int min_points = std::min(o.min_region_points, f.size());
  for (int seed = 0; seed < f.size(); ++seed) {
    const FlatRegion r = growFlat(f, seed, o);
    if (r.hi - r.lo + 1 < std::max(min_points, 2)) continue;
    if (std::abs(freeSlope(f, r.lo, r.hi)) > o.flat_slope_tolerance) continue;
    if (!consistent(f, r.lo, r.hi, 0.0, o)) continue;
    // The minimum, not the top of a bump: no well-determined point past the
    // white region lies clearly below it (few-cluster points scatter low).
    bool valley = true;
    for (int j = 0; j < f.size() && valley; ++j) {
      if ((j >= r.lo && j <= r.hi) || index[j] <= white_end || c.d[index[j]] > o.valley_max_error) {
        continue;
      }
      valley = f.y[j] >= r.level - std::max(o.valley_sigmas * f.d[j], o.residual_floor);
    }
    if (!valley) continue;
    if (!found || r.weight > best.weight) best = r;
    found = true;
  }
  TermFit& fit = out.bias_instability;
  out.tau_min = std::exp(c.x[i_raw]);
  const int last = c.size() - 1;
  const bool descending =
      white_end == last || (white_end >= 0 && onLine(c, last, -0.5, std::log(out.white.value), o));
  if (!found || descending) {
    fit = TermFit{};
    fit.status = FitStatus::kUpperBound;
    fit.value = upperBound(c, 0.0, o.valley_max_error) / kBiasInstabilityFactor;
    out.adev_min = fit.value * kBiasInstabilityFactor;
    out.notes.push_back(
        descending ? "bias instability: upper bound: the curve still falls as white "
                     "noise at the longest tau (" +
                         fmt(std::exp(c.x.back())) + " s); the flat minimum is beyond this log"
                   : "bias instability: upper bound: no flat region once white "
                     "noise and random walk are removed");
    return;
  }
  describeLine(f, best.lo, best.hi, 0.0, fit);
  out.adev_min = std::exp(best.level);
  fit.status = FitStatus::kFit;
  fit.value = out.adev_min / kBiasInstabilityFactor;
  out.notes.push_back("bias instability: flat level (white noise and random walk removed) over " +
                      tauRange(fit) + ", free slope " + fmt(fit.free_slope) + ", rms residual " +
                      fmt(100.0 * fit.rms_residual) + " %; lowest point at tau " +
                      fmt(out.tau_min) + " s");
}

// Random-walk region: the longest [a, last] (a past the lowest point) whose
// points all lie on the +1/2 line fitted over it, that rises steeply enough
// and ends significantly above the lowest point.
void fitRandomWalk(const LogCurve& c, int i_raw, const AllanFitOptions& o, AxisAllanFit& out) {
  constexpr double p = 0.5;
  TermFit& fit = out.random_walk;
  const int b = c.size() - 1;
  int best = -1;
  for (int a = b - 1; a > i_raw; --a) {
    const double intercept = fixedIntercept(c, a, b, p);
    bool all_on = true;
    for (int i = a; i <= b && all_on; ++i) all_on = onLine(c, i, p, intercept, o);
    if (!all_on) break;
    if (freeSlope(c, a, b) >= o.min_rw_slope &&
        c.y[b] - c.y[i_raw] >= o.min_rw_rise_sigmas * c.d[b]) {
      best = a;
    }
  }
  if (best >= 0) {
    const double amplitude = describeLine(c, best, b, p, fit);
    fit.status = FitStatus::kFit;
    fit.value = amplitude * std::sqrt(o.rw_read_tau) * std::sqrt(3.0 / o.rw_read_tau);
    out.notes.push_back("random walk: slope +1/2 fitted over " + tauRange(fit) + ", free slope " +
                        fmt(fit.free_slope) + ", read at tau = " + fmt(o.rw_read_tau) +
                        " s by extrapolation");
    return;
  }
  fit = TermFit{};
  fit.status = FitStatus::kUpperBound;
  fit.value = upperBound(c, p, o.valley_max_error) * std::sqrt(3.0);
  out.notes.push_back("random walk: upper bound: no significant +1/2 rise up to the longest tau (" +
                      fmt(std::exp(c.x.back())) +
                      " s); it needs a log of many times the tau where "
                      "it crosses the flat floor");
}

// The amplitude exp(intercept) of a fixed-slope term re-estimated over its
// region with the other terms' variance removed (where that leaves at least a
// quarter of sigma^2): the second pass of fitAllanAxis.
template <typename Others>
double refinedAmplitude(const LogCurve& c, const TermFit& fit, double p, Others others,
                        double fallback) {
  double sw = 0.0, swr = 0.0;
  for (int i = 0; i < c.size(); ++i) {
    const double tau = std::exp(c.x[i]);
    if (tau < fit.tau_lo * (1.0 - 1e-9) || tau > fit.tau_hi * (1.0 + 1e-9)) continue;
    const double var = std::exp(2.0 * c.y[i]);
    const double rest = var - others(tau);
    if (rest < 0.25 * var) continue;
    const double d = c.d[i] * var / rest;
    sw += 1.0 / (d * d);
    swr += (0.5 * std::log(rest) - p * c.x[i]) / (d * d);
  }
  return sw > 0.0 ? std::exp(swr / sw) : fallback;
}

// One channel's drift reading (see DriftReading): instability std and correlation time, random
// walk; `corr_times` collects the correlation times the curve shows (floor or valid Gauss-Markov).
void readDrift(const AxisAllanFit& f, int axis, DriftReading& out, std::vector<double>& corr_times) {
  const bool walk = f.random_walk.status == FitStatus::kFit;
  out.rrw[axis] = walk ? f.random_walk.value : 0.0;
  if (f.gauss_markov.valid) {
    out.instability[axis] = f.gauss_markov.sigma;
    out.gm_std[axis] = f.gauss_markov.sigma;
    out.gm_corr_time[axis] = f.gauss_markov.corr_time;
    corr_times.push_back(f.gauss_markov.corr_time);
    return;
  }
  // B with the lowest point's tau, unless the curve ends in a fitted random walk: then the floor
  // before it is (mostly) where white noise and walk cross, and the walk alone is the drift.
  out.instability[axis] = f.bias_instability.value;
  out.gm_std[axis] = walk ? 0.0 : f.bias_instability.value;
  out.gm_corr_time[axis] = f.tau_min;
  if (f.bias_instability.status == FitStatus::kFit) corr_times.push_back(f.tau_min);
}

// Second pass: white noise and random walk re-read over their regions with
// the flat floor (and each other) removed, then the floor again.
void refineWithTheFloor(const LogCurve& c, int i_raw, int white_end, const AllanFitOptions& o,
                        AxisAllanFit& out) {
  const double f2 = out.adev_min * out.adev_min;
  const bool has_white = out.white.status == FitStatus::kFit;
  const bool has_walk = out.random_walk.status == FitStatus::kFit;
  if (has_white) {
    const double k2 = has_walk ? out.random_walk.value * out.random_walk.value : 0.0;
    out.white.value = refinedAmplitude(
        c, out.white, -0.5, [&](double tau) { return f2 + k2 * tau / 3.0; }, out.white.value);
  }
  if (has_walk) {
    const double n2 = has_white ? out.white.value * out.white.value : 0.0;
    const double k = out.random_walk.value;
    out.random_walk.value =
        std::sqrt(3.0) *
        refinedAmplitude(
            c, out.random_walk, 0.5, [&](double tau) { return n2 / tau + f2; }, k / std::sqrt(3.0));
  }
  out.notes.pop_back();  // the first pass's bias-instability note (fitFlat's, the last)
  fitFlat(c, i_raw, white_end, o, out);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

AxisAllanFit fitAllanAxis(const std::vector<double>& tau, const std::vector<double>& adev,
                          const std::vector<double>& rel_error, const AllanFitOptions& options) {
  TANDEM_ASSERT(!tau.empty() && tau.size() == adev.size() && tau.size() == rel_error.size(),
                "fitAllanAxis: tau, adev and rel_error must have the same non-zero size");
  LogCurve c;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    c.x.push_back(std::log(tau[i]));
    c.y.push_back(std::log(std::max(adev[i], std::numeric_limits<double>::min())));
    c.d.push_back(std::max(rel_error[i], 1e-6));
  }
  AxisAllanFit out;
  const int i_raw = static_cast<int>(std::min_element(c.y.begin(), c.y.end()) - c.y.begin());
  const int white_end = fitWhite(c, std::max(i_raw, 1), options, out);
  fitRandomWalk(c, i_raw, options, out);
  fitFlat(c, i_raw, white_end, options, out);
  if (out.bias_instability.status == FitStatus::kFit)
    refineWithTheFloor(c, i_raw, white_end, options, out);
  const double white_n2 =
      out.white.status == FitStatus::kFit ? out.white.value * out.white.value : 0.0;
  out.gauss_markov = fitGaussMarkov(c, white_n2, options);
  if (out.gauss_markov.valid) {
    out.notes.push_back("Gauss-Markov fit (white + GM): T = " + fmt(out.gauss_markov.corr_time) +
                        " s (peak at 1.89 T inside the curve), rms residual " +
                        fmt(100.0 * out.gauss_markov.rms_residual) + " %");
  }
  return out;
}

ImuAllanFit fitAllan(const AllanCurves& curves, const AllanFitOptions& options) {
  TANDEM_ASSERT(!curves.points.empty(), "fitAllan: empty Allan curves");
  ImuAllanFit out;
  std::vector<double> tau, err;
  for (const AllanPoint& p : curves.points) {
    tau.push_back(p.tau);
    err.push_back(p.rel_error);
  }
  std::vector<double> corr_times;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> gyro, accel;
    for (const AllanPoint& p : curves.points) {
      gyro.push_back(p.gyro_adev[axis]);
      accel.push_back(p.accel_adev[axis]);
    }
    out.gyro[axis] = fitAllanAxis(tau, gyro, err, options);
    out.accel[axis] = fitAllanAxis(tau, accel, err, options);
    out.noise.arw[axis] = out.gyro[axis].white.value;
    out.noise.vrw[axis] = out.accel[axis].white.value;
    readDrift(out.gyro[axis], axis, out.gyro_drift, corr_times);
    readDrift(out.accel[axis], axis, out.accel_drift, corr_times);
  }
  out.corr_time_from_data = static_cast<int>(corr_times.size()) >= options.min_corr_time_channels;
  const double drift_tau = out.corr_time_from_data ? median(corr_times) : options.default_corr_time;
  out.noise.corr_time = imu::driftCorrTime(drift_tau);
  out.noise.gyro_bias_std = imu::driftNoise(out.gyro_drift.gm_std, out.gyro_drift.gm_corr_time,
                                            out.gyro_drift.rrw, out.noise.corr_time);
  out.noise.accel_bias_std = imu::driftNoise(out.accel_drift.gm_std, out.accel_drift.gm_corr_time,
                                             out.accel_drift.rrw, out.noise.corr_time);
  out.notes.push_back(
      (out.corr_time_from_data
           ? "drift correlation time: median of the Gauss-Markov T or the flat minimum's tau over " +
                 std::to_string(corr_times.size()) + " of 6 channels, " + fmt(drift_tau) + " s"
           : "drift correlation time: " + std::to_string(corr_times.size()) +
                 " of 6 channels show a floor or a Gauss-Markov in this log (" +
                 std::to_string(options.min_corr_time_channels) + " needed): the default " +
                 fmt(options.default_corr_time / 3600.0) + " h") +
      "; corr_time_h is max(that, 10 h), the matched model of docs/ekf.md#sensor-error-model");
  out.notes.push_back(
      "bias std = the drift (instability + random walk) as a Gauss-Markov of the long corr_time with "
      "the same short-term driving density; a constant turn-on bias does not show in an Allan "
      "curve: its prior (imu.noise.*_initial_std_*) comes from a multi-position or rate-table test");
  return out;
}

}  // namespace tandem::calib
