#pragma once
// The body-frame velocity and attitude at an instant tau inside the interval
// after node i, on node i's blocks through the partial preintegration dR(tau),
// dv(tau) from t_i: what the pseudo-measurements the filter applies between the
// nodes (NHC, ZUPT/ZARU) see there. In the Earth-fixed frame w = n_i
// (imu_residual.h), to first order in w_ie tau:
//   C_w_b(tau) = Exp(-w tau) C_i dR_c,
//   v_w(tau) = v_i + g tau + C_i dv_c - [w x] C_i dv_tau - 2 w x (v_i tau + g tau^2/2 + C_i dp),
// and v_b = C_w_b^T v_w is frame-invariant, so (w_b = C_i^T w)
//   v_b(tau) = dR_c^T (C_i^T a + dv_c + w_b x m),  a = v_i + g tau - tau w x v_i,
//   m = tau dv - dv_tau - 2 dp,  dR_c = dR Exp(J_phi ds),  dv_c = dv + J_v ds,
//   ds = sensors_i - linearization.
// Dropped: (w_ie tau)^2 terms, the sensor Jacobian of the Earth-rate term m (as
// the IMU residual) and the gravity change along the path.
// Jacobians (left attitude perturbation q (+) phi = Exp(phi) q, nav_block.h):
//   dv_b/d dv_i  = dR_c^T C_i^T (I - tau [w x]),
//   dv_b/d phi_i = dR_c^T (C_i^T [a x] - [m x] C_i^T [w x]),
//   dv_b/d ds    = [v_b x] Jr(J_phi ds) J_phi + dR_c^T J_v,  dv_b/d dr_i = 0.
// A fixed n-frame vector x seen in the body at tau, C_w_b(tau)^T x = dR_c^T C_i^T x
// for x = w (Exp(-w tau)^T w = w), has
//   d/d phi_i = dR_c^T C_i^T [x x],  d/d ds = [(dR_c^T C_i^T x) x] Jr(J_phi ds) J_phi.
#include <Eigen/Geometry>

#include "tandem/factors/nav_block.h"
#include "tandem/preint/preintegration.h"

namespace tandem::factors {

class IntervalMotion {
 public:
  using NavJacobian = Eigen::Matrix<double, 3, kNavTangent>;
  using SensorJacobian = Eigen::Matrix<double, 3, kSensorDim>;

  // `partial`: the preintegration from t_i to the instant; g_n, w_ie_n at node i.
  IntervalMotion(const preint::Preintegration& partial, const Eigen::Vector3d& g_n,
                 const Eigen::Vector3d& w_ie_n);
  // New increments (after re-integration about a new sensor estimate).
  void setIncrements(const preint::Preintegration& partial);
  double tau() const { return tau_; }
  const Eigen::Vector3d& earthRate() const { return w_ie_n_; }

  // The instant's kinematics at node i's values.
  struct At {
    Eigen::Matrix3d C_T;     // R_b_n at node i
    Eigen::Matrix3d dR_c_T;  // (dR Exp(theta))^T
    Eigen::Vector3d theta;   // J_phi ds
    Eigen::Vector3d a;
    Eigen::Vector3d v_b;     // body velocity at tau [m/s]
  };
  At evaluate(const NavState& nav, const preint::SensorVector& sensors) const;
  void velocityJacobians(const At& at, NavJacobian* J_nav, SensorJacobian* J_s) const;
  // C_w_b(tau)^T x_n for x_n = the Earth rate (w_ie_n), and its Jacobians (either may be null).
  Eigen::Vector3d earthRateInBody(const At& at, NavJacobian* J_nav, SensorJacobian* J_s) const;

 private:
  double tau_ = 0.0;
  Eigen::Quaterniond dq_;
  Eigen::Vector3d dv_;
  Eigen::Vector3d earth_terms_;  // m = tau dv - dv_tau - 2 dp
  Eigen::Matrix<double, 3, kSensorDim> J_v_, J_phi_;
  preint::SensorVector linearization_;
  Eigen::Vector3d g_n_, w_ie_n_;
};

}  // namespace tandem::factors
