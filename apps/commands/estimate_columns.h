#pragma once
// The extra output columns of estimators with a covariance: 1-sigma std of
// position, velocity and Euler angles, then the estimated sensor errors.
#include <string>
#include <vector>

#include "tandem/ekf/error_state.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::app {

const std::vector<std::string>& estimateColumnNames();

// What the columns read of the navigation covariance: the position and velocity variances and the
// attitude block.
struct EstimateSpread {
  Eigen::Matrix<double, 6, 1> pos_vel_var;
  Eigen::Matrix3d P_att;
  static EstimateSpread of(const Eigen::Matrix<double, ekf::kNavDim, ekf::kNavDim>& P_nav) {
    return {P_nav.diagonal().head<6>(), P_nav.block<3, 3>(ekf::kAtt, ekf::kAtt)};
  }
};

// Writes one epoch: the state and these columns, from the navigation block (position, velocity,
// attitude) of its covariance (`extra`: the reused row buffer); the Euler angles computed once for both.
void writeEstimate(io::TrajectoryWriter& writer, const ins::FullState& state,
                   const Eigen::Matrix<double, ekf::kNavDim, ekf::kNavDim>& P_nav, std::vector<double>& extra);
void writeEstimate(io::TrajectoryWriter& writer, const ins::FullState& state, const EstimateSpread& spread,
                   std::vector<double>& extra);

}  // namespace tandem::app
