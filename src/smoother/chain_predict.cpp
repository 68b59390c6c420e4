// The newest node's predicted covariance and the innovation test of its GNSS
// factors (the sliding window's causal outlier handling).
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <Eigen/Eigenvalues>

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

using Residual3 = Eigen::Vector3d;
using NodeJacobian3 = Eigen::Matrix<double, 3, kNodeDim>;

// Residual and Jacobian (in the node tangent [nav 9, sensors 12]) of a GNSS factor.
void linearizeGnss(const ceres::CostFunction& cost, const double* nav, const double* sensors,
                   const factors::NavStateManifold& manifold, Residual3* e, NodeJacobian3* J) {
  Eigen::Matrix<double, 3, kNavAmbient, Eigen::RowMajor> J_nav;
  Eigen::Matrix<double, 3, kSensorDim, Eigen::RowMajor> J_sen;
  const double* params[2] = {nav, sensors};
  double* jac[2] = {J_nav.data(), J_sen.data()};
  TANDEM_ASSERT(cost.Evaluate(params, e->data(), jac), "ChainGraph: GNSS factor evaluation failed");
  Eigen::Matrix<double, 3, kNavTangent, Eigen::RowMajor> T;
  manifold.RightMultiplyByPlusJacobian(nav, 3, J_nav.data(), T.data());
  J->leftCols<kNavTangent>() = T;
  J->rightCols<kSensorDim>() = cost.parameter_block_sizes().size() > 1
                                   ? Eigen::Matrix<double, 3, kSensorDim>(J_sen)
                                   : Eigen::Matrix<double, 3, kSensorDim>::Zero();
}

}  // namespace

NodeMatrix ChainGraph::predictNewest(const NodeMatrix& P_prev) const {
  TANDEM_ASSERT(nodes_.size() >= 2, "ChainGraph::predictNewest: needs two nodes");
  const ChainNode& prev = nodes_[nodes_.size() - 2];
  const ChainNode& n = nodes_.back();
  using Amb = Eigen::Matrix<double, 9, kNavAmbient, Eigen::RowMajor>;
  Amb J_i_amb, J_j_amb;
  Eigen::Matrix<double, 9, kSensorDim, Eigen::RowMajor> J_s;
  Eigen::Matrix<double, 9, 1> r;
  const double* params[3] = {prev.nav.data(), n.nav.data(), prev.sensors.data()};
  double* jac[3] = {J_i_amb.data(), J_j_amb.data(), J_s.data()};
  TANDEM_ASSERT(prev.imu->Evaluate(params, r.data(), jac),
                "ChainGraph: IMU factor evaluation failed");
  Eigen::Matrix<double, 9, 9, Eigen::RowMajor> J_i, J_j;
  nav_manifold_.RightMultiplyByPlusJacobian(prev.nav.data(), 9, J_i_amb.data(), J_i.data());
  nav_manifold_.RightMultiplyByPlusJacobian(n.nav.data(), 9, J_j_amb.data(), J_j.data());
  const Eigen::Matrix<double, 9, 9> J_j_inv = Eigen::Matrix<double, 9, 9>(J_j).inverse();
  NodeMatrix A = NodeMatrix::Zero();
  A.topLeftCorner<9, 9>() = -J_j_inv * J_i;
  A.topRightCorner<9, kSensorDim>() = -J_j_inv * J_s;
  A.bottomRightCorner<kSensorDim, kSensorDim>().diagonal().setConstant(prev.process->decay());
  NodeMatrix Q = NodeMatrix::Zero();
  Q.topLeftCorner<9, 9>() = J_j_inv * J_j_inv.transpose();
  Q.bottomRightCorner<kSensorDim, kSensorDim>().diagonal() =
      prev.process->weights().cwiseAbs2().cwiseInverse();
  NodeMatrix P = A * P_prev * A.transpose() + Q;
  return 0.5 * (P + P.transpose());
}

GnssGate ChainGraph::addGnssFactorsPredicted(const NodeSpec& spec, const NodeMatrix& P_pred,
                                             bool force) {
  TANDEM_ASSERT(!calibrating(), "ChainGraph: calibration is the batch's (not the window's)");
  GnssGate gate;
  ChainNode& n = nodes_.back();
  createGnssFactors(n, spec);
  const auto test = [&](GnssFactorState& g, bool with_sensors, double* nis, bool* rejected) {
    if (!g.cost) return;
    Residual3 e;
    NodeJacobian3 J;
    linearizeGnss(*g.cost, n.nav.data(), n.sensors.data(), nav_manifold_, &e, &J);
    const Eigen::Matrix3d S = Eigen::Matrix3d::Identity() + J * P_pred * J.transpose();
    *nis = e.dot(S.llt().solve(e));
    const double threshold = with_sensors ? gate_velocity_ : gate_position_;
    if (threshold > 0.0 && *nis > threshold && !force) {
      *rejected = true;
      g.dropped = true;
      return;
    }
    const double widen =
        std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().maxCoeff());
    if (options_.loss == RobustLoss::kHuber)
      g.loss = std::make_unique<ceres::HuberLoss>(options_.loss_scale * widen);
    if (options_.loss == RobustLoss::kCauchy)
      g.loss = std::make_unique<ceres::CauchyLoss>(options_.loss_scale * widen);
    activate(g, n.nav.data(), with_sensors ? n.sensors.data() : nullptr);
  };
  test(n.gnss_position, false, &gate.nis_position, &gate.position_rejected);
  test(n.gnss_velocity, true, &gate.nis_velocity, &gate.velocity_rejected);
  return gate;
}

bool ChainGraph::updateNewest(const NodeMatrix& P_pred, NodeMatrix* P_updated) {
  ChainNode& n = nodes_.back();
  NodeMatrix P = P_pred;
  NodeVector dx = NodeVector::Zero();
  // The filter's sequential update with each active GNSS factor (sigma-whitened, so R = I),
  // linearized at the prediction: dx = -K e, P = (I - K J) P (I - K J)^T + K K^T.
  for (GnssFactorState* g : {&n.gnss_position, &n.gnss_velocity}) {
    if (!g->active) continue;
    Residual3 e;
    NodeJacobian3 J;
    linearizeGnss(*g->cost, n.nav.data(), n.sensors.data(), nav_manifold_, &e, &J);
    e += J * dx;  // the residual after the earlier factors' correction (linear)
    const Eigen::Matrix3d S = Eigen::Matrix3d::Identity() + J * P * J.transpose();
    const Eigen::Matrix<double, kNodeDim, 3> K = P * J.transpose() * S.inverse();
    dx -= K * e;
    const NodeMatrix I_KJ = NodeMatrix::Identity() - K * J;
    P = I_KJ * P * I_KJ.transpose() + K * K.transpose();
  }
  std::array<double, kNavAmbient> nav{};
  nav_manifold_.Plus(n.nav.data(), dx.data(), nav.data());
  const auto finite = [](const auto& a) { return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); }); };
  if (!dx.allFinite() || !P.allFinite() || !finite(nav)) return false;  // the node is left as it was
  n.nav = nav;
  for (int k = 0; k < kSensorDim; ++k) n.sensors[static_cast<std::size_t>(k)] += dx[kNavTangent + k];
  *P_updated = 0.5 * (P + P.transpose());
  return true;
}

}  // namespace tandem::smoother
