#pragma once
// The extra output columns of estimators with a covariance: 1-sigma std of
// position, velocity and Euler angles, then the estimated sensor errors.
#include <string>
#include <vector>

#include "tandem/ekf/error_state.h"

namespace tandem::app {

const std::vector<std::string>& estimateColumnNames();
// Fills `out` (resized) for one epoch from the state and the navigation block
// (position, velocity, attitude) of its covariance.
void estimateColumns(const ins::FullState& state, const Eigen::Matrix<double, ekf::kNavDim, ekf::kNavDim>& P_nav,
                     std::vector<double>& out);

}  // namespace tandem::app
