#include "tandem/factors/nhc_factor.h"

#include "tandem/core/rotation.h"

namespace tandem::factors {

bool NonHolonomicFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Matrix3d C_T = nav.q_n_b.toRotationMatrix().transpose();
  const Eigen::Vector3d v_b = C_T * nav.v_eb_n;
  residuals[0] = weight_.x() * v_b.y();
  residuals[1] = weight_.y() * v_b.z();
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  Eigen::Matrix<double, 3, kNavTangent> J3 = Eigen::Matrix<double, 3, kNavTangent>::Zero();
  J3.block<3, 3>(0, kDv) = C_T;
  J3.block<3, 3>(0, kPhi) = C_T * skew(nav.v_eb_n);
  const Eigen::Matrix<double, 2, kNavTangent> J = weight_.asDiagonal() * J3.bottomRows<2>();
  navAmbientJacobian<2>(J, parameters[0], jacobians[0]);
  return true;
}

IntervalNhcFactor::IntervalNhcFactor(const preint::Preintegration& partial,
                                     const Eigen::Vector3d& g_n, const Eigen::Vector3d& w_ie_n,
                                     const Eigen::Vector2d& std_m_s)
    : g_n_(g_n), w_ie_n_(w_ie_n), weight_(std_m_s.cwiseInverse()) {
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
  residuals[0] = weight_.x() * v_b.y();
  residuals[1] = weight_.y() * v_b.z();
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, kNavTangent> J3 = Eigen::Matrix<double, 3, kNavTangent>::Zero();
    J3.block<3, 3>(0, kDv) =
        dR_c_T * C_T * (Eigen::Matrix3d::Identity() - tau_ * skew(w_ie_n_));
    J3.block<3, 3>(0, kPhi) =
        dR_c_T * (C_T * skew(a) - skew(earth_terms_) * C_T * skew(w_ie_n_));
    const Eigen::Matrix<double, 2, kNavTangent> J = weight_.asDiagonal() * J3.bottomRows<2>();
    navAmbientJacobian<2>(J, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    const Eigen::Matrix<double, 3, kSensorDim> J3 =
        skew(v_b) * rightJacobianSO3(theta) * J_phi_ + dR_c_T * J_v_;
    Eigen::Map<Eigen::Matrix<double, 2, kSensorDim, Eigen::RowMajor>> J(jacobians[1]);
    J = weight_.asDiagonal() * J3.bottomRows<2>();
  }
  return true;
}

}  // namespace tandem::factors
