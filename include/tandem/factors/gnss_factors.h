#pragma once
// GNSS factors at the antenna, the filter's measurement models
// (ekf/gnss_measurement.h) as Ceres cost functions on one node.
//
// Position (parameter block: nav):
//   p_a = llhPlusNed(p, C l)                         (C = R_n_b, l = p_b_a_b)
//   e   = W nedFromLlhDelta(p_gnss, p_a),  W = diag(1 / std)
//   de/d[dr, phi] = W D [I, -[(C l) x]],   D = diag(llhPerNed(p) / llhPerNed(p_gnss)) (~ I)
// Velocity (parameter blocks: nav, sensors):
//   w   = (w_raw - b_g) / (1 + s_g)                  (w_raw: raw rate averaged over a short window)
//   v_a = v + C (w x l) - w_ie^n x (C l)
//   e   = U (v_a - v_gnss),  U^T U = R_v^-1, R_v = diag(std^2) + C [l x] diag(w_var) [l x]^T C^T
//   de/d[dv, phi] = U [I, -[(C (w x l)) x] + [w_ie x][(C l) x]]
//   de/db_g = U C [l x] diag(1 / (1 + s_g)),  de/ds_g = U C [l x] diag(w / (1 + s_g))
// R_v's lever-arm term (the averaged rate's white noise, as in the filter) is
// evaluated once, at the attitude given to the constructor.
#include <ceres/sized_cost_function.h>

#include "tandem/factors/nav_block.h"

namespace tandem::factors {

class GnssPositionFactor final : public ceres::SizedCostFunction<3, kNavAmbient> {
 public:
  GnssPositionFactor(const Eigen::Vector3d& p_gnss_llh, const Eigen::Vector3d& std_n,
                     const Eigen::Vector3d& p_b_a_b);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d p_gnss_;
  Eigen::Vector3d weight_;
  Eigen::Vector3d lever_;
};

// The whitened Jacobians of the antenna velocity v + C (w x l) - w_ie x (C l) (with w = rate.w, the
// compensated body rate) in the nav block (ambient, written through navAmbientJacobian at nav_block)
// and the sensor block (row-major 3 x 12): -[(C (w x l)) x] + [w_ie x][(C l) x] in phi, I in v,
// C [l x] diag(1 / (1 + s_g)) in b_g and C [l x] diag(w / (1 + s_g)) in s_g. Either output may be
// null. Shared by GnssVelocityFactor and GnssVelocityCalibFactor (the filter's H_v, whitened).
void antennaVelocityJacobians(const Eigen::Matrix3d& sqrt_info, const Eigen::Matrix3d& C,
                              const preint::CompensatedRate& rate, const Eigen::Vector3d& w_ie_n,
                              const Eigen::Vector3d& p_b_a_b, const double* nav_block, double* J_nav,
                              double* J_sensors);

class GnssVelocityFactor final : public ceres::SizedCostFunction<3, kNavAmbient, kSensorDim> {
 public:
  // R_v is built from std_n, w_var and q_n_b (the attitude estimate at construction).
  GnssVelocityFactor(const Eigen::Vector3d& v_gnss_n, const Eigen::Vector3d& std_n,
                     const Eigen::Vector3d& w_raw_b, const Eigen::Vector3d& w_var,
                     const Eigen::Vector3d& p_b_a_b, const Eigen::Quaterniond& q_n_b);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d v_gnss_;
  Eigen::Vector3d w_raw_;
  Eigen::Vector3d lever_;
  Eigen::Matrix3d sqrt_info_;
};

}  // namespace tandem::factors
