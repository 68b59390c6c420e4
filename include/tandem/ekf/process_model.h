#pragma once
// Error dynamics dx' = F dx + G w of the 21-state error (error_state.h), their
// discretization over one IMU interval, and the block-sparse covariance
// propagation P <- Phi P Phi^T + Q.
//
// Continuous model (derived in docs/ekf.md, in the convention true = est (+) dx,
// C_true = (I + [phi x]) C_est; cf. Shin 2005 eqs. 3.36-3.45 with the opposite sign):
//   dr'  = F_rr dr + dv
//   dv'  = F_vr dr + F_vv dv - [f^n x] phi - C (dba + diag(f^b) dsa) - C w_a
//   phi' = F_pr dr + F_pv dv - [w_in^n x] phi - C (dbg + diag(w^b) dsg) - C w_g
//   dbg' = -dbg / tau + w_bg        (same for dba, dsg, dsa: first-order Gauss-Markov)
// Discretization (Groves 2013, Sect. 3.2.3-3.2.4, first order): Phi = I + F dt for the
// navigation rows, exp(-dt/tau) for the Gauss-Markov states; Q = G Qc G^T dt for
// the white noises and sigma^2 (1 - exp(-2 dt/tau)) for the Gauss-Markov states.
//
// Phi has the block form [Phi_nn Phi_ns; 0 Lambda] (nav 9, sensor 12, Lambda
// diagonal); propagateCovariance exploits it (~3x fewer flops than dense) and
// agrees with the dense product to round-off (tested).
#include <Eigen/Core>

#include "tandem/ekf/error_state.h"
#include "tandem/imu/imu_model.h"

namespace tandem::ekf {

struct Transition {
  Eigen::Matrix<double, kNavDim, kNavDim> phi_nn;
  Eigen::Matrix<double, kNavDim, kSensorDim> phi_ns;
  Eigen::Matrix<double, kSensorDim, 1> lambda;  // diagonal of the sensor block
  // Discrete noise: nav block (velocity and attitude 3x3 blocks) and sensor diagonal.
  Eigen::Matrix<double, kNavDim, kNavDim> q_nn;
  Eigen::Matrix<double, kSensorDim, 1> q_ss;
  // Set by discreteTransition when every coefficient its structure (docs/ekf.md eqs. E1-E4) leaves out
  // is an exact zero (they are products with literal zeros: exact for a finite velocity and dt), so that
  // propagateCovariance need not check them; whoever writes phi_nn or phi_ns by hand leaves it false.
  bool structure_exact = false;

  StateMatrix densePhi() const;
  // Checks, coefficient by coefficient, that Phi has discreteTransition's structure.
  bool hasStructure() const;
  StateMatrix denseQ() const;
};

// Phi and Q over an interval of length dt.
Transition discreteTransition(const NavState& nav, const Eigen::Vector3d& w_ib_b,
                              const Eigen::Vector3d& f_ib_b, double dt, const imu::ImuNoise& noise);
// The same into `out` (no copy of the returned matrices: the filter's step).
void discreteTransition(const NavState& nav, const Eigen::Vector3d& w_ib_b, const Eigen::Vector3d& f_ib_b,
                        double dt, const imu::ImuNoise& noise, Transition& out);

// P <- Phi P Phi^T + Q using the block structure; keeps P symmetric.
void propagateCovariance(const Transition& transition, StateMatrix& P);

// x <- Phi x (feed-forward mode propagates the error estimate itself).
StateVector propagateError(const Transition& transition, const StateVector& dx);

// The adjoint (Bryson-Frazier) recursions of the RTS pass, backwards over one step:
// lambda <- Phi^T lambda and Lambda <- Phi^T Lambda Phi, using the block structure
// (agree with the dense products to round-off, tested); Lambda kept symmetric.
StateVector backpropagateAdjoint(const Transition& transition, const StateVector& lambda);
void backpropagateInformation(const Transition& transition, StateMatrix& Lambda);

// The same recursions on a factor of the information (rts.h): Lambda = N diag(w) N^T with N
// kStateDim x r, held transposed (Nt = N^T, one row per factor column, kFactorRows rows: an even
// count, so that the products run on whole SIMD packets). Backwards over one step, N <- Phi^T N
// (Nt <- Nt Phi). Forwards, the product M = P N of the covariance after a step with the factor
// there: P' = Phi P Phi^T + Q and N = Phi^T N' give M' = Phi M + Q N' (Mt <- Mt Phi^T + Nt' Q),
// so P Lambda P = M diag(w) M^T needs neither P nor Lambda inside a segment. Both use the block
// structure and agree with the dense products to round-off (tested).
// The products skip the zero position-attitude block of Phi_nn and use that its position-velocity
// block is diagonal (hasPhiNnPositionStructure, true of every discreteTransition; tested).
inline constexpr int kFactorRows = kStateDim + 1;
using FactorRows = Eigen::Matrix<double, kFactorRows, kStateDim>;
using FactorNavRows = Eigen::Matrix<double, kFactorRows, kNavDim>;
bool hasPhiNnPositionStructure(const Transition& transition);
// out = X Phi_nn^T (the RTS recorder's product of a segment's transitions).
void timesPhiNnTranspose(const Transition& transition, const FactorNavRows& X, FactorNavRows& out);
// Nt = Nt_after Phi; Mt_after = Mt Phi^T + Nt_after Q (outputs distinct from the inputs).
void backpropagateFactor(const Transition& transition, const FactorRows& Nt_after, FactorRows& Nt);
void propagateCovarianceFactor(const Transition& transition, const FactorRows& Mt, const FactorRows& Nt_after,
                               FactorRows& Mt_after);

}  // namespace tandem::ekf
