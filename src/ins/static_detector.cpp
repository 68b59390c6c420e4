#include "tandem/ins/static_detector.h"

#include <cmath>

#include "tandem/core/assert.h"

namespace tandem::ins {

void StaticDetector::add(const imu::ImuSample& sample) {
  samples_.push_back(sample);
  duration_ += sample.dt;
  while (!samples_.empty() && duration_ - samples_.front().dt >= options_.window) {
    duration_ -= samples_.front().dt;
    samples_.pop_front();
  }
}

Eigen::Vector3d StaticDetector::meanRate() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const imu::ImuSample& s : samples_) sum += s.dtheta_b;
  return duration_ > 0.0 ? Eigen::Vector3d(sum / duration_) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d StaticDetector::meanSpecificForce() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const imu::ImuSample& s : samples_) sum += s.dv_b;
  return duration_ > 0.0 ? Eigen::Vector3d(sum / duration_) : Eigen::Vector3d::Zero();
}

bool StaticDetector::isStatic() const {
  if (duration_ < 0.999 * options_.window || samples_.size() < 3) return false;
  const Eigen::Vector3d w_mean = meanRate(), f_mean = meanSpecificForce();
  if (w_mean.norm() > options_.max_rate) return false;
  // Time-weighted variances of the per-sample rates and specific forces.
  Eigen::Vector3d w_var = Eigen::Vector3d::Zero(), f_var = Eigen::Vector3d::Zero();
  for (const imu::ImuSample& s : samples_) {
    w_var += (s.dtheta_b / s.dt - w_mean).cwiseAbs2() * s.dt;
    f_var += (s.dv_b / s.dt - f_mean).cwiseAbs2() * s.dt;
  }
  w_var /= duration_;
  f_var /= duration_;
  return w_var.maxCoeff() <= options_.gyro_std * options_.gyro_std &&
         f_var.maxCoeff() <= options_.accel_std * options_.accel_std;
}

StaticUpdateClock::StaticUpdateClock(double rate_hz, Timestamp t0)
    : period_ns_(std::llround(1e9 / rate_hz)), next_(t0) {
  TANDEM_ASSERT(rate_hz > 0.0, "StaticUpdateClock: the rate must be positive");
}

bool StaticUpdateClock::due(Timestamp t, bool is_static) {
  if (t < next_ || !is_static) return false;
  next_ = t.plusNanoseconds(period_ns_);
  return true;
}

NhcUpdateClock::NhcUpdateClock(double rate_hz, Timestamp t0) : period_ns_(std::llround(1e9 / rate_hz)) {
  TANDEM_ASSERT(rate_hz > 0.0, "NhcUpdateClock: the rate must be positive");
  next_ = t0.plusNanoseconds(period_ns_);
}

bool NhcUpdateClock::due(Timestamp t) {
  if (t < next_) return false;
  while (next_ <= t) next_ = next_.plusNanoseconds(period_ns_);
  return true;
}

}  // namespace tandem::ins
