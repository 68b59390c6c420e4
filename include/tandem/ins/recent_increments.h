#pragma once
// The body rate and specific force averaged over a short window that ends now: the lever-arm rate
// of the GNSS velocity and NHC models (ins::MeasurementOptions::lever_rate_window_s) and the specific
// force of the time-offset model (antenna::kAccelerationWindowS). One definition for the filter
// (over its propagation steps), the smoother's node schedule and its NHC instants (over the IMU
// pieces): the newest increments are summed, newest first, until their durations reach the window
// (all of them when they are shorter), and the sum is divided by the duration covered:
//   w = sum(dtheta) / sum(dt),   f = sum(dv) / sum(dt).
#include <Eigen/Core>
#include <deque>

#include "tandem/imu/imu_sample.h"

namespace tandem::ins {

struct WindowMean {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // [rad/s] or [m/s^2]; zero when nothing was covered
  double duration = 0.0;                           // the window covered [s]
};

// Accumulates increments handed newest first until `window_s` is covered.
class NewestFirstWindow {
 public:
  explicit NewestFirstWindow(double window_s) : window_s_(window_s) {}
  bool covered() const { return duration_ >= window_s_; }
  // Adds one (older) increment while the window is not covered yet; returns covered().
  bool add(const Eigen::Vector3d& increment, double dt) {
    if (covered()) return true;
    sum_ += increment;
    duration_ += dt;
    return covered();
  }
  WindowMean mean() const {
    WindowMean m;
    m.duration = duration_;
    if (duration_ > 0.0) m.mean = sum_ / duration_;
    return m;
  }

 private:
  double window_s_;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  double duration_ = 0.0;
};

// The newest increments of a stream, at least `span_s` of them (the longest window asked for).
class RecentIncrements {
 public:
  explicit RecentIncrements(double span_s) : span_s_(span_s) {}
  // The next increment in time order.
  void add(const imu::ImuSample& s);
  WindowMean meanRate(double window_s) const;           // of dtheta_b
  WindowMean meanSpecificForce(double window_s) const;  // of dv_b

 private:
  double span_s_;
  double held_s_ = 0.0;
  std::deque<imu::ImuSample> samples_;  // oldest first
};

}  // namespace tandem::ins
