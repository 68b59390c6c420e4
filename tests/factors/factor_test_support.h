#pragma once
// ceres::GradientChecker with a per-block scaled verdict: Ceres' own entry-wise
// relative error is meaningless for entries that are analytically ~1e-12 and
// numerically round-off, so each Jacobian block is judged by
// max |J_analytic - J_numeric| / max |J_numeric| over the block (local, i.e.
// through the manifolds' PlusJacobian, as Ceres uses them).
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tandem/core/perturbation.h"
#include "tandem/factors/nav_block.h"
#include "tandem/geodesy/earth.h"

namespace tandem::testing {

// A sensor state away from zero: gyro and accelerometer biases and scale factors.
inline preint::SensorVector someSensors() {
  preint::SensorVector s;
  s << 2e-4, -1e-4, 3e-4, 0.02, -0.015, 0.01, 500e-6, -300e-6, 200e-6, -400e-6, 250e-6, 600e-6;
  return s;
}

// One node's parameter blocks.
struct Node {
  double nav[factors::kNavAmbient];
  preint::SensorVector s;
};

inline Node nodeFrom(const NavState& x, const preint::SensorVector& s) {
  Node n;
  factors::navToBlock(x, n.nav);
  n.s = s;
  return n;
}

// A state k times (3, -2, 1) m, (0.3, -0.2, 0.1) m/s and (0.02, -0.01, 0.05) rad away from x.
inline NavState perturbed(NavState x, double k) {
  x.p_llh = geodesy::llhPlusNed(x.p_llh, k * Eigen::Vector3d(3.0, -2.0, 1.0));
  x.v_eb_n += k * Eigen::Vector3d(0.3, -0.2, 0.1);
  x.q_n_b = attitudePlus(x.q_n_b, Eigen::Vector3d(k * Eigen::Vector3d(0.02, -0.01, 0.05)));
  return x;
}

inline double checkGradients(const ceres::CostFunction& cost,
                             const std::vector<const ceres::Manifold*>& manifolds,
                             const std::vector<const double*>& parameters, double tolerance,
                             const std::string& what) {
  ceres::NumericDiffOptions options;
  const ceres::GradientChecker checker(&cost, &manifolds, options);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), 1e300, &results);
  EXPECT_TRUE(results.return_value) << what << ": " << results.error_log;
  double worst = 0.0;
  for (std::size_t k = 0; k < results.local_jacobians.size(); ++k) {
    const double scale = results.local_numeric_jacobians[k].cwiseAbs().maxCoeff();
    const double err =
        (results.local_jacobians[k] - results.local_numeric_jacobians[k]).cwiseAbs().maxCoeff();
    const double rel = scale > 0.0 ? err / scale : err;
    worst = std::max(worst, rel);
    EXPECT_LT(rel, tolerance) << what << ", block " << k << "\nanalytic:\n"
                              << results.local_jacobians[k] << "\nnumeric:\n"
                              << results.local_numeric_jacobians[k];
  }
  return worst;
}

}  // namespace tandem::testing
