#pragma once
// Conversions applied to a log once, before any estimator sees it.
#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "tandem/imu/imu_sample.h"

namespace tandem::imu {

// Rate samples -> increments over [t_{k-1}, t_k], stamped at t_k, by the
// trapezoidal rule: dtheta_k = (w_{k-1} + w_k) dt / 2 (exact for rates linear
// in time; Savage 1998, Sect. 7.1.1). The first sample only opens the first
// interval, so n samples give n-1 increments. Times must be strictly increasing
// (asserted; the reader checks and reports).
ImuLog incrementsFromRates(const std::vector<ImuRateSample>& rates);

// Sensor axes -> body: dtheta_b = R_b_s dtheta_s, dv_b = R_b_s dv_s (exact for a
// constant mounting rotation; the lever arm between sensor and body origin is
// zero by definition: the body origin is the IMU).
void rotateToBody(const Eigen::Quaterniond& q_b_s, ImuLog& log);

// Adds a constant offset to every timestamp (a late IMU clock has a negative offset).
void shiftTime(double offset_s, ImuLog& log);

// The median interval between consecutive samples' stamps [s] (the nominal rate of a log without
// one is its inverse; robust to gaps and jitter); 0 with fewer than two samples.
template <typename Sample>
double medianSampleInterval(const std::vector<Sample>& samples) {
  std::vector<double> dt;
  dt.reserve(samples.size());
  for (std::size_t k = 1; k < samples.size(); ++k) dt.push_back(secondsBetween(samples[k - 1].t, samples[k].t));
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

}  // namespace tandem::imu

namespace tandem::imu {

// Splits a sample at t_split (strictly inside its interval) assuming constant
// rates over the interval: the first part covers (t - dt, t_split], the second
// (t_split, t]. Their increments add up to the original exactly.
std::pair<ImuSample, ImuSample> splitSample(const ImuSample& sample, Timestamp t_split);

}  // namespace tandem::imu
