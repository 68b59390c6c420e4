// Linearization of the chain (block-tridiagonal Gauss-Newton information),
// marginalization of the oldest node (Schur complement into a LinearPrior) and
// the marginal covariances from the information.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <initializer_list>

#include "tandem/core/assert.h"
#include "tandem/smoother/chain_graph.h"

namespace tandem::smoother {
namespace {

using factors::kNavAmbient;
using factors::kNavTangent;
using factors::kNodeDim;
using factors::kSensorDim;
using factors::NodeMatrix;
using factors::NodeVector;
// Residuals of one factor (<= 21) and its Jacobian blocks, without heap allocation.
using FactorResidual = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kNodeDim, 1>;
using AmbientJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kNodeDim, kSensorDim>;
using TangentJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kNodeDim, kSensorDim>;

struct BlockRef {
  std::size_t node;  // relative to the information's first node
  double* x;
  bool nav;  // navigation block (manifold), else sensors
  bool fixed = false;  // a block outside the chain (calibration): evaluated, not linearized
};

// Adds one factor's J^T J and J^T r (robust weight sqrt(rho') applied) to `info`.
void accumulate(const ceres::CostFunction& cost, const ceres::LossFunction* loss,
                std::initializer_list<BlockRef> list, const factors::NavStateManifold& manifold,
                ChainInformation& info) {
  constexpr int kMaxBlocks = 4;
  const int m = cost.num_residuals();
  const int nb = static_cast<int>(list.size());
  const BlockRef* blocks = list.begin();
  FactorResidual r(m);
  AmbientJacobian ambient[kMaxBlocks];
  double* jac[kMaxBlocks];
  const double* params[kMaxBlocks];
  for (int b = 0; b < nb; ++b) {
    params[b] = blocks[b].x;
    jac[b] = nullptr;
    if (blocks[b].fixed) continue;
    ambient[b].resize(m, blocks[b].nav ? kNavAmbient : kSensorDim);
    jac[b] = ambient[b].data();
  }
  TANDEM_ASSERT(cost.Evaluate(params, r.data(), jac), "ChainGraph: factor evaluation failed");
  double w = 1.0;
  if (loss != nullptr) {
    double rho[3];
    loss->Evaluate(r.squaredNorm(), rho);
    w = std::sqrt(std::max(rho[1], 0.0));
  }
  r *= w;
  TangentJacobian J[kMaxBlocks];
  for (int b = 0; b < nb; ++b) {
    if (blocks[b].fixed) continue;
    if (blocks[b].nav) {
      Eigen::Matrix<double, Eigen::Dynamic, kNavTangent, Eigen::RowMajor, kNodeDim, kNavTangent>
          tangent(m, kNavTangent);
      manifold.RightMultiplyByPlusJacobian(blocks[b].x, m, ambient[b].data(), tangent.data());
      J[b] = w * tangent;
    } else {
      J[b] = w * ambient[b];
    }
  }
  for (int a = 0; a < nb; ++a) {
    if (blocks[a].fixed) continue;
    const int oa = blocks[a].nav ? 0 : kNavTangent;
    const std::size_t na = blocks[a].node;
    info.gradient[na].segment(oa, J[a].cols()).noalias() += J[a].transpose() * r;
    for (int b = 0; b < nb; ++b) {
      if (blocks[b].fixed) continue;
      const int ob = blocks[b].nav ? 0 : kNavTangent;
      const std::size_t nbk = blocks[b].node;
      if (na == nbk) {
        info.diagonal[na].block(oa, ob, J[a].cols(), J[b].cols()).noalias() +=
            J[a].transpose().lazyProduct(J[b]);
      } else if (nbk == na + 1) {
        info.upper[na].block(oa, ob, J[a].cols(), J[b].cols()).noalias() +=
            J[a].transpose().lazyProduct(J[b]);
      }  // (na = nb + 1 is the transpose of the upper block)
    }
  }
}

void resize(ChainInformation& info, std::size_t n) {
  info.diagonal.assign(n, NodeMatrix::Zero());
  info.upper.assign(n > 0 ? n - 1 : 0, NodeMatrix::Zero());
  info.gradient.assign(n, NodeVector::Zero());
}

// Inverse of a symmetric block; pseudo-inverse when it is not positive definite.
NodeMatrix inverseOf(const NodeMatrix& A, bool* ok) {
  const NodeMatrix S = 0.5 * (A + A.transpose());
  const Eigen::LLT<NodeMatrix> llt(S);
  if (llt.info() == Eigen::Success) return llt.solve(NodeMatrix::Identity());
  if (ok != nullptr) *ok = false;
  const Eigen::SelfAdjointEigenSolver<NodeMatrix> eig(S);
  const double floor = std::max(eig.eigenvalues().maxCoeff(), 0.0) * 1e-12;
  NodeVector inv = NodeVector::Zero();
  for (int k = 0; k < kNodeDim; ++k)
    inv[k] = eig.eigenvalues()[k] > floor ? 1.0 / eig.eigenvalues()[k] : 0.0;
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

ChainInformation ChainGraph::linearize() const {
  ChainInformation info;
  resize(info, nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    ChainNode& n = const_cast<ChainNode&>(nodes_[k]);  // the blocks are only read
    if (n.prior)
      accumulate(evaluatorOf(n.prior_id), nullptr, {{k, n.nav.data(), true}, {k, n.sensors.data(), false}},
                 nav_manifold_, info);
    const auto gnssLoss = [&](const GnssFactorState& g) { return lossOf(g); };
    // With the mounting estimated the NHC information is conditional on it, like the GNSS's below.
    double* mu = const_cast<double*>(mounting_.data());
    const auto nhc = [&](ceres::ResidualBlockId id) {
      if (mountingEstimated()) {
        accumulate(evaluatorOf(id), nullptr, {{k, n.nav.data(), true}, {k, n.sensors.data(), false}, {k, mu, false, true}},
                   nav_manifold_, info);
      } else {
        accumulate(evaluatorOf(id), nullptr, {{k, n.nav.data(), true}, {k, n.sensors.data(), false}}, nav_manifold_, info);
      }
    };
    if (n.nhc) nhc(n.nhc_id);
    for (const NhcInstant& c : n.nhc_between) nhc(c.id);
    if (n.zupt)
      accumulate(evaluatorOf(n.zupt_id), nullptr, {{k, n.nav.data(), true}, {k, n.sensors.data(), false}}, nav_manifold_,
                 info);
    for (const ZuptInstant& c : n.zupt_between) {
      accumulate(evaluatorOf(c.id), nullptr, {{k, n.nav.data(), true}, {k, n.sensors.data(), false}},
                 nav_manifold_, info);
    }
    // With calibration the information is conditional on it (its blocks are evaluated, not linearized).
    double* lever = const_cast<double*>(lever_.data());
    double* offset = const_cast<double*>(time_offset_.data());
    const bool cal = calibrating();
    if (n.gnss_position.active && cal) {
      accumulate(evaluatorOf(n.gnss_position.id), gnssLoss(n.gnss_position),
                 {{k, n.nav.data(), true}, {k, lever, false, true}, {k, offset, false, true}},
                 nav_manifold_, info);
    } else if (n.gnss_position.active) {
      accumulate(evaluatorOf(n.gnss_position.id), gnssLoss(n.gnss_position), {{k, n.nav.data(), true}},
                 nav_manifold_, info);
    }
    if (n.gnss_velocity.active && cal) {
      accumulate(evaluatorOf(n.gnss_velocity.id), gnssLoss(n.gnss_velocity),
                 {{k, n.nav.data(), true},
                  {k, n.sensors.data(), false},
                  {k, lever, false, true},
                  {k, offset, false, true}},
                 nav_manifold_, info);
    } else if (n.gnss_velocity.active) {
      accumulate(evaluatorOf(n.gnss_velocity.id), gnssLoss(n.gnss_velocity),
                 {{k, n.nav.data(), true}, {k, n.sensors.data(), false}}, nav_manifold_, info);
    }
    if (n.imu && k + 1 < nodes_.size()) {
      ChainNode& next = const_cast<ChainNode&>(nodes_[k + 1]);
      accumulate(
          evaluatorOf(n.imu_id), nullptr,
          {{k, n.nav.data(), true}, {k + 1, next.nav.data(), true}, {k, n.sensors.data(), false}},
          nav_manifold_, info);
      accumulate(evaluatorOf(n.process_id), nullptr,
                 {{k, n.sensors.data(), false}, {k + 1, next.sensors.data(), false}}, nav_manifold_,
                 info);
    }
  }
  return info;
}

// Ceres would remove a parameter block's remaining residual blocks in the order of a hash set keyed by
// their addresses, and each removal moves the program's last residual block into the freed slot: the
// program's order, the order of every later evaluation's sums (cost, gradient, J^T J), and so the window's
// round-off, would follow the heap layout (the last digits of window.csv moved between builds; test
// WindowReproducible.*). Removed here in the order of the node's fields, nothing is left for Ceres to order.
void ChainGraph::removeFactorsOf(ChainNode& n) {
  const auto remove = [&](ceres::ResidualBlockId& id) {
    if (id == nullptr) return;
    problem_->RemoveResidualBlock(id);
    id = nullptr;
  };
  remove(n.prior_id);
  remove(n.nhc_id);
  for (NhcInstant& c : n.nhc_between) remove(c.id);
  remove(n.zupt_id);
  for (ZuptInstant& c : n.zupt_between) remove(c.id);
  deactivate(n.gnss_position);
  deactivate(n.gnss_velocity);
  remove(n.imu_id);
  remove(n.process_id);
}

void ChainGraph::marginalizeOldest() {
  TANDEM_ASSERT(nodes_.size() >= 2, "ChainGraph::marginalizeOldest: needs two nodes");
  TANDEM_ASSERT(!calibrating(), "ChainGraph: calibration is the batch's (not the window's)");
  ChainNode& n0 = nodes_[0];
  ChainNode& n1 = nodes_[1];
  ChainInformation info;
  resize(info, 2);
  if (n0.prior)
    accumulate(evaluatorOf(n0.prior_id), nullptr, {{0, n0.nav.data(), true}, {0, n0.sensors.data(), false}},
               nav_manifold_, info);
  const auto gnssLoss = [&](const GnssFactorState& g) { return lossOf(g); };
  if (n0.nhc)
    accumulate(evaluatorOf(n0.nhc_id), nullptr, {{0, n0.nav.data(), true}, {0, n0.sensors.data(), false}}, nav_manifold_,
               info);
  for (const NhcInstant& c : n0.nhc_between) {
    accumulate(evaluatorOf(c.id), nullptr, {{0, n0.nav.data(), true}, {0, n0.sensors.data(), false}},
               nav_manifold_, info);
  }
  if (n0.zupt)
    accumulate(evaluatorOf(n0.zupt_id), nullptr, {{0, n0.nav.data(), true}, {0, n0.sensors.data(), false}}, nav_manifold_,
               info);
  for (const ZuptInstant& c : n0.zupt_between) {
    accumulate(evaluatorOf(c.id), nullptr, {{0, n0.nav.data(), true}, {0, n0.sensors.data(), false}},
               nav_manifold_, info);
  }
  if (n0.gnss_position.active) {
    accumulate(evaluatorOf(n0.gnss_position.id), gnssLoss(n0.gnss_position), {{0, n0.nav.data(), true}},
               nav_manifold_, info);
  }
  if (n0.gnss_velocity.active) {
    accumulate(evaluatorOf(n0.gnss_velocity.id), gnssLoss(n0.gnss_velocity),
               {{0, n0.nav.data(), true}, {0, n0.sensors.data(), false}}, nav_manifold_, info);
  }
  accumulate(evaluatorOf(n0.imu_id), nullptr,
             {{0, n0.nav.data(), true}, {1, n1.nav.data(), true}, {0, n0.sensors.data(), false}},
             nav_manifold_, info);
  accumulate(evaluatorOf(n0.process_id), nullptr, {{0, n0.sensors.data(), false}, {1, n1.sensors.data(), false}},
             nav_manifold_, info);
  // Schur complement of node 0: H' = H11 - H10 H00^-1 H01, b' = b1 - H10 H00^-1 b0.
  bool ok = true;
  const NodeMatrix H00_inv = inverseOf(info.diagonal[0], &ok);
  const NodeMatrix& H01 = info.upper[0];
  const NodeMatrix H = info.diagonal[1] - H01.transpose() * H00_inv * H01;
  const NodeVector b = info.gradient[1] - H01.transpose() * H00_inv * info.gradient[0];
  removeFactorsOf(n0);
  problem_->RemoveParameterBlock(n0.nav.data());
  problem_->RemoveParameterBlock(n0.sensors.data());
  if (n1.prior)
    problem_->RemoveResidualBlock(n1.prior_id);  // (never: only the first node carries one)
  n1.prior.reset(factors::LinearPrior::fromInformation(n1.nav.data(), n1.sensors.data(), H, b));
  n1.prior_id = addResidual(n1.prior.get(), nullptr, n1.nav.data(), n1.sensors.data());
  nodes_.pop_front();
}

std::vector<NodeMatrix> chainCovariances(const ChainInformation& info, bool* ok) {
  if (ok != nullptr) *ok = true;
  const std::size_t n = info.diagonal.size();
  std::vector<NodeMatrix> S_inv(n), cov(n);
  // Forward: S_0 = D_0, S_k = D_k - U_{k-1}^T S_{k-1}^-1 U_{k-1}.
  for (std::size_t k = 0; k < n; ++k) {
    NodeMatrix S = info.diagonal[k];
    if (k > 0) S -= info.upper[k - 1].transpose() * S_inv[k - 1] * info.upper[k - 1];
    S_inv[k] = inverseOf(S, ok);
  }
  // Backward: Sigma_N = S_N^-1, Sigma_k = S_k^-1 + G_k Sigma_{k+1} G_k^T, G_k = -S_k^-1 U_k.
  cov[n - 1] = S_inv[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) {
    const NodeMatrix G = -S_inv[k] * info.upper[k];
    cov[k] = S_inv[k] + G * cov[k + 1] * G.transpose();
    cov[k] = 0.5 * (cov[k] + cov[k].transpose()).eval();
  }
  return cov;
}

// One elimination step: D - B^T A^-1 B for a symmetric positive-definite A,
// through the Cholesky factor of A (W = L^-1 B, D - W^T W). Products of these
// fixed 21 x 21 blocks are written as lazy (coefficient-wise) products: Eigen's
// blocked GEMM path costs more than the arithmetic at this size. The same for the
// triangular solve: forward substitution on the rows of W, kept as the columns of
// W^T = B^T L^-T (whole fixed-size columns: one vectorized axpy per entry of L),
// row j of W = (row j of B - sum_{i<j} L_ji row i of W) / L_jj. (Per step 66 k -> 49 k
// instructions against Eigen's blocked triangular solve, callgrind; the same to ~1e-15.)
//
// With `vector` (forwardSweep) the same step also eliminates from the gradient: y <- b - B^T A^-1 y
// for the y of the eliminated node on entry, and adds y^T A^-1 y (its share of the Newton
// decrement) to `*decrement`; z = L^-1 y, so y^T A^-1 y = z^T z and B^T A^-1 y = W^T z.
struct GradientStep {
  const NodeVector& b;  // the next node's gradient
  NodeVector& y;
  double& decrement;
};
NodeMatrix schurStep(const NodeMatrix& D, const NodeMatrix& A, const NodeMatrix& B, bool* ok,
                     GradientStep* vector = nullptr) {
  const Eigen::LLT<NodeMatrix> llt(0.5 * (A + A.transpose()));
  if (llt.info() != Eigen::Success) {
    const NodeMatrix A_inv = inverseOf(A, ok);
    if (vector != nullptr) {
      vector->decrement += vector->y.dot(A_inv * vector->y);
      vector->y = vector->b - B.transpose() * (A_inv * vector->y);
    }
    return D - B.transpose() * A_inv * B;
  }
  const NodeMatrix& L = llt.matrixLLT();  // its lower triangle is L
  NodeMatrix Wt = B.transpose();
  for (int j = 0; j < kNodeDim; ++j) {
    for (int i = 0; i < j; ++i) Wt.col(j) -= L(j, i) * Wt.col(i);
    Wt.col(j) /= L(j, j);
  }
  if (vector != nullptr) {
    const NodeVector z = llt.matrixL().solve(vector->y);
    vector->decrement += z.squaredNorm();
    vector->y = vector->b - Wt * z;
  }
  const NodeMatrix W = Wt.transpose();  // W^T W over contiguous columns: the cheaper product
  NodeMatrix S = D;
  S.noalias() -= W.transpose().lazyProduct(W);
  return 0.5 * (S + S.transpose());
}

ForwardSweep forwardSweep(const ChainInformation& info) {
  ForwardSweep f;
  f.S_last = info.diagonal[0];
  NodeVector y = info.gradient[0];
  for (std::size_t k = 1; k < info.diagonal.size(); ++k) {
    GradientStep g{info.gradient[k], y, f.decrement};
    f.S_last = schurStep(info.diagonal[k], f.S_last, info.upper[k - 1], &f.ok, &g);
  }
  // The last node's share: y^T S_last^-1 y (a pseudo-inverse when S_last is not positive definite).
  const NodeMatrix S_sym = 0.5 * (f.S_last + f.S_last.transpose());
  const Eigen::LLT<NodeMatrix> llt(S_sym);
  if (llt.info() == Eigen::Success) {
    f.decrement += llt.matrixL().solve(y).squaredNorm();
  } else {
    bool ok = true;
    f.decrement += y.dot(inverseOf(f.S_last, &ok) * y);
  }
  return f;
}

NodeMatrix covarianceOf(const ForwardSweep& sweep, bool* ok) {
  if (ok != nullptr) *ok = sweep.ok;
  return inverseOf(sweep.S_last, ok);
}

NodeMatrix lastNodeCovariance(const ChainInformation& info, bool* ok) {
  return covarianceOf(forwardSweep(info), ok);
}

NodeMatrix firstNodeCovariance(const ChainInformation& info, bool* ok) {
  if (ok != nullptr) *ok = true;
  const std::size_t n = info.diagonal.size();
  NodeMatrix R = info.diagonal[n - 1];
  for (std::size_t k = n - 1; k-- > 0;)
    R = schurStep(info.diagonal[k], R, info.upper[k].transpose(), ok);
  return inverseOf(R, ok);
}

NodeMatrix firstNodeCovarianceKeepingSweep(ChainInformation& info, bool* ok) {
  if (ok != nullptr) *ok = true;
  const std::size_t n = info.diagonal.size();
  if (n == 1) return inverseOf(info.diagonal[0], ok);
  if (info.backward.size() + 1 != n) {
    // The steps of firstNodeCovariance, from the last node down to node 1, each kept.
    info.backward.resize(n - 1);
    info.backward_ok.assign(n - 1, true);
    info.backward[n - 2] = info.diagonal[n - 1];
    for (std::size_t k = n - 2; k >= 1; --k) {
      bool step_ok = info.backward_ok[k];
      info.backward[k - 1] = schurStep(info.diagonal[k], info.backward[k], info.upper[k].transpose(), &step_ok);
      info.backward_ok[k - 1] = step_ok;
    }
  }
  if (ok != nullptr && !info.backward_ok[0]) *ok = false;
  return inverseOf(schurStep(info.diagonal[0], info.backward[0], info.upper[0].transpose(), ok), ok);
}

void eliminateFirstNode(ChainInformation& info, bool* ok) {
  TANDEM_ASSERT(info.diagonal.size() >= 2, "eliminateFirstNode: needs two nodes");
  // The Schur complement of node 0 (marginalizeOldest's prior): H11 - H10 H00^-1 H01, b1 - H10 H00^-1 b0.
  const NodeMatrix H00_inv = inverseOf(info.diagonal[0], ok);
  const NodeMatrix& H01 = info.upper[0];
  info.diagonal[1] -= H01.transpose() * H00_inv * H01;
  info.gradient[1] -= H01.transpose() * (H00_inv * info.gradient[0]);
  info.diagonal.erase(info.diagonal.begin());
  info.upper.erase(info.upper.begin());
  info.gradient.erase(info.gradient.begin());
  if (!info.backward.empty()) {  // R_1 of the old chain is the new chain's R_0: no longer kept
    info.backward.erase(info.backward.begin());
    info.backward_ok.erase(info.backward_ok.begin());
  }
}

}  // namespace tandem::smoother
