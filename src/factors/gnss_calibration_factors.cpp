#include "tandem/factors/gnss_calibration_factors.h"

#include "tandem/core/antenna_model.h"
#include "tandem/core/assert.h"
#include "tandem/core/rotation.h"
#include "tandem/factors/gnss_factors.h"
#include "tandem/factors/imu_factor.h"
#include "tandem/geodesy/earth.h"

namespace tandem::factors {

GnssPositionCalibFactor::GnssPositionCalibFactor(const Eigen::Vector3d& p_gnss_llh,
                                                 const Eigen::Vector3d& std_n,
                                                 const Eigen::Vector3d& w_raw_b, double tau0)
    : p_gnss_(p_gnss_llh), weight_(std_n.cwiseInverse()), w_raw_(w_raw_b), tau0_(tau0) {}

bool GnssPositionCalibFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const Eigen::Vector3d> lever(parameters[1]);
  const double delta = parameters[2][0] - tau0_;
  const Eigen::Matrix3d C = nav.q_n_b.toRotationMatrix();
  const Eigen::Vector3d offset = antenna::positionOffsetN(C, nav.v_eb_n, w_raw_, lever, delta);
  const Eigen::Vector3d p_a = geodesy::llhPlusNed(nav.p_llh, offset);
  Eigen::Map<Eigen::Vector3d>{residuals} =
      weight_.cwiseProduct(geodesy::nedFromLlhDelta(p_gnss_, p_a));
  if (jacobians == nullptr) return true;
  const Eigen::Matrix3d WD = weight_.cwiseProduct(
      geodesy::llhPerNed(nav.p_llh).cwiseQuotient(geodesy::llhPerNed(p_gnss_))).asDiagonal();
  const antenna::PositionOffsetJacobians J_o =
      antenna::positionOffsetJacobians(C, nav.v_eb_n, w_raw_, lever, delta);
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, kNavTangent> J;
    J.block<3, 3>(0, kDr) = WD;
    J.block<3, 3>(0, kDv) = WD * J_o.J_v;
    J.block<3, 3>(0, kPhi) = WD * J_o.J_phi;
    navAmbientJacobian<3>(J, parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jacobians[1]} = WD * J_o.J_l;
  }
  if (jacobians[2] != nullptr) Eigen::Map<Eigen::Vector3d>{jacobians[2]} = WD * J_o.J_delta;
  return true;
}

GnssVelocityCalibFactor::GnssVelocityCalibFactor(
    const Eigen::Vector3d& v_gnss_n, const Eigen::Vector3d& std_n, const Eigen::Vector3d& w_raw_b,
    const Eigen::Vector3d& w_var, const Eigen::Vector3d& p_b_a_b0, const Eigen::Quaterniond& q_n_b,
    const Eigen::Vector3d& a_n, double tau0)
    : v_gnss_(v_gnss_n), w_raw_(w_raw_b), a_n_(a_n), tau0_(tau0) {
  sqrt_info_ =
      sqrtInformation<3>(antenna::antennaVelocityCovarianceN(std_n, q_n_b.toRotationMatrix(), p_b_a_b0, w_var));
}

bool GnssVelocityCalibFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const NavState nav = navFromBlock(parameters[0]);
  const Eigen::Map<const preint::SensorVector> s(parameters[1]);
  const Eigen::Map<const Eigen::Vector3d> lever(parameters[2]);
  const double delta = parameters[3][0] - tau0_;
  const preint::CompensatedRate rate = preint::compensateRate(w_raw_, s);
  const Eigen::Vector3d& w = rate.w;
  const Eigen::Matrix3d C = nav.q_n_b.toRotationMatrix();
  const Eigen::Vector3d w_ie = geodesy::earthRateNed(nav.p_llh.x());
  const Eigen::Vector3d v_a =
      antenna::antennaVelocityN(C, nav.v_eb_n, w, w_ie, lever, a_n_, delta);
  Eigen::Map<Eigen::Vector3d>{residuals} = sqrt_info_ * (v_a - v_gnss_);
  if (jacobians == nullptr) return true;
  antennaVelocityJacobians(sqrt_info_, C, rate, w_ie, lever, parameters[0], jacobians[0], jacobians[1]);
  if (jacobians[2] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jacobians[2]} =
        sqrt_info_ * antenna::antennaVelocityJacobianLever(C, w, w_ie);
  }
  if (jacobians[3] != nullptr) Eigen::Map<Eigen::Vector3d>{jacobians[3]} = -(sqrt_info_ * a_n_);
  return true;
}

EuclideanPrior::EuclideanPrior(const Eigen::VectorXd& mean, const Eigen::VectorXd& std)
    : mean_(mean), weight_(std.cwiseInverse()) {
  TANDEM_ASSERT(mean.size() == std.size() && mean.size() > 0 && (std.array() > 0.0).all(),
                "EuclideanPrior: mean and positive std of one size");
  set_num_residuals(static_cast<int>(mean.size()));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(mean.size()));
}

bool EuclideanPrior::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const auto n = mean_.size();
  const Eigen::Map<const Eigen::VectorXd> x(parameters[0], n);
  Eigen::Map<Eigen::VectorXd>{residuals, n} = weight_.cwiseProduct(x - mean_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(
        jacobians[0], n, n);
    J = weight_.asDiagonal();
  }
  return true;
}

}  // namespace tandem::factors
