#pragma once
// GNSS factors with the calibration as parameter blocks shared by every epoch
// (issue 12): the lever arm l = p_b_a_b (3, body FRD [m]) and the time offset
// tau = imu.time_offset_s (1, [s]). The measurement model is
// core/antenna_model.h's (delta = tau - tau0, tau0 the offset already applied
// to the IMU stamps; see there for the sign and where the first-order shift holds).
//
// Position (blocks: nav, lever, time offset):
//   o = C (l - delta (w x l)) - delta v,  p_a = llhPlusNed(p, o)
//   e = W nedFromLlhDelta(p_gnss, p_a),   W = diag(1 / std)
//   de/d[dr, dv, phi] = W D [I, -delta I, -[(C (l - delta w x l)) x]]
//   de/dl = W D C (I - delta [w x]),  de/dtau = -W D (v + C (w x l))
//   D = diag(llhPerNed(p) / llhPerNed(p_gnss)) (~ I), w the raw body rate at the epoch.
// Velocity (blocks: nav, sensors, lever, time offset):
//   v_a = v + C (w x l) - w_ie x (C l) - delta a_n,  e = U (v_a - v_gnss)
//   nav and sensor Jacobians as GnssVelocityFactor's (with the current l),
//   de/dl = U (C [w x] - [w_ie x] C),  de/dtau = -U a_n.
// a_n (the IMU's acceleration at the epoch) and R_v's lever-arm rate-noise term
// are fixed at construction (the initial estimate and the configured lever arm).
#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include "tandem/factors/nav_block.h"

namespace tandem::factors {

inline constexpr int kLeverDim = 3;
inline constexpr int kTimeOffsetDim = 1;

class GnssPositionCalibFactor final
    : public ceres::SizedCostFunction<3, kNavAmbient, kLeverDim, kTimeOffsetDim> {
 public:
  GnssPositionCalibFactor(const Eigen::Vector3d& p_gnss_llh, const Eigen::Vector3d& std_n,
                          const Eigen::Vector3d& w_raw_b, double tau0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d p_gnss_;
  Eigen::Vector3d weight_;
  Eigen::Vector3d w_raw_;
  double tau0_;
};

class GnssVelocityCalibFactor final
    : public ceres::SizedCostFunction<3, kNavAmbient, kSensorDim, kLeverDim, kTimeOffsetDim> {
 public:
  // R_v from std_n, w_var, the configured lever arm p_b_a_b0 and q_n_b (as GnssVelocityFactor).
  GnssVelocityCalibFactor(const Eigen::Vector3d& v_gnss_n, const Eigen::Vector3d& std_n,
                          const Eigen::Vector3d& w_raw_b, const Eigen::Vector3d& w_var,
                          const Eigen::Vector3d& p_b_a_b0, const Eigen::Quaterniond& q_n_b,
                          const Eigen::Vector3d& a_n, double tau0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d v_gnss_;
  Eigen::Vector3d w_raw_;
  Eigen::Vector3d a_n_;
  double tau0_;
  Eigen::Matrix3d sqrt_info_;
};

// A Gaussian prior on a Euclidean block of `size`: e = (x - mean) / std (per component).
class EuclideanPrior final : public ceres::CostFunction {
 public:
  EuclideanPrior(const Eigen::VectorXd& mean, const Eigen::VectorXd& std);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::VectorXd mean_;
  Eigen::VectorXd weight_;
};

}  // namespace tandem::factors
