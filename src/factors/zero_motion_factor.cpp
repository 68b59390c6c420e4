#include "tandem/factors/zero_motion_factor.h"

#include "tandem/core/rotation.h"

namespace tandem::factors {
namespace {

using Residual6 = Eigen::Matrix<double, 6, 1>;
using NavJacobian6 = Eigen::Matrix<double, 6, kNavTangent>;
using SensorJacobian6 = Eigen::Matrix<double, 6, kSensorDim>;

// The rate rows' sensor part, d(-w)/d[b_g, s_g] = [diag(1 / (1 + s_g)), diag(w / (1 + s_g))].
void addRateSensorJacobian(const preint::CompensatedRate& rate, double zaru_std, SensorJacobian6* J) {
  J->block<3, 3>(3, preint::kGyroBias) += Eigen::Matrix3d(rate.inv_scale.asDiagonal()) / zaru_std;
  J->block<3, 3>(3, preint::kGyroScale) +=
      Eigen::Matrix3d(rate.w.cwiseProduct(rate.inv_scale).asDiagonal()) / zaru_std;
}

}  // namespace

bool ZeroMotionFactor::Evaluate(double const* const* parameters, double* residuals,
                                double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> s(parameters[1]);
  const Eigen::Matrix3d C_T = nav.q_n_b.toRotationMatrix().transpose();
  const preint::CompensatedRate rate = preint::compensateRate(m_.w_raw_b, s);
  Eigen::Map<Residual6> e(residuals);
  e.head<3>() = nav.v_eb_n / m_.zupt_std;
  e.tail<3>() = (C_T * m_.w_ie_n - rate.w) / m_.zaru_std;
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    NavJacobian6 J = NavJacobian6::Zero();
    J.block<3, 3>(0, kDv) = Eigen::Matrix3d::Identity() / m_.zupt_std;
    J.block<3, 3>(3, kPhi) = C_T * skew(m_.w_ie_n) / m_.zaru_std;
    navAmbientJacobian<6>(J, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    SensorJacobian6 J = SensorJacobian6::Zero();
    addRateSensorJacobian(rate, m_.zaru_std, &J);
    Eigen::Map<Eigen::Matrix<double, 6, kSensorDim, Eigen::RowMajor>>{jacobians[1]} = J;
  }
  return true;
}

bool IntervalZeroMotionFactor::Evaluate(double const* const* parameters, double* residuals,
                                        double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> s(parameters[1]);
  const IntervalMotion::At at = motion_.evaluate(nav, s);
  const preint::CompensatedRate rate = preint::compensateRate(m_.w_raw_b, s);
  const bool want_nav = jacobians != nullptr && jacobians[0] != nullptr;
  const bool want_sensors = jacobians != nullptr && jacobians[1] != nullptr;
  IntervalMotion::NavJacobian Jv_nav, Jw_nav;
  IntervalMotion::SensorJacobian Jv_s, Jw_s;
  const Eigen::Vector3d w_ie_b =
      motion_.earthRateInBody(at, want_nav ? &Jw_nav : nullptr, want_sensors ? &Jw_s : nullptr);
  Eigen::Map<Residual6> e(residuals);
  e.head<3>() = at.v_b / m_.zupt_std;
  e.tail<3>() = (w_ie_b - rate.w) / m_.zaru_std;
  if (!want_nav && !want_sensors) return true;
  motion_.velocityJacobians(at, want_nav ? &Jv_nav : nullptr, want_sensors ? &Jv_s : nullptr);
  if (want_nav) {
    NavJacobian6 J;
    J.topRows<3>() = Jv_nav / m_.zupt_std;
    J.bottomRows<3>() = Jw_nav / m_.zaru_std;
    navAmbientJacobian<6>(J, parameters[0], jacobians[0]);
  }
  if (want_sensors) {
    SensorJacobian6 J;
    J.topRows<3>() = Jv_s / m_.zupt_std;
    J.bottomRows<3>() = Jw_s / m_.zaru_std;
    addRateSensorJacobian(rate, m_.zaru_std, &J);
    Eigen::Map<Eigen::Matrix<double, 6, kSensorDim, Eigen::RowMajor>>{jacobians[1]} = J;
  }
  return true;
}

}  // namespace tandem::factors
