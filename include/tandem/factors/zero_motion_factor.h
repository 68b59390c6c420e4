#pragma once
// Zero velocity and zero angular rate while the IMU is static: the filter's
// ekf.zupt pair (ekf::staticMeasurement, one 6-dim update) as one 6-dim factor,
//   e = U [v_eb_n; C^T w_ie - w],  w = (w_raw - b_g) / (1 + s_g),
//   U = diag(I / zupt_std, I / zaru_std),
// the filter's -z whitened by the same R (Groves 2013 Sect. 15.3: ZUPT and ZARU),
// with w_raw the raw body rate averaged over the static detector's window
// (ins::StaticDetector) and w_ie the Earth rate at the node's latitude when the
// factor is made (its latitude derivative, < 1e-11 rad/s per metre, is dropped
// as in the filter's H).
// Jacobians (left attitude perturbation q (+) phi = Exp(phi) q, nav_block.h):
//   de/d dv = I / zupt_std,  de/d phi = C^T [w_ie x] / zaru_std,
//   de/d b_g = diag(1 / (1 + s_g)) / zaru_std,  de/d s_g = diag(w / (1 + s_g)) / zaru_std,
// the filter's H = [0 I 0 ...; 0 0 C^T [w_ie x] I 0 diag(w) 0] to first order in s_g.
#include <ceres/sized_cost_function.h>

#include "tandem/factors/interval_motion.h"
#include "tandem/factors/nav_block.h"

namespace tandem::factors {

struct ZeroMotion {
  Eigen::Vector3d w_raw_b = Eigen::Vector3d::Zero();  // raw body rate, mean over the static window [rad/s]
  Eigen::Vector3d w_ie_n = Eigen::Vector3d::Zero();   // Earth rate [rad/s]
  double zupt_std = 0.02;                             // [m/s]
  double zaru_std = 1e-4;                             // [rad/s]
};

class ZeroMotionFactor final : public ceres::SizedCostFunction<6, kNavAmbient, kSensorDim> {
 public:
  explicit ZeroMotionFactor(const ZeroMotion& m) : m_(m) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ZeroMotion m_;
};

// The same pair at an instant tau inside the interval after node i (the filter's
// static epochs between the nodes), on node i's blocks through IntervalMotion:
//   e = U [v_b(tau); C_w_b(tau)^T w_ie - w].
// The velocity rows are in body axes: with the isotropic zupt_std, |U v_b| = |U v_n|
// and J_b^T J_b = J_n^T J_n, the same cost and information as the filter's v_n rows.
class IntervalZeroMotionFactor final : public ceres::SizedCostFunction<6, kNavAmbient, kSensorDim> {
 public:
  // `partial`: the preintegration from t_i to the instant; g_n at node i (the Earth rate is m.w_ie_n).
  IntervalZeroMotionFactor(const preint::Preintegration& partial, const Eigen::Vector3d& g_n, const ZeroMotion& m)
      : motion_(partial, g_n, m.w_ie_n), m_(m) {}
  void setIncrements(const preint::Preintegration& partial) { motion_.setIncrements(partial); }
  double tau() const { return motion_.tau(); }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  IntervalMotion motion_;
  ZeroMotion m_;
};

}  // namespace tandem::factors
