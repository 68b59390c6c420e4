#include "batch_covariance.h"

#include <ceres/covariance.h>

#include <chrono>

#include "run_clock.h"
#include "tandem/core/rotation.h"

namespace tandem::smoother::detail {

// Ceres' covariance of every node's (nav, sensors) pair in the tangent space.
bool ceresCovariances(ChainGraph& graph, const SmootherOptions& options,
                      std::vector<NodeEstimate>& nodes) {
  ceres::Covariance::Options o;
  o.algorithm_type = ceres::SPARSE_QR;
  o.num_threads = options.num_threads;
  o.apply_loss_function = true;
  ceres::Covariance covariance(o);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t k = 0; k < graph.size(); ++k) {
    const ChainNode& n = graph.node(k);
    blocks.emplace_back(n.nav.data(), n.nav.data());
    blocks.emplace_back(n.nav.data(), n.sensors.data());
    blocks.emplace_back(n.sensors.data(), n.sensors.data());
  }
  if (!covariance.Compute(blocks, &graph.problem())) return false;
  using NavNav = Eigen::Matrix<double, 9, 9, Eigen::RowMajor>;
  using NavSen = Eigen::Matrix<double, 9, 12, Eigen::RowMajor>;
  using SenSen = Eigen::Matrix<double, 12, 12, Eigen::RowMajor>;
  for (std::size_t k = 0; k < graph.size(); ++k) {
    const ChainNode& n = graph.node(k);
    NavNav nn;
    NavSen ns;
    SenSen ss;
    if (!covariance.GetCovarianceBlockInTangentSpace(n.nav.data(), n.nav.data(), nn.data()) ||
        !covariance.GetCovarianceBlockInTangentSpace(n.nav.data(), n.sensors.data(), ns.data()) ||
        !covariance.GetCovarianceBlockInTangentSpace(n.sensors.data(), n.sensors.data(),
                                                     ss.data())) {
      return false;
    }
    ins::StateMatrix& P = nodes[k].P;
    P.topLeftCorner<9, 9>() = nn;
    P.topRightCorner<9, 12>() = ns;
    P.bottomLeftCorner<12, 9>() = ns.transpose();
    P.bottomRightCorner<12, 12>() = ss;
    nodes[k].has_covariance = true;
  }
  return true;
}

// The calibration's estimate and its marginal covariance (ceres::Covariance over its blocks).
CalibrationResult calibrationResult(ChainGraph& graph, const SmootherOptions& options) {
  const CalibrationOptions& c = options.calibrate;
  CalibrationResult r;
  r.time_offset = c.time_offset;
  r.lever_arm = c.lever_arm;
  r.mounting = graph.mountingEstimated();
  r.time_offset_s = graph.timeOffset();
  r.time_offset_prior_s = c.time_offset_prior;
  r.time_offset_prior_std_s = c.time_offset_std;
  r.lever_arm_m = Eigen::Map<const Eigen::Vector3d>(graph.lever().data());
  r.lever_arm_prior_m = c.lever_arm_prior.value_or(options.p_b_a_b);
  r.lever_arm_prior_std_m = c.lever_arm_std;
  r.R_v_b_prior = c.mounting_prior_R_v_b.value_or(options.nhc_R_v_b);
  r.R_v_b = options.nhc_R_v_b * rotExp(-Eigen::Map<const Eigen::Vector3d>(graph.mounting().data()));
  r.mounting_prior_std = c.mounting_std;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Covariance::Options o;
  o.algorithm_type = ceres::SPARSE_QR;
  o.num_threads = options.num_threads;
  o.apply_loss_function = true;
  ceres::Covariance covariance(o);
  // The estimated blocks with their offset and size in r.covariance.
  struct Block {
    const double* x;
    int offset, size;
  };
  std::vector<Block> estimated;
  if (c.lever_arm) estimated.push_back({graph.leverBlock(), CalibrationResult::kLever, 3});
  if (c.time_offset) estimated.push_back({graph.timeOffsetBlock(), CalibrationResult::kTimeOffset, 1});
  if (r.mounting) estimated.push_back({graph.mountingBlock(), CalibrationResult::kMounting, 3});
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < estimated.size(); ++i)
    for (std::size_t j = i; j < estimated.size(); ++j) pairs.emplace_back(estimated[i].x, estimated[j].x);
  if (covariance.Compute(pairs, &graph.problem())) {
    bool ok = true;
    for (std::size_t i = 0; ok && i < estimated.size(); ++i) {
      for (std::size_t j = i; ok && j < estimated.size(); ++j) {
        const Block& a = estimated[i];
        const Block& b = estimated[j];
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> block;  // row-major a.size x b.size in its first entries
        ok = covariance.GetCovarianceBlock(a.x, b.x, block.data());
        for (int u = 0; ok && u < a.size; ++u) {
          for (int v = 0; v < b.size; ++v) {
            r.covariance(a.offset + u, b.offset + v) = block.data()[u * b.size + v];
            r.covariance(b.offset + v, a.offset + u) = block.data()[u * b.size + v];
          }
        }
      }
    }
    r.covariance_ok = ok && r.covariance.allFinite();
  }
  r.covariance_s = secondsSince(t0);
  return r;
}

}  // namespace tandem::smoother::detail
