#pragma once
// The measurement model every estimator applies the same way: the filter (ekf::EkfOptions) and the
// smoothers (smoother::SmootherOptions) are these options plus their own, so rts and batch cannot
// use different models. SI units. Read once from the run config (io/config.h; docs/formats.md lists
// which keys are shared).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "tandem/imu/imu_model.h"
#include "tandem/ins/static_detector.h"

namespace tandem::ins {

struct MeasurementOptions {
  imu::ImuNoise noise;
  Eigen::Vector3d p_b_a_b = Eigen::Vector3d::Zero();  // lever arm, antenna rel. to IMU, body FRD [m]
  bool use_velocity = true;                           // GNSS velocity rows
  // The filter's NIS gate (chi-square probability; <= 0 disables); the smoothers' zero-velocity
  // test of a static epoch uses it too (docs/smoother.md).
  double gate_probability = 0.9999;
  // After this many consecutive rejected epochs the next is accepted (the gate re-opens):
  // the filter's and the window's innovation gates.
  int gate_reopen_after = 5;
  // RTKLIB quality: the epoch's std multiplied by these for float (Q=2) and other non-fix (Q=3..6).
  double float_std_factor = 3.0;
  double single_std_factor = 10.0;
  // The body rate in the lever-arm velocity term is averaged over this window (one 200 Hz sample
  // of a consumer gyro is ~0.7 deg/s of noise); the averaged rate's noise, ARW^2 / window, is added
  // to R_v through the lever arm. [s]
  double lever_rate_window_s = 0.02;
  // Non-holonomic constraint (land vehicle: no lateral or vertical velocity of the point
  // nhc_p_b_c_b in the vehicle frame R_v_b), nhc_rate_hz times per second with std
  // nhc_std (lateral, vertical) [m/s]; the smoothers give a node the same information per second.
  bool nhc = false;
  double nhc_rate_hz = 10.0;                                   // [Hz]
  Eigen::Vector2d nhc_std = Eigen::Vector2d::Constant(0.1);    // [m/s]
  Eigen::Vector3d nhc_p_b_c_b = Eigen::Vector3d::Zero();       // from the IMU, body FRD [m]
  Eigen::Matrix3d nhc_R_v_b = Eigen::Matrix3d::Identity();     // body -> the vehicle frame
  // Zero velocity + zero angular rate while the IMU window is static (StaticDetector), at
  // zupt_rate_hz, one 6-dim measurement (ekf::staticMeasurement, factors::ZeroMotionFactor).
  bool zupt = false;
  double zupt_rate_hz = 1.0;  // [Hz]
  double zupt_std = 0.02;     // [m/s]
  double zaru_std = 0.0;      // [rad/s]; 0 = max(ARW) / sqrt(window) (zeroRateStd)
  StaticDetectorOptions static_detector;

  // The factor on a GNSS epoch's std for its RTKLIB quality (1 = fix or 0 = not given: 1).
  double qualityStdScale(int quality) const {
    if (quality == 2) return float_std_factor;
    if (quality >= 3) return single_std_factor;
    return 1.0;
  }
};

// The zero-rate std [rad/s]: the configured one, or (configured <= 0) the rate noise of the window's
// mean, max(ARW) / sqrt(window) (window at least 1 ms).
inline double zeroRateStd(double configured, const imu::ImuNoise& noise, double window_s) {
  if (configured > 0.0) return configured;
  return noise.arw.maxCoeff() / std::sqrt(std::max(window_s, 1e-3));
}

}  // namespace tandem::ins
