#include "tandem/factors/nhc_factor.h"

#include "tandem/core/rotation.h"
#include "tandem/factors/imu_factor.h"

namespace tandem::factors {

NhcLever::NhcLever(const Eigen::Vector2d& std_m_s, const Eigen::Vector3d& p_b_c_b,
                   const Eigen::Vector3d& w_raw_b, const Eigen::Vector3d& w_var, const Eigen::Matrix3d& R_v_b_)
    : lever(p_b_c_b), w_raw(w_raw_b), R_v_b(R_v_b_) {
  const Eigen::Matrix3d L = R_v_b * skew(p_b_c_b);
  const Eigen::Matrix2d R = Eigen::Matrix2d(std_m_s.cwiseAbs2().asDiagonal()) +
                            (L * w_var.asDiagonal() * L.transpose()).bottomRightCorner<2, 2>();
  sqrt_info = sqrtInformation<2>(R);
}

void NhcLever::sensorJacobian(const preint::CompensatedRate& r,
                              Eigen::Matrix<double, 2, preint::kSensorDim>* J) const {
  const Eigen::Matrix<double, 2, 3> UEL = sqrt_info * (R_v_b * skew(lever)).bottomRows<2>();
  J->block<2, 3>(0, preint::kGyroBias) += UEL * r.inv_scale.asDiagonal();
  J->block<2, 3>(0, preint::kGyroScale) += UEL * r.w.cwiseProduct(r.inv_scale).asDiagonal();
}

bool NonHolonomicFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> s(parameters[1]);
  const Eigen::Matrix3d C_T = nav.q_n_b.toRotationMatrix().transpose();
  const preint::CompensatedRate rate = preint::compensateRate(lever_.w_raw, s);
  const Eigen::Vector3d v_c = lever_.R_v_b * (C_T * nav.v_eb_n + rate.w.cross(lever_.lever));
  Eigen::Map<Eigen::Vector2d>{residuals} = lever_.sqrt_info * v_c.tail<2>();
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, kNavTangent> J3 = Eigen::Matrix<double, 3, kNavTangent>::Zero();
    const Eigen::Matrix3d M_C_T = lever_.R_v_b * C_T;
    J3.block<3, 3>(0, kDv) = M_C_T;
    J3.block<3, 3>(0, kPhi) = M_C_T * skew(nav.v_eb_n);
    const Eigen::Matrix<double, 2, kNavTangent> J = lever_.sqrt_info * J3.bottomRows<2>();
    navAmbientJacobian<2>(J, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 2, kSensorDim> J = Eigen::Matrix<double, 2, kSensorDim>::Zero();
    lever_.sensorJacobian(rate, &J);
    Eigen::Map<Eigen::Matrix<double, 2, kSensorDim, Eigen::RowMajor>>{jacobians[1]} = J;
  }
  return true;
}

bool IntervalNhcFactor::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> sensors(parameters[1]);
  const IntervalMotion::At at = motion_.evaluate(nav, sensors);
  const preint::CompensatedRate rate = preint::compensateRate(lever_.w_raw, sensors);
  const Eigen::Vector3d v_c = lever_.R_v_b * (at.v_b + rate.w.cross(lever_.lever));
  Eigen::Map<Eigen::Vector2d>{residuals} = lever_.sqrt_info * v_c.tail<2>();
  if (jacobians == nullptr) return true;
  IntervalMotion::NavJacobian J_nav3;
  IntervalMotion::SensorJacobian J_s3;
  motion_.velocityJacobians(at, jacobians[0] != nullptr ? &J_nav3 : nullptr,
                            jacobians[1] != nullptr ? &J_s3 : nullptr);
  if (jacobians[0] != nullptr) {
    const Eigen::Matrix<double, 2, kNavTangent> J = lever_.sqrt_info * (lever_.R_v_b * J_nav3).bottomRows<2>();
    navAmbientJacobian<2>(J, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 2, kSensorDim> J = lever_.sqrt_info * (lever_.R_v_b * J_s3).bottomRows<2>();
    lever_.sensorJacobian(rate, &J);
    Eigen::Map<Eigen::Matrix<double, 2, kSensorDim, Eigen::RowMajor>>{jacobians[1]} = J;
  }
  return true;
}

}  // namespace tandem::factors
