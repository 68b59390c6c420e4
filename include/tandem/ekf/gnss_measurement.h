#pragma once
// GNSS position and velocity measurement models with the antenna lever arm,
// linearized in the error state of error_state.h (derivation: docs/ekf.md).
//
// Position (Groves 2013 eq. 14.111, in NED metres):
//   z_r = r_gnss - (r_est + C l)            (as a curvilinear NED offset)
//   H_r = [ I  0  -[(C l) x]  0 ... ]
// Velocity (the loosely coupled lever-arm model, Groves 2013 Ch. 14): the antenna moves with
//   v_a = v_eb^n + C (w_ib^b x l) - w_ie^n x (C l)          (= v + C (w_eb^b x l))
//   z_v = v_gnss - v_a_est
//   H_v = [ 0  I  -[(C (w x l)) x] + [w_ie x][(C l) x]  C [l x]  0  C [l x] diag(w)  0 ]
// with w the compensated body rate and l = p_b_a_b.
#include <Eigen/Core>

#include "tandem/core/gnss_epoch.h"
#include "tandem/ekf/calibration_states.h"
#include "tandem/ekf/error_state.h"

namespace tandem::ekf {

inline constexpr int kMaxMeasDim = 6;
using MeasVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMeasDim, 1>;
using MeasMatrix = Eigen::Matrix<double, Eigen::Dynamic, kStateDim, 0, kMaxMeasDim, kStateDim>;
using MeasCovariance = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasDim, kMaxMeasDim>;
using MeasCalMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasDim, kMaxCalibrationDim>;

struct Measurement {
  MeasVector z;       // innovation (measured - predicted) at the nominal state
  MeasMatrix H;
  MeasCovariance R;
  MeasCalMatrix Hc;   // columns of the calibration states (calibration_states.h); empty without them
};

// What the GNSS measurement needs for the calibration states: which are estimated,
// the nominal shift of the model (delta^ - delta_p, zero when the epoch is processed
// where the estimate places it) and the IMU's acceleration over the Earth (NED) there.
struct GnssCalibrationTerms {
  CalibrationLayout layout;
  double delta = 0.0;                             // [s]
  Eigen::Vector3d a_n = Eigen::Vector3d::Zero();  // [m/s^2]
};

// Position rows (always) and velocity rows (when use_velocity and the epoch has
// them). std_scale multiplies the epoch's std (RTKLIB quality inflation).
// w_ib_b is a body rate averaged over a short window; its white-noise variance
// w_var (per axis, [rad^2/s^2]) enters R_v through the lever arm:
// R_v += C [l x] diag(w_var) [l x]^T C^T.
// With `cal` the antenna is the one at t - delta of core/antenna_model.h (position
// o = C (l - delta w x l) - delta v, velocity v_a - delta a_n) and Hc holds the
// columns of the estimated calibration states: position [-(v + C (w x l)), C (I - delta [w x])],
// velocity [-a_n, C [w x] - [w_ie x] C] (antenna::positionOffsetJacobians,
// antennaVelocityJacobianLever); with delta = 0 the z, H and R are the plain ones.
Measurement gnssMeasurement(const NavState& nav, const Eigen::Vector3d& w_ib_b,
                            const Eigen::Vector3d& p_b_a_b, const GnssEpoch& epoch,
                            bool use_velocity, double std_scale,
                            const Eigen::Vector3d& w_var = Eigen::Vector3d::Zero(),
                            const GnssCalibrationTerms* cal = nullptr);

// Non-holonomic constraint: the body-frame velocity of the point p_b_c_b (where the constraint
// holds, e.g. the rear axle at the ground; relative to the IMU, body FRD) has no lateral and vertical
// component, z = 0 - E (R_b_n v + w x l), E = rows y, z; with C_true = (I + [phi x]) C,
// v_b,true = v_b + R_b_n dv + R_b_n [v x] phi (Shin 2001, Sect. 4.3; Groves 2013 Sect. 13.3.1), and
// w = (w_meas - b_g) / (1 + s_g) as in the GNSS velocity: H_bg = E [l x], H_sg = E [l x] diag(w).
// The Earth-rate part of the point's body velocity, -(R_b_n w_ie) x l (< 1e-4 m/s for l < 1.5 m),
// is dropped, here and in the smoother's NHC factors. std: lateral, vertical [m/s]; w_ib_b the
// averaged body rate and w_var its white-noise variance, added to R through the lever arm.
// R_v_b: the vehicle frame the constraint holds in (the IMU mounted rotated in the vehicle):
// z = -E R_v_b (R_b_n v + w x l), every row above premultiplied by R_v_b (R too).
Measurement nonHolonomicMeasurement(const NavState& nav, const Eigen::Vector2d& std,
                                    const Eigen::Vector3d& p_b_c_b = Eigen::Vector3d::Zero(),
                                    const Eigen::Vector3d& w_ib_b = Eigen::Vector3d::Zero(),
                                    const Eigen::Vector3d& w_var = Eigen::Vector3d::Zero(),
                                    const Eigen::Matrix3d& R_v_b = Eigen::Matrix3d::Identity());

// d h / d mu of that measurement (h = -z) for the mounting state of calibration_states.h,
// R_b_v' = Exp(mu) R_b_v: E R_v_b [v_c x], v_c = R_b_n v + w x l the constraint point's body velocity.
Eigen::Matrix<double, 2, 3> nonHolonomicMountingJacobian(const NavState& nav, const Eigen::Vector3d& p_b_c_b,
                                                         const Eigen::Vector3d& w_ib_b, const Eigen::Matrix3d& R_v_b);

// Zero-velocity update: z = 0 - v, H = [0 I 0 ...].
Measurement zeroVelocityMeasurement(const NavState& nav, double std);
// Zero angular rate while static: the compensated mean rate w must equal the
// Earth rate in body axes, z = w - R_b_n w_ie^n;
// H = [0, 0, R_b_n [w_ie x], I, 0, diag(w), 0] (bias, scale and attitude terms).
Measurement zeroRateMeasurement(const NavState& nav, const Eigen::Vector3d& w_ib_b, double std);
// The two as ONE 6-dim measurement (uncorrelated R: the same posterior as two sequential updates to first
// order), z = [-v; w - R_b_n w_ie^n], R = diag(zupt_std^2 I, zaru_std^2 I); w the compensated rate
// averaged over the static detector's window. The smoother's ZeroMotionFactor is this whitened.
Measurement staticMeasurement(const NavState& nav, const Eigen::Vector3d& w_ib_b, double zupt_std,
                              double zaru_std);

}  // namespace tandem::ekf
