#pragma once
// Static (standstill) detection on windowed IMU statistics: the vehicle is
// static when, over the last `window` seconds, every axis' rate std is below
// gyro_std and every axis' specific-force std below accel_std, and the mean
// rate is below max_rate. Engine vibration raises the per-sample std (the
// bundled drive: 0.7-2.6 deg/s at rest), so the thresholds are the user's.
#include <Eigen/Core>
#include <cstdint>
#include <deque>

#include "tandem/core/time.h"
#include "tandem/imu/imu_sample.h"

namespace tandem::ins {

struct StaticDetectorOptions {
  double window = 1.0;        // [s]
  double gyro_std = 0.0087;   // [rad/s] (0.5 deg/s)
  double accel_std = 0.05;    // [m/s^2]
  double max_rate = 0.0175;   // [rad/s] (1 deg/s) mean body rate
};

class StaticDetector {
 public:
  explicit StaticDetector(const StaticDetectorOptions& options) : options_(options) {}

  // Feeds one (compensated) increment.
  void add(const imu::ImuSample& sample);
  bool isStatic() const;
  // Mean rate and specific force over the window.
  Eigen::Vector3d meanRate() const;
  Eigen::Vector3d meanSpecificForce() const;
  double windowDuration() const { return duration_; }

 private:
  StaticDetectorOptions options_;
  std::deque<imu::ImuSample> samples_;
  double duration_ = 0.0;
};

// When the zero-velocity / zero-angular-rate pair is applied, one clock for the
// filter (ekf::runFilter) and the smoother (smoother::ChainGraph): at the first
// IMU sample end t at or after the next epoch at which the window is static;
// the next epoch is then t + 1/rate_hz. The first epoch is the start t0.
class StaticUpdateClock {
 public:
  StaticUpdateClock(double rate_hz, Timestamp t0);
  // Whether the pair is due at the sample end t; advances the clock when it is.
  bool due(Timestamp t, bool is_static);

 private:
  std::int64_t period_ns_;
  Timestamp next_;
};

// When the non-holonomic pseudo-measurement is applied, one clock for the filter and the
// smoother alike: at the first IMU sample end t at or after the next epoch, the first one
// period after the start t0; the epochs then stay on the grid t0 + k / rate_hz (the ones a
// long sample spans are skipped).
class NhcUpdateClock {
 public:
  NhcUpdateClock(double rate_hz, Timestamp t0);
  // Whether the NHC is due at the sample end t; advances the clock when it is.
  bool due(Timestamp t);

 private:
  std::int64_t period_ns_;
  Timestamp next_;
};

}  // namespace tandem::ins
