#include "tandem/factors/interval_motion.h"

#include "tandem/core/rotation.h"

namespace tandem::factors {

IntervalMotion::IntervalMotion(const preint::Preintegration& partial, const Eigen::Vector3d& g_n,
                               const Eigen::Vector3d& w_ie_n)
    : g_n_(g_n), w_ie_n_(w_ie_n) {
  setIncrements(partial);
}

void IntervalMotion::setIncrements(const preint::Preintegration& partial) {
  tau_ = partial.duration();
  dq_ = partial.deltaR();
  dv_ = partial.deltaV();
  J_v_ = partial.sensorJacobian().middleRows<3>(preint::kV);
  J_phi_ = partial.sensorJacobian().middleRows<3>(preint::kR);
  linearization_ = partial.linearization();
  earth_terms_ = tau_ * dv_ - partial.deltaVTau() - 2.0 * partial.deltaP();
}

IntervalMotion::At IntervalMotion::evaluate(const NavState& nav, const preint::SensorVector& sensors) const {
  At at;
  const preint::SensorVector ds = sensors - linearization_;
  at.theta = J_phi_ * ds;
  at.dR_c_T = (dq_ * quatExp(at.theta)).toRotationMatrix().transpose();
  const Eigen::Vector3d dv_c = dv_ + J_v_ * ds;
  at.C_T = nav.q_n_b.toRotationMatrix().transpose();
  at.a = nav.v_eb_n + tau_ * g_n_ - tau_ * w_ie_n_.cross(nav.v_eb_n);
  const Eigen::Vector3d w_b = at.C_T * w_ie_n_;
  at.v_b = at.dR_c_T * (at.C_T * at.a + dv_c + w_b.cross(earth_terms_));
  return at;
}

void IntervalMotion::velocityJacobians(const At& at, NavJacobian* J_nav, SensorJacobian* J_s) const {
  if (J_nav != nullptr) {
    J_nav->setZero();
    J_nav->block<3, 3>(0, kDv) = at.dR_c_T * at.C_T * (Eigen::Matrix3d::Identity() - tau_ * skew(w_ie_n_));
    J_nav->block<3, 3>(0, kPhi) = at.dR_c_T * (at.C_T * skew(at.a) - skew(earth_terms_) * at.C_T * skew(w_ie_n_));
  }
  if (J_s != nullptr) *J_s = skew(at.v_b) * rightJacobianSO3(at.theta) * J_phi_ + at.dR_c_T * J_v_;
}

Eigen::Vector3d IntervalMotion::earthRateInBody(const At& at, NavJacobian* J_nav, SensorJacobian* J_s) const {
  const Eigen::Vector3d w_b = at.dR_c_T * (at.C_T * w_ie_n_);
  if (J_nav != nullptr) {
    J_nav->setZero();
    J_nav->block<3, 3>(0, kPhi) = at.dR_c_T * at.C_T * skew(w_ie_n_);
  }
  if (J_s != nullptr) *J_s = skew(w_b) * rightJacobianSO3(at.theta) * J_phi_;
  return w_b;
}

}  // namespace tandem::factors
