#pragma once
// The GNSS antenna seen from the IMU state, with a lever arm and an IMU-GNSS
// time offset: the measurement functions of the calibration (issue 12), plain
// functions for the batch smoother's factors (factors/gnss_calibration_factors.h)
// and the filter's augmented states alike.
//
// Time offset. `tau` is the run config's imu.time_offset_s, which the readers
// add to every IMU stamp (imu::shiftTime): an IMU sample with raw stamp r is
// placed at r + tau on the GNSS time scale. The estimator runs on the IMU
// stamps shifted by the configured tau0; if the true offset is tau, a GNSS
// epoch stamped t_g happened at the shifted IMU time
//     t_g - delta,   delta = tau - tau0,
// so it measures the antenna at t_g - delta, expressed through the state at
// the node t_g to first order:
//     p_a(t - delta) ~ p_a(t) - v_a delta,  v_a(t - delta) ~ v_a(t) - a_n delta.
// (A GNSS log whose stamps run late by d, i.e. stamped t + d for an event at
// t, gives tau = tau0 + d.) The neglected terms are a_a delta^2 / 2 in
// position (|a| 2 m/s^2, |delta| 0.3 s: 9 cm; 0.1 s: 1 cm; 10 ms: 0.1 mm) and,
// in velocity, j delta^2 / 2 plus the lever arm's rotational terms
// C (dw/dt x l + w x (w x l)) delta, first order (0.5 rad/s^2 * 2 m * 0.3 s =
// 0.3 m/s; at 10 ms: 1 cm/s). So the model holds while |delta| is small
// relative to the dynamics (|delta| << |v| / |a|, |delta| |dw/dt| |l| below
// the velocity std); the batch therefore moves the GNSS epochs by its
// estimate and solves again until |delta| < 2 ms (smoother/options.h), and a
// second run from the calibrated config has delta ~ 0,
// where it is exact.
//
// Frames and conventions (docs/conventions.md): C = R_n_b, l = p_b_a_b (antenna
// from the IMU, body FRD), attitude perturbation C' = Exp(phi) C (so
// d(C x)/dphi = -[(C x) x]), w = w_ib_b, w_ie = w_ie_n, a_n the IMU's
// acceleration over the Earth in NED. Rates and acceleration are inputs
// (constants of the measurement), not functions of the state.
#include <Eigen/Core>

#include "tandem/core/rotation.h"

namespace tandem::antenna {

// The specific force in a_n is averaged over this long before the epoch (vibration), by the
// batch's node schedule and the filter alike [s].
inline constexpr double kAccelerationWindowS = 0.1;

// The lever arm in NED, C l: the antenna's offset from the IMU (Groves (2013)
// eq. 14.111 before the curvilinear map; geodesy/antenna.h adds it to an llh).
inline Eigen::Vector3d leverArmN(const Eigen::Matrix3d& R_n_b, const Eigen::Vector3d& p_b_a_b) {
  return R_n_b * p_b_a_b;
}

// The antenna velocity over the Earth (NED) of a rigid body, the lever-arm
// relation of Groves (2013) Ch. 14 (docs/ekf.md):
//   v_a = v + C (w_ib x l) - w_ie x (C l)   (= v + C (w_eb x l); w_en does not enter),
// with w_ib_b the (compensated) body rate and w_ie_n the Earth rate in n.
inline Eigen::Vector3d antennaVelocityN(const Eigen::Matrix3d& R_n_b, const Eigen::Vector3d& v_eb_n,
                                        const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& w_ie_n,
                                        const Eigen::Vector3d& p_b_a_b) {
  return v_eb_n + R_n_b * w_ib_b.cross(p_b_a_b) - w_ie_n.cross(R_n_b * p_b_a_b);
}

// Its inverse, the IMU velocity from the antenna's: v = v_a - C (w_ib x l) + w_ie x (C l).
inline Eigen::Vector3d imuVelocityFromAntennaN(const Eigen::Matrix3d& R_n_b, const Eigen::Vector3d& v_a_n,
                                               const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& w_ie_n,
                                               const Eigen::Vector3d& p_b_a_b) {
  return v_a_n - R_n_b * w_ib_b.cross(p_b_a_b) + w_ie_n.cross(R_n_b * p_b_a_b);
}

// The NED displacement from the IMU position at t to the antenna position at
// t - delta:  o = C (l - delta (w x l)) - delta v.
inline Eigen::Vector3d positionOffsetN(const Eigen::Matrix3d& C, const Eigen::Vector3d& v_n,
                                       const Eigen::Vector3d& w_b, const Eigen::Vector3d& l_b,
                                       double delta) {
  return C * (l_b - delta * w_b.cross(l_b)) - delta * v_n;
}

// Jacobians of positionOffsetN (the position residual's through D ~ I, see
// factors::GnssPositionFactor): do/dv, do/dphi, do/dl, do/ddelta.
struct PositionOffsetJacobians {
  Eigen::Matrix3d J_v;
  Eigen::Matrix3d J_phi;
  Eigen::Matrix3d J_l;
  Eigen::Vector3d J_delta;
};

inline PositionOffsetJacobians positionOffsetJacobians(const Eigen::Matrix3d& C,
                                                       const Eigen::Vector3d& v_n,
                                                       const Eigen::Vector3d& w_b,
                                                       const Eigen::Vector3d& l_b, double delta) {
  PositionOffsetJacobians J;
  J.J_v = -delta * Eigen::Matrix3d::Identity();
  J.J_phi = -skew(Eigen::Vector3d(C * (l_b - delta * w_b.cross(l_b))));
  J.J_l = C * (Eigen::Matrix3d::Identity() - delta * skew(w_b));
  J.J_delta = -(v_n + C * w_b.cross(l_b));
  return J;
}

// The antenna velocity over the Earth at t - delta (NED):
//   v_a = v + C (w x l) - w_ie x (C l) - delta a_n.
inline Eigen::Vector3d antennaVelocityN(const Eigen::Matrix3d& C, const Eigen::Vector3d& v_n,
                                        const Eigen::Vector3d& w_b, const Eigen::Vector3d& w_ie_n,
                                        const Eigen::Vector3d& l_b, const Eigen::Vector3d& a_n,
                                        double delta) {
  return antennaVelocityN(C, v_n, w_b, w_ie_n, l_b) - delta * a_n;
}

// The antenna velocity's measurement covariance: the receiver's (std_n per NED axis) plus the noise of
// the averaged body rate w in the lever-arm term C (w x l), w_var per body axis [rad^2/s^2]:
//   R_v = diag(std_n^2) + C [l x] diag(w_var) [l x]^T C^T.
// The filter's R_v and the smoother's GNSS velocity factors' (one model).
inline Eigen::Matrix3d antennaVelocityCovarianceN(const Eigen::Vector3d& std_n, const Eigen::Matrix3d& C,
                                                  const Eigen::Vector3d& p_b_a_b, const Eigen::Vector3d& w_var) {
  const Eigen::Matrix3d CL = C * skew(p_b_a_b);
  return Eigen::Matrix3d(std_n.cwiseAbs2().asDiagonal()) + CL * w_var.asDiagonal() * CL.transpose();
}

// Its Jacobians in l and delta (in v: I; in phi and the gyro errors: as without
// calibration, factors::GnssVelocityFactor): dv_a/dl = C [w x] - [w_ie x] C, dv_a/ddelta = -a_n.
inline Eigen::Matrix3d antennaVelocityJacobianLever(const Eigen::Matrix3d& C,
                                                    const Eigen::Vector3d& w_b,
                                                    const Eigen::Vector3d& w_ie_n) {
  return C * skew(w_b) - skew(w_ie_n) * C;
}

// The IMU's acceleration over the Earth (NED) from the compensated specific
// force: a_n = C f_b + g_n - (2 w_ie + w_en) x v (the NED velocity equation,
// Groves (2013) Sec. 5.4).
inline Eigen::Vector3d accelerationN(const Eigen::Matrix3d& C, const Eigen::Vector3d& f_b,
                                     const Eigen::Vector3d& g_n, const Eigen::Vector3d& w_ie_n,
                                     const Eigen::Vector3d& w_en_n, const Eigen::Vector3d& v_n) {
  return C * f_b + g_n - (2.0 * w_ie_n + w_en_n).cross(v_n);
}

}  // namespace tandem::antenna
