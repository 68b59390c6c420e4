#include "tandem/imu/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <future>
#include <optional>
#include <thread>
#include <utility>

#include "tandem/core/huge_pages.h"

namespace tandem::imu {
namespace {

constexpr double kStandardGravity = 9.80665;  // [m/s^2], only to name the unit in messages

// The q-quantile of v (reordered in place).
double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// The likely unit mistake behind a median |f| far from gravity.
std::string forceCause(double median_force, double dt) {
  const auto near = [](double value, double target) { return value > 0.6 * target && value < 1.6 * target; };
  if (near(median_force, 1.0)) return "accelerometer in g? (multiply by 9.80665)";
  if (dt > 0.0 && near(median_force, kStandardGravity * dt)) {
    return "increments (dv over each interval) read as rates? (imu.format)";
  }
  if (dt > 0.0 && near(median_force, kStandardGravity / dt)) {
    return "rates read as increments? (imu.format)";
  }
  return "not m/s^2, or not an accelerometer";
}

}  // namespace

PlausibilityReport checkPlausibility(const ImuLog& log, double nominal_rate_hz, const std::string& what) {
  PlausibilityReport r;
  if (log.empty()) return r;
  // The rate statistics (its 99th percentile, the samples above full scale) on a second thread for a
  // long log: each statistic is a pass over the log and an nth_element of its values. The force and the
  // interval here, in one buffer in turn.
  struct RateStats {
    double p99 = 0.0;
    std::size_t over = 0;
    long first_over = -1;
  };
  const auto rateStats = [&log]() {
    RateStats out;
    std::vector<double> rate;
    rate.reserve(log.size());
    adviseHugePages(rate);
    for (std::size_t k = 0; k < log.size(); ++k) {
      const ImuSample& s = log[k];
      if (!(s.dt > 0.0)) continue;
      const double w = s.dtheta_b.norm() / s.dt;
      rate.push_back(w);
      if (w > kMaxGyroFullScale && out.over++ == 0) out.first_over = static_cast<long>(k);
    }
    out.p99 = percentile(rate, 0.99);
    return out;
  };
  constexpr std::size_t kThreadFrom = 1 << 16;  // samples
  std::optional<std::future<RateStats>> rate_async;
  if (log.size() >= kThreadFrom && std::thread::hardware_concurrency() >= 2) {
    rate_async.emplace(std::async(std::launch::async, rateStats));
  }
  std::size_t accel_over = 0;
  long first_accel_over = -1;
  std::vector<double> values;
  values.reserve(log.size());
  adviseHugePages(values);
  for (std::size_t k = 0; k < log.size(); ++k) {
    const ImuSample& s = log[k];
    if (!(s.dt > 0.0)) continue;
    const double f = s.dv_b.norm() / s.dt;
    values.push_back(f);
    if (f > kMaxAccelFullScale && accel_over++ == 0) first_accel_over = static_cast<long>(k);
  }
  r.median_force = percentile(values, 0.5);
  values.clear();
  for (std::size_t k = 1; k < log.size(); ++k) {
    if (log[k].dt > 0.0) values.push_back(log[k].dt);
  }
  r.median_dt = percentile(values, 0.5);
  const RateStats rate = rate_async ? rate_async->get() : rateStats();
  r.p99_rate = rate.p99;
  const std::size_t gyro_over = rate.over;
  const long first_gyro_over = rate.first_over;
  const double nominal_dt = nominal_rate_hz > 0.0 ? 1.0 / nominal_rate_hz : 0.0;
  const double period = r.median_dt > 0.0 ? r.median_dt : nominal_dt;
  if (!(r.median_force >= kMinMedianForce && r.median_force <= kMaxMedianForce)) {
    r.error = what + ": the median specific force is " + fmt("%.4g", r.median_force) +
              " m/s^2, gravity's 9.8 expected: " + forceCause(r.median_force, period);
  }
  if (r.p99_rate > kMaxSustainedRate) {
    r.warnings.push_back(what + ": 1 % of the samples turn faster than " + fmt("%.3g", r.p99_rate) +
                         " rad/s (no vehicle or walker does): gyro in deg/s? (multiply by pi/180)");
  }
  if (gyro_over > 0) {
    r.warnings.push_back(what + ": " + std::to_string(gyro_over) +
                         " samples above 2000 deg/s (the largest common gyro range), the first at t = " +
                         fmt("%.6f", log[static_cast<std::size_t>(first_gyro_over)].t.seconds()) +
                         " s: spikes or a wrong unit");
  }
  if (accel_over > 0) {
    r.warnings.push_back(what + ": " + std::to_string(accel_over) +
                         " samples above 16 g (the largest common accelerometer range), the first at t = " +
                         fmt("%.6f", log[static_cast<std::size_t>(first_accel_over)].t.seconds()) +
                         " s: spikes or a wrong unit");
  }
  if (r.median_dt > 0.0 && nominal_dt > 0.0 && std::abs(r.median_dt / nominal_dt - 1.0) > 0.1) {
    r.warnings.push_back(what + ": imu.rate_hz is " + fmt("%.6g", nominal_rate_hz) +
                         " Hz but the median sample interval is " + fmt("%.6g", r.median_dt) + " s (" +
                         fmt("%.6g", 1.0 / r.median_dt) + " Hz)");
  }
  return r;
}

}  // namespace tandem::imu
