#pragma once
// Optional calibration states of the filter (issue 12): the IMU-GNSS time
// offset and the antenna lever arm, with the batch smoother's model
// (core/antenna_model.h, factors/gnss_calibration_factors.h), and the IMU's
// mounting in the vehicle (the frame the NHC holds in), appended to the
// 21-element error state as random constants:
//   c = [ddelta (if time_offset), dl (3, if lever_arm), mu (3, if mounting)].
// delta is the offset's estimate relative to the configured imu.time_offset_s
// (tau = tau0 + delta), true = estimate + d; l = p_b_a_b, body FRD [m], true =
// estimate + dl; the mounting R_v_b (body to vehicle; the config's
// ekf.nhc_mounting_rpy_deg are its ZYX angles) with true R_b_v = Exp(mu) R_b_v
// (mu in body axes, the attitude's convention), so R_v_b,true = R_v_b Exp(-mu) and the
// NHC's h = E R_v_b v_c has dh/dmu = E R_v_b [v_c x] (nonHolonomicMountingJacobian).
// Roll of the mounting is seen only through the lateral/vertical mixing of
// w x l: with the constraint at the IMU it stays at its prior (reported so).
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

inline constexpr int kMaxCalibrationDim = 7;  // time offset, lever arm, mounting

struct CalibrationStateOptions {
  bool time_offset = false;
  bool lever_arm = false;
  bool mounting = false;
  double time_offset_std = 0.2;  // prior 1-sigma of delta [s] (the prior mean is 0: the config's offset)
  double lever_arm_std = 1.0;    // prior 1-sigma per axis [m] (the prior mean: EkfOptions::p_b_a_b)
  double mounting_std = 5.0 * 0.017453292519943295;  // prior 1-sigma per axis of mu [rad]
  bool any() const { return time_offset || lever_arm || mounting; }
};

// Where each calibration quantity sits in c (-1: not estimated).
struct CalibrationLayout {
  int time_offset = -1;
  int lever_arm = -1;
  int mounting = -1;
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
  Eigen::Matrix3d R_v_b = Eigen::Matrix3d::Identity();  // body -> vehicle (the NHC's frame)
};

// values (+) dc.
CalibrationValues applyCalibrationCorrection(const CalibrationValues& values, const CalibrationLayout& layout,
                                             const CalVector& dc);

// The prior covariance P_cc: diag(time_offset_std^2, lever_arm_std^2 I, mounting_std^2 I).
CalMatrix initialCalibrationCovariance(const CalibrationStateOptions& options, const CalibrationLayout& layout);

}  // namespace tandem::ekf
