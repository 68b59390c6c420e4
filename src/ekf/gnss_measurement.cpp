#include "tandem/ekf/gnss_measurement.h"

#include <algorithm>
#include <cmath>

#include "tandem/core/antenna_model.h"
#include "tandem/core/rotation.h"
#include "tandem/geodesy/antenna.h"
#include "tandem/geodesy/earth.h"

namespace tandem::ekf {

namespace {

// The calibration terms of gnssMeasurement (its header comment): the shifted antenna when the
// model's nominal delta is not zero, and the Hc columns.
void addCalibration(const NavState& nav, const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& p_b_a_b,
                    const GnssEpoch& epoch, bool with_velocity, const GnssCalibrationTerms& cal, Measurement& m) {
  const CalibrationLayout& layout = cal.layout;
  const Eigen::Matrix3d C = nav.q_n_b.toRotationMatrix();
  const antenna::PositionOffsetJacobians J =
      antenna::positionOffsetJacobians(C, nav.v_eb_n, w_ib_b, p_b_a_b, cal.delta);
  if (cal.delta != 0.0) {
    const Eigen::Vector3d o = antenna::positionOffsetN(C, nav.v_eb_n, w_ib_b, p_b_a_b, cal.delta);
    m.z.head<3>() = geodesy::nedFromLlhDelta(geodesy::llhPlusNed(nav.p_llh, o), epoch.p_llh);
    m.H.block<3, 3>(0, kVel) = J.J_v;
    m.H.block<3, 3>(0, kAtt) = J.J_phi;
    if (with_velocity) m.z.tail<3>() += cal.delta * cal.a_n;
  }
  m.Hc.setZero(m.z.size(), layout.dim);
  if (layout.time_offset >= 0) {
    m.Hc.block<3, 1>(0, layout.time_offset) = J.J_delta;
    if (with_velocity) m.Hc.block<3, 1>(3, layout.time_offset) = -cal.a_n;
  }
  if (layout.lever_arm >= 0) {
    m.Hc.block<3, 3>(0, layout.lever_arm) = J.J_l;
    if (with_velocity) {
      m.Hc.block<3, 3>(3, layout.lever_arm) =
          antenna::antennaVelocityJacobianLever(C, w_ib_b, geodesy::earthRateNed(nav.p_llh.x()));
    }
  }
}

}  // namespace

Measurement gnssMeasurement(const NavState& nav, const Eigen::Vector3d& w_ib_b,
                            const Eigen::Vector3d& p_b_a_b, const GnssEpoch& epoch, bool use_velocity,
                            double std_scale, const Eigen::Vector3d& w_var, const GnssCalibrationTerms* cal) {
  const bool with_velocity = use_velocity && epoch.has_velocity;
  const int dim = with_velocity ? 6 : 3;
  Measurement m;
  m.z.setZero(dim);
  m.H.setZero(dim, kStateDim);
  m.R.setZero(dim, dim);
  const Eigen::Matrix3d C = nav.q_n_b.toRotationMatrix();
  const Eigen::Vector3d lever_n = antenna::leverArmN(C, p_b_a_b);

  const Eigen::Vector3d p_a = geodesy::antennaPositionLlh(nav.p_llh, C, p_b_a_b);
  m.z.head<3>() = geodesy::nedFromLlhDelta(p_a, epoch.p_llh);
  m.H.block<3, 3>(0, kPos).setIdentity();
  m.H.block<3, 3>(0, kAtt) = -skew(lever_n);
  m.R.topLeftCorner<3, 3>() = (std_scale * epoch.pos_std_n).cwiseAbs2().asDiagonal();

  if (with_velocity) {
    const Eigen::Vector3d w_ie_n = geodesy::earthRateNed(nav.p_llh.x());
    const Eigen::Vector3d rot_n = C * w_ib_b.cross(p_b_a_b);
    m.z.tail<3>() = epoch.v_n - antenna::antennaVelocityN(C, nav.v_eb_n, w_ib_b, w_ie_n, p_b_a_b);
    m.H.block<3, 3>(3, kVel).setIdentity();
    m.H.block<3, 3>(3, kAtt) = -skew(rot_n) + skew(w_ie_n) * skew(lever_n);
    m.H.block<3, 3>(3, kBg) = C * skew(p_b_a_b);
    m.H.block<3, 3>(3, kSg) = C * skew(p_b_a_b) * w_ib_b.asDiagonal();
    m.R.bottomRightCorner<3, 3>() = antenna::antennaVelocityCovarianceN(std_scale * epoch.vel_std_n, C, p_b_a_b, w_var);
  }
  if (cal != nullptr) addCalibration(nav, w_ib_b, p_b_a_b, epoch, with_velocity, *cal, m);
  return m;
}

Measurement nonHolonomicMeasurement(const NavState& nav, const Eigen::Vector2d& std,
                                    const Eigen::Vector3d& p_b_c_b, const Eigen::Vector3d& w_ib_b,
                                    const Eigen::Vector3d& w_var, const Eigen::Matrix3d& R_v_b) {
  Measurement m;
  m.z.setZero(2);
  m.H.setZero(2, kStateDim);
  m.R.setZero(2, 2);
  const Eigen::Matrix3d R_b_n = nav.q_n_b.toRotationMatrix().transpose();
  const Eigen::Matrix3d R_v_n = R_v_b * R_b_n;
  const Eigen::Vector3d v_c = R_v_b * (R_b_n * nav.v_eb_n + w_ib_b.cross(p_b_c_b));
  const Eigen::Matrix3d L = R_v_b * skew(p_b_c_b);
  m.z = -v_c.tail<2>();
  m.H.block<2, 3>(0, kVel) = R_v_n.bottomRows<2>();
  m.H.block<2, 3>(0, kAtt) = (R_v_n * skew(nav.v_eb_n)).bottomRows<2>();
  m.H.block<2, 3>(0, kBg) = L.bottomRows<2>();
  m.H.block<2, 3>(0, kSg) = (L * w_ib_b.asDiagonal()).bottomRows<2>();
  m.R = Eigen::Matrix2d(std.cwiseAbs2().asDiagonal()) +
        (L * w_var.asDiagonal() * L.transpose()).bottomRightCorner<2, 2>();
  return m;
}

Eigen::Matrix<double, 2, 3> nonHolonomicMountingJacobian(const NavState& nav, const Eigen::Vector3d& p_b_c_b,
                                                         const Eigen::Vector3d& w_ib_b, const Eigen::Matrix3d& R_v_b) {
  const Eigen::Vector3d v_c = nav.q_n_b.toRotationMatrix().transpose() * nav.v_eb_n + w_ib_b.cross(p_b_c_b);
  return (R_v_b * skew(v_c)).bottomRows<2>();
}

Measurement zeroVelocityMeasurement(const NavState& nav, double std) {
  Measurement m;
  m.z = -nav.v_eb_n;
  m.H.setZero(3, kStateDim);
  m.H.block<3, 3>(0, kVel).setIdentity();
  m.R.setZero(3, 3);
  m.R.diagonal().setConstant(std * std);
  return m;
}

Measurement zeroRateMeasurement(const NavState& nav, const Eigen::Vector3d& w_ib_b, double std) {
  Measurement m;
  const Eigen::Matrix3d R_b_n = nav.q_n_b.toRotationMatrix().transpose();
  const Eigen::Vector3d w_ie_n = geodesy::earthRateNed(nav.p_llh.x());
  m.z = w_ib_b - R_b_n * w_ie_n;
  m.H.setZero(3, kStateDim);
  m.H.block<3, 3>(0, kAtt) = R_b_n * skew(w_ie_n);
  m.H.block<3, 3>(0, kBg).setIdentity();
  m.H.block<3, 3>(0, kSg) = w_ib_b.asDiagonal();
  m.R.setZero(3, 3);
  m.R.diagonal().setConstant(std * std);
  return m;
}

Measurement staticMeasurement(const NavState& nav, const Eigen::Vector3d& w_ib_b, double zupt_std,
                              double zaru_std) {
  const Measurement zv = zeroVelocityMeasurement(nav, zupt_std);
  const Measurement zr = zeroRateMeasurement(nav, w_ib_b, zaru_std);
  Measurement m;
  m.z.resize(6);
  m.z << zv.z, zr.z;
  m.H.setZero(6, kStateDim);
  m.H.topRows<3>() = zv.H;
  m.H.bottomRows<3>() = zr.H;
  m.R.setZero(6, 6);
  m.R.topLeftCorner<3, 3>() = zv.R;
  m.R.bottomRightCorner<3, 3>() = zr.R;
  return m;
}

}  // namespace tandem::ekf
