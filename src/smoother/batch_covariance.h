#pragma once
// Internal to the smoother: the batch's marginal covariances from Ceres (ceres::Covariance), per node and for
// the calibration blocks (batch.cpp).
#include <vector>

#include "tandem/smoother/batch.h"
#include "tandem/smoother/chain_graph.h"

namespace tandem::smoother::detail {

// Ceres' covariance of every node's (nav, sensors) pair in the tangent space; false when Ceres cannot
// compute it (rank-deficient Jacobian).
bool ceresCovariances(ChainGraph& graph, const SmootherOptions& options, std::vector<NodeEstimate>& nodes);

// The calibration's estimate and its marginal covariance (ceres::Covariance over its blocks).
CalibrationResult calibrationResult(ChainGraph& graph, const SmootherOptions& options);

}  // namespace tandem::smoother::detail
