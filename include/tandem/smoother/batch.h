#pragma once
// The batch smoother: every node of the run in one Ceres problem, solved to
// convergence with a sparse Cholesky solver (SuiteSparse), then
//   1. re-integration of the IMU factors whose sensor estimate moved far, and re-solve;
//   2. chi-square test of every GNSS factor (unrobustified residual), drop or
//      re-weight the failures, and re-solve;
//   3. per-node marginal covariance by ceres::Covariance (return value checked;
//      on failure the chain's block-tridiagonal information is used and the
//      fallback reported), in the filter's error coordinates.
// Calibration (options.calibrate): the lever arm, the time offset and the mounting as shared
// blocks (ChainGraph); with the time offset, the whole solve is repeated with
// the GNSS epochs moved onto the IMU time by the estimate while it moves more than
// calibrate.relinearize_above_s (stats.calibration_passes), then the
// calibration's covariance by ceres::Covariance over its blocks.
// Initial values (options.initializer): the filter's forward pass (ekf::Ekf,
// feedback, the same noise and measurement options) sampled at the node times,
// or dead reckoning with GNSS position/velocity resets. Either only starts the
// solver: the estimate is the minimum of the factor graph.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/ins/error_state.h"
#include "tandem/imu/imu_sample.h"
#include "tandem/smoother/chain_graph.h"
#include "tandem/smoother/node_schedule.h"
#include "tandem/smoother/options.h"
#include "tandem/smoother/output.h"

namespace tandem::smoother {

struct BatchStats {
  std::size_t nodes = 0;
  std::size_t gnss_nodes = 0;
  std::size_t outage_nodes = 0;
  int solves = 0;
  int iterations = 0;
  bool converged = false;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  std::size_t reintegrated = 0;
  OutlierCounts outliers;
  std::size_t zupt_factors = 0;  // options.zupt: static epochs with a zero-velocity/zero-rate factor
  std::size_t zupt_dropped = 0;  // static epochs whose zero-velocity test failed (no factor)
  std::string covariance_method;  // "ceres", "chain", "chain (ceres::Covariance failed)", "none"
  bool covariance_ok = false;
  double build_s = 0.0, solve_s = 0.0, covariance_s = 0.0;
  int calibration_passes = 0;  // options.calibrate: 1 + solves with the GNSS epochs moved by the estimate
  std::string solver_report;  // Ceres' FullReport of the first solve
  std::string failure;        // non-empty: a solve failed (non-finite state or cost); the nodes are not usable
};

// options.calibrate: the estimates, their priors and the marginal covariance
// of the calibration blocks (ceres::Covariance over those blocks only, in the
// order [lever arm x, y, z, time offset, mounting mu x, y, z]; a block not
// estimated has zero rows).
struct CalibrationResult {
  static constexpr int kLever = 0, kTimeOffset = 3, kMounting = 4, kDim = 7;
  bool time_offset = false;  // estimated
  bool lever_arm = false;
  bool mounting = false;
  double time_offset_s = 0.0, time_offset_prior_s = 0.0, time_offset_prior_std_s = 0.0;
  Eigen::Vector3d lever_arm_m = Eigen::Vector3d::Zero(), lever_arm_prior_m = Eigen::Vector3d::Zero();
  double lever_arm_prior_std_m = 0.0;
  // R_v_b = R_v_b_prior Exp(-mu) (factors/nhc_factor.h); prior mu ~ N(0, mounting_prior_std^2 I).
  Eigen::Matrix3d R_v_b = Eigen::Matrix3d::Identity(), R_v_b_prior = Eigen::Matrix3d::Identity();
  double mounting_prior_std = 0.0;  // [rad]
  Eigen::Matrix<double, kDim, kDim> covariance = Eigen::Matrix<double, kDim, kDim>::Zero();
  bool covariance_ok = false;  // ceres::Covariance succeeded (else the std are not known)
  double covariance_s = 0.0;
  double timeOffsetStd() const { return std::sqrt(std::max(covariance(kTimeOffset, kTimeOffset), 0.0)); }
  Eigen::Vector3d leverArmStd() const {
    return covariance.diagonal().segment<3>(kLever).cwiseMax(0.0).cwiseSqrt();
  }
  Eigen::Matrix3d mountingCovariance() const { return covariance.block<3, 3>(kMounting, kMounting); }
};

struct BatchResult {
  NodeSchedule schedule;
  std::vector<NodeEstimate> nodes;
  BatchStats stats;
  std::optional<CalibrationResult> calibration;  // options.calibrate.any()
};

BatchResult runBatch(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                     const ins::FullState& initial, const ins::StateMatrix& P0,
                     const SmootherOptions& options);

// The IMU-rate output (one sink call per IMU log epoch after the start).
void emitBatchOutput(const BatchResult& result, const OutputSink& sink);

// Initial values at the schedule's nodes.
std::vector<ins::FullState> deadReckonedNodes(const NodeSchedule& schedule,
                                                const std::vector<GnssEpoch>& gnss,
                                                const ins::FullState& initial,
                                                const SmootherOptions& options);
// The filter's estimates at the nodes, to sink(k, value) in node order as the filter passes them.
using NodeValueSink = std::function<void(std::size_t, const ins::FullState&)>;
void filterNodes(const NodeSchedule& schedule, const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                 const ins::FullState& initial, const ins::StateMatrix& P0, const SmootherOptions& options,
                 const NodeValueSink& sink);
std::vector<ins::FullState> filterNodes(const NodeSchedule& schedule, const imu::ImuLog& log,
                                          const std::vector<GnssEpoch>& gnss,
                                          const ins::FullState& initial,
                                          const ins::StateMatrix& P0,
                                          const SmootherOptions& options);

}  // namespace tandem::smoother
