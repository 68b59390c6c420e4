#pragma once
// Rotation helpers: Hamilton quaternions (Eigen storage x, y, z, w), direction
// cosine matrices, rotation vectors (exp/log) and ZYX Euler angles.
//
// Naming: q_a_b / R_a_b rotates a vector from frame b into frame a:
//   v_a = R_a_b * v_b,   q_a_c = q_a_b * q_b_c.
// Euler angles are the aerospace ZYX sequence: R_n_b = Rz(yaw) * Ry(pitch) * Rx(roll)
// (Titterton & Weston 2004, eq. 3.47; Groves 2013, eq. 2.22).
// Templates exist only where Ceres autodiff needs them (skew, exp).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace tandem {

template <typename T>
Eigen::Matrix<T, 3, 3> skew(const Eigen::Matrix<T, 3, 1>& v) {
  Eigen::Matrix<T, 3, 3> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

// Rotation vector -> unit quaternion, q = [cos(|v|/2), sin(|v|/2) v/|v|]
// (Groves 2013, eq. 2.40). Series below 1e-6 rad keeps full precision at v -> 0.
template <typename T>
Eigen::Quaternion<T> quatExp(const Eigen::Matrix<T, 3, 1>& v) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = v.squaredNorm();
  T real;
  T imag_factor;
  if (theta_sq < T(1e-12)) {
    real = T(1) - theta_sq / T(8);
    imag_factor = T(0.5) - theta_sq / T(48);
  } else {
    const T theta = sqrt(theta_sq);
    real = cos(theta / T(2));
    imag_factor = sin(theta / T(2)) / theta;
  }
  return Eigen::Quaternion<T>(real, imag_factor * v.x(), imag_factor * v.y(), imag_factor * v.z());
}

// Unit quaternion -> rotation vector with |v| in [0, pi] (the sign of q is
// chosen so that the shortest rotation is returned). Exact at theta ~ pi.
Eigen::Vector3d quatLog(const Eigen::Quaterniond& q);

// Rotation vector -> DCM (Rodrigues), and back.
Eigen::Matrix3d rotExp(const Eigen::Vector3d& v);
Eigen::Vector3d rotLog(const Eigen::Matrix3d& R);

// ZYX Euler angles [roll, pitch, yaw] (rad) -> R_n_b.
Eigen::Matrix3d dcmFromEuler(const Eigen::Vector3d& rpy);
Eigen::Quaterniond quatFromEuler(const Eigen::Vector3d& rpy);

// R_n_b -> [roll, pitch, yaw]: roll and yaw by atan2 over the full circle,
// yaw in (-pi, pi], pitch in [-pi/2, pi/2]. At |pitch| = 90 deg only yaw -/+ roll
// is observable: roll is set to 0 and the whole rotation is put into yaw.
Eigen::Vector3d eulerFromDcm(const Eigen::Matrix3d& R_n_b);
Eigen::Vector3d eulerFromQuat(const Eigen::Quaterniond& q_n_b);

// Wraps an angle to (-pi, pi].
double wrapPi(double angle);

// Right Jacobian of SO(3), Jr(v), with Exp(v + d) ~= Exp(v) Exp(Jr(v) d)
// (Forster et al. 2017, eq. 8), and its inverse.
Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& v);
Eigen::Matrix3d rightJacobianInvSO3(const Eigen::Vector3d& v);

}  // namespace tandem

namespace tandem {

// d[roll, pitch, yaw] / d phi for the left (n-frame) perturbation
// q = Exp(phi) q_n_b of perturbation.h: J = W^-1 R_b_n, with W the ZYX Euler-rate
// matrix, w_b = W(roll, pitch) d[roll, pitch, yaw]/dt (Titterton & Weston eq. 3.52).
// Singular at |pitch| = 90 deg.
Eigen::Matrix3d eulerJacobianLeft(const Eigen::Quaterniond& q_n_b);
// The same with rpy = eulerFromQuat(q_n_b) already at hand (the same result).
Eigen::Matrix3d eulerJacobianLeft(const Eigen::Quaterniond& q_n_b, const Eigen::Vector3d& rpy);

}  // namespace tandem
