#pragma once
// Plausibility of an IMU log's values before any estimator sees them: the unit
// mistakes users make (gyro in deg/s, accel in g, increments read as rates or
// the reverse, a wrong nominal rate) and corrupt records (spikes far beyond any
// sensor's range).
//
// Rules (all on the rates w = dtheta/dt, f = dv/dt of each sample):
// - median |f| is gravity's ~9.8 m/s^2 for anything on Earth's surface (a
//   vehicle's accelerations average out): outside [kMinMedianForce,
//   kMaxMedianForce] the log is not in m/s^2 -> an error that names the likely
//   cause from the ratio (g: ~1; increments read as rates: ~g*dt; rates read
//   as increments: ~g/dt).
// - |w| above kMaxGyroFullScale (2000 deg/s, the largest common MEMS range) or
//   |f| above kMaxAccelFullScale (16 g) -> a warning with the count and the first
//   sample; the 99th percentile of |w| above kMaxSustainedRate (10 rad/s, no land
//   vehicle or walker turns that fast 1 % of the time) -> "gyro in deg/s?".
// - the median sample interval against the nominal rate (off by more than 10 %)
//   -> a warning.
// - a rate beyond kImpossibleRate / kImpossibleForce: rejected by the readers.
#include <string>
#include <vector>

#include "tandem/imu/imu_sample.h"

namespace tandem::imu {

inline constexpr double kMinMedianForce = 6.0;     // [m/s^2]
inline constexpr double kMaxMedianForce = 15.0;    // [m/s^2]
inline constexpr double kMaxGyroFullScale = 34.9;  // [rad/s], 2000 deg/s
inline constexpr double kMaxAccelFullScale = 157.0;  // [m/s^2], 16 g
inline constexpr double kMaxSustainedRate = 10.0;  // [rad/s], 99th percentile of |w|
// Beyond these a single value is no measurement at all (a corrupt record): the
// readers reject the line (an error with file:line) rather than integrate it.
inline constexpr double kImpossibleRate = 1.0e4;   // [rad/s], ~300x the largest gyro range
inline constexpr double kImpossibleForce = 1.0e6;  // [m/s^2], ~6000x the largest accelerometer range

struct PlausibilityReport {
  double median_force = 0.0;    // median |f| [m/s^2]
  double p99_rate = 0.0;        // 99th percentile |w| [rad/s]
  double median_dt = 0.0;       // median sample interval [s]
  std::string error;            // non-empty: the values cannot be in the documented units
  std::vector<std::string> warnings;
};

// `what` names the file in the messages; nominal_rate_hz is the config's rate.
PlausibilityReport checkPlausibility(const ImuLog& log, double nominal_rate_hz, const std::string& what);

}  // namespace tandem::imu
