#pragma once
// The Ceres parameter blocks of one node and how their Jacobians are written.
//
// Navigation block, 10 doubles (ambient):
//   [0,3)  lat [rad], lon [rad], h [m]               (WGS-84, ellipsoidal)
//   [3,6)  v_eb_n  NED [m/s]
//   [6,10) q_n_b   Hamilton, Eigen storage order (x, y, z, w)
// Its tangent space (9) is the filter's navigation error, in the filter's
// order (ins/error_state.h kPos, kVel, kAtt):
//   [dr_n NED m (geodesy::llhPlusNed), dv_n NED m/s, phi_n (q (+) phi = Exp(phi) q)]
// Sensor block, 12 doubles, Euclidean: [b_g, b_a, s_g, s_a] (preint/sensor_model.h),
// the filter's error-state tail.
//
// The cost functions compute their Jacobians in the tangent space (J_tan) and
// hand Ceres the ambient Jacobian J_amb = J_tan * MinusJacobian(x). Because
// MinusJacobian(x) * PlusJacobian(x) = I (NavStateManifold, tested), Ceres'
// J_amb * PlusJacobian(x) is exactly J_tan, and any other factor on the same
// block (autodiff or analytic) composes correctly through the true manifold.
#include <Eigen/Core>

#include "tandem/core/nav_state.h"
#include "tandem/ins/error_state.h"
#include "tandem/preint/sensor_model.h"

namespace tandem::factors {

inline constexpr int kNavAmbient = 10;
inline constexpr int kNavTangent = 9;
inline constexpr int kLlh = 0;  // ambient offsets
inline constexpr int kVelocity = 3;
inline constexpr int kQuat = 6;
// The tangent is the head of the shared error state (ins/error_state.h), the sensor block its tail.
inline constexpr int kDr = ins::kPos;  // tangent offsets
inline constexpr int kDv = ins::kVel;
inline constexpr int kPhi = ins::kAtt;
inline constexpr int kSensorDim = ins::kSensorDim;
static_assert(kNavTangent == ins::kNavDim);

using NavTangent = Eigen::Matrix<double, kNavTangent, 1>;

void navToBlock(const NavState& nav, double* block);
NavState navFromBlock(const double* block, Timestamp t = Timestamp());

// Writes the row-major ambient Jacobian (rows x 10) for a tangent one (rows x 9).
template <int Rows>
void navAmbientJacobian(const Eigen::Matrix<double, Rows, kNavTangent>& J_tan, const double* x,
                        double* out);

// MinusJacobian of the navigation manifold at x (9 x 10, row-major in Ceres'
// sense): blockdiag(diag(1 / llhPerNed), I, 2 [w I + [v x], -v]).
Eigen::Matrix<double, kNavTangent, kNavAmbient> navMinusJacobian(const double* x);

}  // namespace tandem::factors

namespace tandem::factors {

template <int Rows>
void navAmbientJacobian(const Eigen::Matrix<double, Rows, kNavTangent>& J_tan, const double* x,
                        double* out) {
  Eigen::Map<Eigen::Matrix<double, Rows, kNavAmbient, Eigen::RowMajor>> J(out);
  J.noalias() = J_tan * navMinusJacobian(x);
}

}  // namespace tandem::factors
