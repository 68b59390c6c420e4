#pragma once
// Optional calibration states of the filter (issue 12): the IMU-GNSS time
// offset and the antenna lever arm, with the batch smoother's model
// (core/antenna_model.h, factors/gnss_calibration_factors.h), appended to the
// 21-element error state as random constants:
//   c = [ddelta (if time_offset), dl (3, if lever_arm)],  true = estimate + dc.
// delta is the offset's estimate relative to the configured imu.time_offset_s
// (tau = tau0 + delta); l = p_b_a_b, body FRD [m].
//
// The filter keeps its 21x21 covariance P as it is and the calibration blocks
// beside it (P_xc 21 x n_c, P_cc n_c x n_c), so a run without calibration is
// the plain filter bit for bit. Propagation: c' = 0, so P_xc <- Phi P_xc and
// P_cc is unchanged (Gelb 1974, Sect. 4.1, "random constant").
//
// Time offset, placement. A GNSS epoch stamped t_g happened at the IMU time
// t_g - delta (antenna_model.h); runFilter processes it at t_p = t_g - delta^
// (the current estimate, Ekf::gnssEventTime) where the data lie, so the
// first-order shift of the model only carries the estimate's error: the
// measurement is the antenna at t_p - (delta - delta_p), delta_p = t_g - t_p,
// whose nominal delta^ - delta_p is zero unless the epoch fell behind the
// filter's time (then it is applied at once with that residual shift). This is
// the filter's counterpart of the batch re-solving with the epochs moved by
// its estimate (smoother/options.h CalibrationOptions).
#include <Eigen/Core>

#include "tandem/ekf/error_state.h"

namespace tandem::ekf {

inline constexpr int kMaxCalibrationDim = 4;  // time offset, lever arm

struct CalibrationStateOptions {
  bool time_offset = false;
  bool lever_arm = false;
  double time_offset_std = 0.2;  // prior 1-sigma of delta [s] (the prior mean is 0: the config's offset)
  double lever_arm_std = 1.0;    // prior 1-sigma per axis [m] (the prior mean: EkfOptions::p_b_a_b)
  bool any() const { return time_offset || lever_arm; }
};

// Where each calibration quantity sits in c (-1: not estimated).
struct CalibrationLayout {
  int time_offset = -1;
  int lever_arm = -1;
  int dim = 0;
};
CalibrationLayout calibrationLayout(const CalibrationStateOptions& options);

using CalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCalibrationDim, 1>;
using CalMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCalibrationDim, kMaxCalibrationDim>;
using CrossCovariance = Eigen::Matrix<double, kStateDim, Eigen::Dynamic, 0, kStateDim, kMaxCalibrationDim>;

// The nominal calibration values.
struct CalibrationValues {
  double delta = 0.0;                                 // tau - tau0 [s]
  Eigen::Vector3d p_b_a_b = Eigen::Vector3d::Zero();  // [m]
};

// values (+) dc.
CalibrationValues applyCalibrationCorrection(const CalibrationValues& values, const CalibrationLayout& layout,
                                             const CalVector& dc);

// The prior covariance P_cc: diag(time_offset_std^2, lever_arm_std^2 I).
CalMatrix initialCalibrationCovariance(const CalibrationStateOptions& options, const CalibrationLayout& layout);

}  // namespace tandem::ekf
