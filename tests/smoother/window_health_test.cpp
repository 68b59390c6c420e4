// The sliding window's health flags (issue 15, item 6a) on a short simulated drive: none on a
// normal run; solves at the iteration limit, marginal covariances that are not positive definite
// and a failed solve each counted or reported when forced.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <cmath>
#include <limits>

#include "smoother_support.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

sim::SimOutput shortDrive() {
  sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 3);
  s.segments = {sim::staticFor(5), sim::accelerateTo(10, 5), sim::cruise(10), sim::stop(5)};
  auto r = sim::simulate(s);
  TANDEM_ASSERT(r.ok(), "shortDrive");
  return std::move(r).value();
}

struct WindowRun {
  WindowStats stats;
  std::size_t rows = 0;
  std::size_t non_finite_covariances = 0;
};

WindowRun runOn(const sim::SimOutput& sim, const ekf::StateMatrix& P0, const SmootherOptions& so) {
  WindowRun run;
  const OutputSink lagged = [&run](const ins::FullState&, const ekf::StateMatrix& P) {
    ++run.rows;
    run.non_finite_covariances += P.allFinite() ? 0 : 1;
  };
  const OutputSink none = [](const ins::FullState&, const ekf::StateMatrix&) {};
  run.stats = runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim), P0, so, lagged, none);
  return run;
}

class WindowHealth : public ::testing::Test {
 protected:
  const sim::SimOutput sim_ = shortDrive();
  const SmootherOptions so_ = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  const ekf::StateMatrix P0_ = testing::initialCovariance(so_.noise);
};

TEST_F(WindowHealth, ANormalRunHasNoHealthFlags) {
  const WindowRun r = runOn(sim_, P0_, so_);
  EXPECT_TRUE(r.stats.failure.empty()) << r.stats.failure;
  EXPECT_GT(r.stats.solves, 0u);
  EXPECT_EQ(r.stats.not_converged, 0u);
  EXPECT_EQ(r.stats.covariance_failures, 0u);
}

TEST_F(WindowHealth, SolvesAtTheIterationLimitAreCounted) {
  SmootherOptions so = so_;
  so.window_max_iterations = 1;
  // Ceres' own test needs a second step to see convergence: every solve stops at the limit.
  so.window_newton_stop = false;
  const WindowRun r = runOn(sim_, P0_, so);
  EXPECT_TRUE(r.stats.failure.empty()) << r.stats.failure;
  EXPECT_GT(r.stats.not_converged, r.stats.solves / 2);
  EXPECT_LE(r.stats.not_converged, r.stats.solves);
  // The Newton decrement test sees it after the one step where that step converged: those solves
  // end converged, the others still at the limit.
  so.window_newton_stop = true;
  const WindowRun n = runOn(sim_, P0_, so);
  EXPECT_TRUE(n.stats.failure.empty()) << n.stats.failure;
  EXPECT_GT(n.stats.newton_stops, 0u);
  EXPECT_GT(n.stats.not_converged, 0u);
  EXPECT_LE(n.stats.not_converged + n.stats.newton_stops, n.stats.solves);
}

// No prior on the scale factors (variance 1e300) over a 25 s drive that cannot observe them: the
// window's information is singular there; the marginals are pseudo-inverses, counted.
TEST_F(WindowHealth, NonPositiveDefiniteMarginalCovariancesAreCounted) {
  ekf::StateMatrix P0 = P0_;
  P0.diagonal().segment<6>(ekf::kSg).setConstant(1e300);
  const WindowRun r = runOn(sim_, P0, so_);
  EXPECT_TRUE(r.stats.failure.empty()) << r.stats.failure;
  EXPECT_GT(r.stats.covariance_failures, 0u);
  EXPECT_GT(r.rows, 0u);
  EXPECT_EQ(r.non_finite_covariances, 0u);
}

// A GNSS epoch with a NaN height given to the library directly: Ceres fails evaluating its factor;
// the run stops there with a failure naming the node, never carrying on from the failed solve.
TEST_F(WindowHealth, AFailedSolveStopsTheRunAndNamesItsNode) {
  sim::SimOutput bad = sim_;
  bad.gnss[bad.gnss.size() / 2].p_llh.z() = std::nan("");
  const WindowRun r = runOn(bad, P0_, so_);
  ASSERT_FALSE(r.stats.failure.empty());
  EXPECT_NE(r.stats.failure.find("the solve at node "), std::string::npos) << r.stats.failure;
  EXPECT_NE(r.stats.failure.find("failed at the initial values (Ceres: Residual and Jacobian evaluation failed.)"), std::string::npos) << r.stats.failure;
  EXPECT_LT(r.stats.solves, runOn(sim_, P0_, so_).stats.solves);
}

// What ChainGraph::solve relies on instead of evaluating the problem before each solve (this
// machine's Ceres, 2.1): a non-finite residual at the initial values is a FAILURE before any
// iteration, the parameters untouched; finite residuals whose cost overflows are not (Ceres
// reports a usable solution with an infinite cost), so solve() checks the summary's costs.
struct ConstantResidual final : ceres::SizedCostFunction<2, 1> {
  explicit ConstantResidual(double value) : value(value) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    r[0] = value;
    r[1] = x[0][0] - 1.0;
    if (J != nullptr && J[0] != nullptr) {
      J[0][0] = 0.0;
      J[0][1] = 1.0;
    }
    return true;
  }
  double value;
};

ceres::Solver::Summary solveWith(double residual, double* x) {
  ceres::Problem problem;
  problem.AddResidualBlock(new ConstantResidual(residual), nullptr, x);
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return summary;
}

TEST(CeresInitialEvaluation, ANonFiniteResidualFailsBeforeAnyIteration) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    double x = 3.0;
    const ceres::Solver::Summary s = solveWith(bad, &x);
    EXPECT_EQ(s.termination_type, ceres::FAILURE) << bad;
    EXPECT_TRUE(s.iterations.empty()) << bad;
    EXPECT_EQ(x, 3.0) << bad;
  }
  double x = 3.0;
  EXPECT_EQ(solveWith(0.5, &x).termination_type, ceres::CONVERGENCE);
  EXPECT_NEAR(x, 1.0, 1e-3);
}

TEST(CeresInitialEvaluation, AnOverflowingCostIsNotAFailure) {
  double x = 3.0;
  const ceres::Solver::Summary s = solveWith(1e200, &x);
  EXPECT_TRUE(s.IsSolutionUsable());
  EXPECT_FALSE(std::isfinite(s.initial_cost));
}

}  // namespace
}  // namespace tandem::smoother
