#include "tandem/factors/gnss_factors.h"

#include "tandem/core/antenna_model.h"
#include "tandem/core/rotation.h"
#include "tandem/factors/imu_factor.h"
#include "tandem/geodesy/antenna.h"
#include "tandem/geodesy/earth.h"

namespace tandem::factors {

GnssPositionFactor::GnssPositionFactor(const Eigen::Vector3d& p_gnss_llh,
                                       const Eigen::Vector3d& std_n, const Eigen::Vector3d& p_b_a_b)
    : p_gnss_(p_gnss_llh), weight_(std_n.cwiseInverse()), lever_(p_b_a_b) {}

bool GnssPositionFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Matrix3d C = nav.q_n_b.toRotationMatrix();
  const Eigen::Vector3d lever_n = antenna::leverArmN(C, lever_);
  const Eigen::Vector3d p_a = geodesy::antennaPositionLlh(nav.p_llh, C, lever_);
  Eigen::Map<Eigen::Vector3d>{residuals} =
      weight_.cwiseProduct(geodesy::nedFromLlhDelta(p_gnss_, p_a));
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  const Eigen::Vector3d D = weight_.cwiseProduct(
      geodesy::llhPerNed(nav.p_llh).cwiseQuotient(geodesy::llhPerNed(p_gnss_)));
  Eigen::Matrix<double, 3, kNavTangent> J = Eigen::Matrix<double, 3, kNavTangent>::Zero();
  J.block<3, 3>(0, kDr) = D.asDiagonal();
  J.block<3, 3>(0, kPhi) = -(D.asDiagonal() * skew(lever_n));
  navAmbientJacobian<3>(J, parameters[0], jacobians[0]);
  return true;
}

GnssVelocityFactor::GnssVelocityFactor(const Eigen::Vector3d& v_gnss_n,
                                       const Eigen::Vector3d& std_n, const Eigen::Vector3d& w_raw_b,
                                       const Eigen::Vector3d& w_var, const Eigen::Vector3d& p_b_a_b,
                                       const Eigen::Quaterniond& q_n_b)
    : v_gnss_(v_gnss_n), w_raw_(w_raw_b), lever_(p_b_a_b) {
  sqrt_info_ = sqrtInformation<3>(antenna::antennaVelocityCovarianceN(std_n, q_n_b.toRotationMatrix(), p_b_a_b, w_var));
}

bool GnssVelocityFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> s(parameters[1]);
  const preint::CompensatedRate rate = preint::compensateRate(w_raw_, s);
  const Eigen::Vector3d& w = rate.w;
  const Eigen::Matrix3d C = nav.q_n_b.toRotationMatrix();
  const Eigen::Vector3d w_ie = geodesy::earthRateNed(nav.p_llh.x());
  const Eigen::Vector3d v_a = antenna::antennaVelocityN(C, nav.v_eb_n, w, w_ie, lever_);
  Eigen::Map<Eigen::Vector3d>{residuals} = sqrt_info_ * (v_a - v_gnss_);
  if (jacobians == nullptr) return true;
  antennaVelocityJacobians(sqrt_info_, C, rate, w_ie, lever_, parameters[0], jacobians[0], jacobians[1]);
  return true;
}

void antennaVelocityJacobians(const Eigen::Matrix3d& sqrt_info, const Eigen::Matrix3d& C,
                              const preint::CompensatedRate& rate, const Eigen::Vector3d& w_ie_n,
                              const Eigen::Vector3d& p_b_a_b, const double* nav_block, double* J_nav,
                              double* J_sensors) {
  if (J_nav != nullptr) {
    const Eigen::Vector3d rot_n = C * rate.w.cross(p_b_a_b);
    const Eigen::Vector3d lever_n = antenna::leverArmN(C, p_b_a_b);
    Eigen::Matrix<double, 3, kNavTangent> J = Eigen::Matrix<double, 3, kNavTangent>::Zero();
    J.block<3, 3>(0, kDv) = sqrt_info;
    J.block<3, 3>(0, kPhi) = sqrt_info * (-skew(rot_n) + skew(w_ie_n) * skew(lever_n));
    navAmbientJacobian<3>(J, nav_block, J_nav);
  }
  if (J_sensors != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, kSensorDim, Eigen::RowMajor>> J(J_sensors);
    J.setZero();
    const Eigen::Matrix3d UCL = sqrt_info * C * skew(p_b_a_b);
    J.block<3, 3>(0, preint::kGyroBias) = UCL * rate.inv_scale.asDiagonal();
    J.block<3, 3>(0, preint::kGyroScale) = UCL * rate.w.cwiseProduct(rate.inv_scale).asDiagonal();
  }
}

}  // namespace tandem::factors
