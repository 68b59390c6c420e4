#pragma once
// THE attitude perturbation convention of Tandem (used by the EKF feedback, the
// Ceres manifold and every Jacobian test). Left (navigation-frame) error:
//
//   q_true = q_est (+) phi := Exp(phi) * q_est,        phi expressed in n,
//   phi    = q_a (-) q_b   := Log(q_a * q_b^-1).
//
// Equivalently C_b^n_est = (I - [phi x]) C_b^n_true to first order: phi is the
// "phi-angle" attitude error of Shin (2005, eq. 3.26) with the sign chosen so
// that the error is ADDED to the estimate. Position errors are NED metres and
// velocity errors NED m/s, both true - estimate (see ins::applyCorrection in tandem/ins/error_state.h).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tandem/core/rotation.h"

namespace tandem {

template <typename T>
Eigen::Quaternion<T> attitudePlus(const Eigen::Quaternion<T>& q_n_b,
                                  const Eigen::Matrix<T, 3, 1>& phi_n) {
  return (quatExp(phi_n) * q_n_b).normalized();
}

inline Eigen::Vector3d attitudeMinus(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  return quatLog(q_a * q_b.conjugate());
}

}  // namespace tandem
