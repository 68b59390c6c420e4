// The sliding window solving once per `window_solve_every` nodes (the nodes in between keep
// the filter's update of their prediction until the next solve): the lagged and the causal output
// are those of a solve at every node to a fraction of their sigma;
// and the chain information with its first node eliminated (eliminateFirstNode, what leaving
// nodes between solves use) keeps every other node's marginal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "smoother_support.h"
#include "tandem/smoother/chain_graph.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

sim::SimOutput drive75() {
  sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 5);
  s.segments = {sim::staticFor(5), sim::accelerateTo(10, 5), sim::cruise(60), sim::stop(5)};
  auto r = sim::simulate(s);
  TANDEM_ASSERT(r.ok(), "drive75");
  return std::move(r).value();
}

// Solving once per `every` nodes against a solve at every node: the same nodes leave on the same
// schedule, the solves fall to ~1/every, and the outputs move by a fraction of their sigma.
void expectOutputsKept(int every, double max_lagged, double max_causal) {
  const sim::SimOutput sim = drive75();
  SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  testing::Trajectory lag1, rt1, lagN, rtN;
  so.window_solve_every = 1;
  const WindowStats s1 = runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                   testing::initialCovariance(so.noise), so, testing::collectInto(lag1),
                                   testing::collectInto(rt1));
  so.window_solve_every = every;
  const WindowStats sN = runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                   testing::initialCovariance(so.noise), so, testing::collectInto(lagN),
                                   testing::collectInto(rtN));
  ASSERT_TRUE(s1.failure.empty() && sN.failure.empty()) << s1.failure << sN.failure;
  ASSERT_EQ(lag1.nav.size(), lagN.nav.size());
  ASSERT_EQ(rt1.nav.size(), rtN.nav.size());
  EXPECT_EQ(s1.marginalized, sN.marginalized);  // nodes leave on the same schedule
  EXPECT_LE(sN.solves, s1.solves / static_cast<std::size_t>(every) + 2);
  const double lagged = testing::maxNormalizedHorizontal(lag1, lagN);
  const double causal = testing::maxNormalizedHorizontal(rt1, rtN);
  std::printf("every %d: solves %zu -> %zu; max horizontal difference / sigma: lagged %.3f, causal %.3f\n",
              every, s1.solves, sN.solves, lagged, causal);
  EXPECT_LT(lagged, max_lagged);
  EXPECT_LT(causal, max_causal);
}

TEST(WindowSolveEvery, EverySecondNodeKeepsTheOutputs) {
  // Measured 0.23 (2.2 mm against 9.7 mm, 34 s into the cruise; the same at a tolerance of
  // 1e-8, so not the solves' convergence: a node leaving between two solves is written and
  // marginalized without the newest node's information) and 0.06.
  expectOutputsKept(2, 0.3, 0.2);
}

TEST(WindowSolveEvery, TheDefaultKeepsTheOutputs) {
  ASSERT_EQ(SmootherOptions{}.window_solve_every, 4);  // the default this measures
  // Measured 0.27 and 0.11 (20 solves instead of 76).
  expectOutputsKept(4, 0.3, 0.2);
}

TEST(WindowSolveEvery, EliminatingTheFirstNodeKeepsTheOtherMarginals) {
  ChainInformation info;
  std::srand(3);
  const std::size_t n = 6;
  for (std::size_t k = 0; k < n; ++k) {
    const factors::NodeMatrix A = factors::NodeMatrix::Random();
    info.diagonal.push_back(A * A.transpose() + 30.0 * factors::NodeMatrix::Identity());
    info.gradient.push_back(factors::NodeVector::Random());
    if (k + 1 < n) info.upper.push_back(factors::NodeMatrix::Random());
  }
  const std::vector<factors::NodeMatrix> before = chainCovariances(info);
  bool ok = true;
  eliminateFirstNode(info, &ok);
  EXPECT_TRUE(ok);
  ASSERT_EQ(info.diagonal.size(), n - 1);
  const std::vector<factors::NodeMatrix> after = chainCovariances(info);
  for (std::size_t k = 1; k < n; ++k)
    EXPECT_LT((after[k - 1] - before[k]).norm(), 1e-12 * before[k].norm()) << "node " << k;
  EXPECT_LT((firstNodeCovariance(info) - before[1]).norm(), 1e-12 * before[1].norm());
  EXPECT_LT((lastNodeCovariance(info) - before[n - 1]).norm(), 1e-12 * before[n - 1].norm());
}

// The kept backward sweep (what leaving nodes use between solves) gives the one-sweep result bit
// for bit at every leave, its health flag included (a node not positive definite in the middle).
TEST(WindowSolveEvery, TheKeptBackwardSweepIsTheOneSweepCovariance) {
  for (const bool singular : {false, true}) {
    ChainInformation info;
    std::srand(5);
    const std::size_t n = 7;
    for (std::size_t k = 0; k < n; ++k) {
      const factors::NodeMatrix A = factors::NodeMatrix::Random();
      info.diagonal.push_back(A * A.transpose() + 30.0 * factors::NodeMatrix::Identity());
      info.gradient.push_back(factors::NodeVector::Random());
      if (k + 1 < n) info.upper.push_back(factors::NodeMatrix::Random());
    }
    if (singular) info.diagonal[4] = -factors::NodeMatrix::Identity();
    for (std::size_t left = 0; left + 1 < n; ++left) {
      bool ok_sweep = true, ok_kept = true;
      const factors::NodeMatrix one_sweep = firstNodeCovariance(info, &ok_sweep);
      const factors::NodeMatrix kept = firstNodeCovarianceKeepingSweep(info, &ok_kept);
      EXPECT_EQ(info.backward.size() + 1, info.diagonal.size());
      EXPECT_TRUE(kept == one_sweep) << "after " << left << " left, max difference "
                                     << (kept - one_sweep).cwiseAbs().maxCoeff();
      EXPECT_EQ(ok_kept, ok_sweep) << "after " << left << " left";
      if (singular && left == 0) {
        EXPECT_FALSE(ok_kept);
      }
      eliminateFirstNode(info);
    }
    EXPECT_TRUE(firstNodeCovarianceKeepingSweep(info) == firstNodeCovariance(info));
  }
}

}  // namespace
}  // namespace tandem::smoother
