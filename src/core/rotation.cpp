#include "tandem/core/rotation.h"

#include "tandem/core/units.h"

namespace tandem {

Eigen::Vector3d quatLog(const Eigen::Quaterniond& q_in) {
  // Shortest rotation: q and -q are the same rotation.
  const Eigen::Quaterniond q = q_in.w() < 0.0 ? Eigen::Quaterniond(-q_in.coeffs()) : q_in;
  const Eigen::Vector3d imag = q.vec();
  const double imag_norm = imag.norm();
  if (imag_norm < 1e-9) {
    // theta = 2 atan(|imag| / w) ~ 2 |imag| / w (1 - |imag|^2 / (3 w^2)).
    const double w = q.w();
    return (2.0 / w) * (1.0 - imag_norm * imag_norm / (3.0 * w * w)) * imag;
  }
  const double theta = 2.0 * std::atan2(imag_norm, q.w());
  return (theta / imag_norm) * imag;
}

Eigen::Matrix3d rotExp(const Eigen::Vector3d& v) { return quatExp(v).toRotationMatrix(); }

Eigen::Vector3d rotLog(const Eigen::Matrix3d& R) { return quatLog(Eigen::Quaterniond(R)); }

Eigen::Matrix3d dcmFromEuler(const Eigen::Vector3d& rpy) {
  const double sr = std::sin(rpy.x()), cr = std::cos(rpy.x());
  const double sp = std::sin(rpy.y()), cp = std::cos(rpy.y());
  const double sy = std::sin(rpy.z()), cy = std::cos(rpy.z());
  Eigen::Matrix3d R;  // Titterton & Weston eq. 3.47 (transposed to body->nav)
  R << cp * cy, -cr * sy + sr * sp * cy, sr * sy + cr * sp * cy,  //
      cp * sy, cr * cy + sr * sp * sy, -sr * cy + cr * sp * sy,   //
      -sp, sr * cp, cr * cp;
  return R;
}

Eigen::Quaterniond quatFromEuler(const Eigen::Vector3d& rpy) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
  return q.normalized();
}

double wrapPi(double angle) {
  if (angle > -units::kPi && angle <= units::kPi) return angle;  // what the remainder below gives
  double a = std::remainder(angle, 2.0 * units::kPi);  // in [-pi, pi]
  if (a <= -units::kPi) a += 2.0 * units::kPi;
  return a;
}

Eigen::Vector3d eulerFromDcm(const Eigen::Matrix3d& R) {
  const double cos_pitch = std::hypot(R(2, 1), R(2, 2));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  double roll = 0.0;
  double yaw = 0.0;
  if (cos_pitch > 1e-10) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: with roll = 0, R(0,1) = -sin(yaw), R(1,1) = cos(yaw) at both +-90 deg.
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(wrapPi(roll), pitch, wrapPi(yaw));
}

Eigen::Vector3d eulerFromQuat(const Eigen::Quaterniond& q) {
  return eulerFromDcm(q.toRotationMatrix());
}

Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& v) {
  const double theta = v.norm();
  const Eigen::Matrix3d V = skew(v);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * V + V * V / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(theta)) / t2 * V +
         (theta - std::sin(theta)) / (t2 * theta) * V * V;
}

Eigen::Matrix3d rightJacobianInvSO3(const Eigen::Vector3d& v) {
  const double theta = v.norm();
  const Eigen::Matrix3d V = skew(v);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * V + V * V / 12.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + 0.5 * V +
         (1.0 / t2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta))) * V * V;
}

}  // namespace tandem

namespace tandem {

Eigen::Matrix3d eulerJacobianLeft(const Eigen::Quaterniond& q_n_b) { return eulerJacobianLeft(q_n_b, eulerFromQuat(q_n_b)); }

Eigen::Matrix3d eulerJacobianLeft(const Eigen::Quaterniond& q_n_b, const Eigen::Vector3d& rpy) {
  const double sr = std::sin(rpy.x()), cr = std::cos(rpy.x());
  const double sp = std::sin(rpy.y()), cp = std::cos(rpy.y());
  Eigen::Matrix3d W;
  W << 1.0, 0.0, -sp, 0.0, cr, sr * cp, 0.0, -sr, cr * cp;
  return W.inverse() * q_n_b.toRotationMatrix().transpose();
}

}  // namespace tandem
