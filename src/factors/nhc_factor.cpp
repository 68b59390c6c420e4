#include "tandem/factors/nhc_factor.h"

#include "tandem/core/rotation.h"
#include "tandem/factors/imu_factor.h"

namespace tandem::factors {

NhcLever::NhcLever(const Eigen::Vector2d& std_m_s, const Eigen::Vector3d& p_b_c_b,
                   const Eigen::Vector3d& w_raw_b, const Eigen::Vector3d& w_var)
    : lever(p_b_c_b), w_raw(w_raw_b) {
  const Eigen::Matrix3d L = skew(p_b_c_b);
  const Eigen::Matrix2d R = Eigen::Matrix2d(std_m_s.cwiseAbs2().asDiagonal()) +
                            (L * w_var.asDiagonal() * L.transpose()).bottomRightCorner<2, 2>();
  sqrt_info = sqrtInformation<2>(R);
}

void NhcLever::sensorJacobian(const preint::CompensatedRate& r,
                              Eigen::Matrix<double, 2, preint::kSensorDim>* J) const {
  const Eigen::Matrix<double, 2, 3> UEL = sqrt_info * skew(lever).bottomRows<2>();
  J->block<2, 3>(0, preint::kGyroBias) += UEL * r.inv_scale.asDiagonal();
  J->block<2, 3>(0, preint::kGyroScale) += UEL * r.w.cwiseProduct(r.inv_scale).asDiagonal();
}

bool NonHolonomicFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> s(parameters[1]);
  const Eigen::Matrix3d C_T = nav.q_n_b.toRotationMatrix().transpose();
  const preint::CompensatedRate rate = preint::compensateRate(lever_.w_raw, s);
  const Eigen::Vector3d v_c = C_T * nav.v_eb_n + rate.w.cross(lever_.lever);
  Eigen::Map<Eigen::Vector2d>{residuals} = lever_.sqrt_info * v_c.tail<2>();
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, kNavTangent> J3 = Eigen::Matrix<double, 3, kNavTangent>::Zero();
    J3.block<3, 3>(0, kDv) = C_T;
    J3.block<3, 3>(0, kPhi) = C_T * skew(nav.v_eb_n);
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

IntervalNhcFactor::IntervalNhcFactor(const preint::Preintegration& partial,
                                     const Eigen::Vector3d& g_n, const Eigen::Vector3d& w_ie_n,
                                     const NhcLever& lever)
    : g_n_(g_n), w_ie_n_(w_ie_n), lever_(lever) {
  setIncrements(partial);
}

void IntervalNhcFactor::setIncrements(const preint::Preintegration& partial) {
  tau_ = partial.duration();
  dq_ = partial.deltaR();
  dv_ = partial.deltaV();
  J_v_ = partial.sensorJacobian().middleRows<3>(preint::kV);
  J_phi_ = partial.sensorJacobian().middleRows<3>(preint::kR);
  linearization_ = partial.linearization();
  earth_terms_ = tau_ * dv_ - partial.deltaVTau() - 2.0 * partial.deltaP();
}

bool IntervalNhcFactor::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> sensors(parameters[1]);
  const preint::SensorVector ds = sensors - linearization_;
  const Eigen::Vector3d theta = J_phi_ * ds;
  const Eigen::Matrix3d dR_c_T = (dq_ * quatExp(theta)).toRotationMatrix().transpose();
  const Eigen::Vector3d dv_c = dv_ + J_v_ * ds;
  const Eigen::Matrix3d C_T = nav.q_n_b.toRotationMatrix().transpose();
  const Eigen::Vector3d a = nav.v_eb_n + tau_ * g_n_ - tau_ * w_ie_n_.cross(nav.v_eb_n);
  const Eigen::Vector3d w_b = C_T * w_ie_n_;
  const Eigen::Vector3d v_b = dR_c_T * (C_T * a + dv_c + w_b.cross(earth_terms_));
  const preint::CompensatedRate rate = preint::compensateRate(lever_.w_raw, sensors);
  const Eigen::Vector3d v_c = v_b + rate.w.cross(lever_.lever);
  Eigen::Map<Eigen::Vector2d>{residuals} = lever_.sqrt_info * v_c.tail<2>();
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, kNavTangent> J3 = Eigen::Matrix<double, 3, kNavTangent>::Zero();
    J3.block<3, 3>(0, kDv) =
        dR_c_T * C_T * (Eigen::Matrix3d::Identity() - tau_ * skew(w_ie_n_));
    J3.block<3, 3>(0, kPhi) =
        dR_c_T * (C_T * skew(a) - skew(earth_terms_) * C_T * skew(w_ie_n_));
    const Eigen::Matrix<double, 2, kNavTangent> J = lever_.sqrt_info * J3.bottomRows<2>();
    navAmbientJacobian<2>(J, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    const Eigen::Matrix<double, 3, kSensorDim> J3 =
        skew(v_b) * rightJacobianSO3(theta) * J_phi_ + dR_c_T * J_v_;
    Eigen::Matrix<double, 2, kSensorDim> J = lever_.sqrt_info * J3.bottomRows<2>();
    lever_.sensorJacobian(rate, &J);
    Eigen::Map<Eigen::Matrix<double, 2, kSensorDim, Eigen::RowMajor>>{jacobians[1]} = J;
  }
  return true;
}

}  // namespace tandem::factors
