#pragma once
// Non-holonomic constraint of a land vehicle at one node (the filter's
// ekf nhc pseudo-measurement): no lateral and no vertical body velocity at the IMU,
//   v_b = C^T v_eb_n,   e = [v_b,y / std_lat, v_b,z / std_vert]
//   de/d[dv, phi] = [E C^T, E C^T [v x]] / std,   E = rows y, z of I.
// (With q (+) phi = Exp(phi) q: C^T -> C^T (I - [phi x]), so d(C^T v)/dphi = C^T [v x].)
#include <ceres/sized_cost_function.h>

#include <Eigen/Geometry>

#include "tandem/factors/nav_block.h"
#include "tandem/preint/preintegration.h"

namespace tandem::factors {

class NonHolonomicFactor final : public ceres::SizedCostFunction<2, kNavAmbient> {
 public:
  // std_m_s: lateral, vertical [m/s].
  explicit NonHolonomicFactor(const Eigen::Vector2d& std_m_s) : weight_(std_m_s.cwiseInverse()) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d weight_;  // 1 / std: lateral, vertical
};

// The same constraint at an instant tau inside the interval after node i (the
// filter applies it nhc_rate_hz times per second, between the nodes too), on
// node i's blocks through the partial preintegration dR(tau), dv(tau) from t_i.
// In the Earth-fixed frame w = n_i (imu_residual.h), to first order in w_ie tau:
//   C_w_b(tau) = Exp(-w tau) C_i dR_c,
//   v_w(tau) = v_i + g tau + C_i dv_c - [w x] C_i dv_tau - 2 w x (v_i tau + g tau^2/2 + C_i dp),
// and v_b = C_w_b^T v_w is frame-invariant, so (w_b = C_i^T w)
//   v_b(tau) = dR_c^T (C_i^T a + dv_c + w_b x m),  a = v_i + g tau - tau w x v_i,
//   m = tau dv - dv_tau - 2 dp,  dR_c = dR Exp(J_phi ds),  dv_c = dv + J_v ds,
//   ds = sensors_i - linearization,  e = E v_b / std  (E = rows y, z).
// Dropped: (w_ie tau)^2 terms, the sensor Jacobian of the Earth-rate term m (as
// the IMU residual) and the gravity change along the path.
// Jacobians (left attitude perturbation, as NonHolonomicFactor):
//   de/d dv_i  = E dR_c^T C_i^T (I - tau [w x]) / std,
//   de/d phi_i = E dR_c^T (C_i^T [a x] - [m x] C_i^T [w x]) / std,
//   de/d ds    = E ([v_b x] Jr(J_phi ds) J_phi + dR_c^T J_v) / std,  de/d dr_i = 0.
class IntervalNhcFactor final : public ceres::SizedCostFunction<2, kNavAmbient, kSensorDim> {
 public:
  // `partial`: the preintegration from t_i to the instant; g_n, w_ie_n at node i.
  IntervalNhcFactor(const preint::Preintegration& partial, const Eigen::Vector3d& g_n,
                    const Eigen::Vector3d& w_ie_n, const Eigen::Vector2d& std_m_s);
  // New increments (after re-integration about a new sensor estimate).
  void setIncrements(const preint::Preintegration& partial);
  double tau() const { return tau_; }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double tau_ = 0.0;
  Eigen::Quaterniond dq_;
  Eigen::Vector3d dv_;
  Eigen::Vector3d earth_terms_;  // m = tau dv - dv_tau - 2 dp
  Eigen::Matrix<double, 3, kSensorDim> J_v_, J_phi_;
  preint::SensorVector linearization_;
  Eigen::Vector3d g_n_, w_ie_n_;
  Eigen::Vector2d weight_;  // 1 / std: lateral, vertical
};

}  // namespace tandem::factors
