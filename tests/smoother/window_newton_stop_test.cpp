// The window's Newton decrement test (SmootherOptions::window_newton_stop, ChainGraph::solve):
// the forward sweep's decrement against the dense b^T H^-1 b, its covariance against
// lastNodeCovariance, and the window's outputs with and without the test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "smoother_support.h"
#include "tandem/smoother/chain_graph.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

using factors::kNodeDim;
using factors::NodeMatrix;
using factors::NodeVector;
constexpr double kHalfPi = 1.5707963267948966;

ChainInformation randomChain(std::size_t n, unsigned seed) {
  ChainInformation info;
  std::srand(seed);
  for (std::size_t k = 0; k < n; ++k) {
    const NodeMatrix A = NodeMatrix::Random();
    info.diagonal.push_back(A * A.transpose() + 30.0 * NodeMatrix::Identity());
    info.gradient.push_back(NodeVector::Random());
    if (k + 1 < n) info.upper.push_back(NodeMatrix::Random());
  }
  return info;
}

Eigen::MatrixXd denseInformation(const ChainInformation& info) {
  const int n = static_cast<int>(info.diagonal.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n * kNodeDim, n * kNodeDim);
  for (int k = 0; k < n; ++k) {
    H.block<kNodeDim, kNodeDim>(k * kNodeDim, k * kNodeDim) = info.diagonal[static_cast<std::size_t>(k)];
    if (k + 1 < n) {
      H.block<kNodeDim, kNodeDim>(k * kNodeDim, (k + 1) * kNodeDim) = info.upper[static_cast<std::size_t>(k)];
      H.block<kNodeDim, kNodeDim>((k + 1) * kNodeDim, k * kNodeDim) =
          info.upper[static_cast<std::size_t>(k)].transpose();
    }
  }
  return H;
}

TEST(ForwardSweep, DecrementIsTheDenseNewtonDecrement) {
  for (const std::size_t n : {1u, 2u, 7u}) {
    const ChainInformation info = randomChain(n, 11 + static_cast<unsigned>(n));
    Eigen::VectorXd b(static_cast<int>(n) * kNodeDim);
    for (std::size_t k = 0; k < n; ++k) b.segment<kNodeDim>(static_cast<int>(k) * kNodeDim) = info.gradient[k];
    const Eigen::MatrixXd H = denseInformation(info);
    const double dense = b.dot(H.ldlt().solve(b));
    const ForwardSweep f = forwardSweep(info);
    EXPECT_TRUE(f.ok);
    EXPECT_NEAR(f.decrement, dense, 1e-10 * dense) << n << " nodes";
    // Its covariance is lastNodeCovariance's, bit for bit, and the last marginal of the
    // forward/backward recursion (chainCovariances).
    bool ok_sweep = true, ok_last = true;
    const NodeMatrix cov = covarianceOf(f, &ok_sweep);
    EXPECT_TRUE(cov == lastNodeCovariance(info, &ok_last)) << n << " nodes";
    EXPECT_EQ(ok_sweep, ok_last);
    const NodeMatrix recursion = chainCovariances(info).back();
    EXPECT_LT((cov - recursion).norm(), 1e-12 * recursion.norm()) << n << " nodes";
  }
}

TEST(ForwardSweep, ANodeNotPositiveDefiniteIsReportedAsLastNodeCovarianceDoes) {
  ChainInformation info = randomChain(6, 3);
  info.diagonal[2] = -NodeMatrix::Identity();
  const ForwardSweep f = forwardSweep(info);
  EXPECT_FALSE(f.ok);
  bool ok_sweep = true, ok_last = true;
  EXPECT_TRUE(covarianceOf(f, &ok_sweep) == lastNodeCovariance(info, &ok_last));
  EXPECT_EQ(ok_sweep, ok_last);
  EXPECT_TRUE(std::isfinite(f.decrement));
}

// The test ends most solves one factorization early and changes the outputs by a small part of
// their sigma (both stop where the next step gains less than the tolerance; the values differ by
// the steps the two tests take or not).
TEST(WindowNewtonStop, EndsMostSolvesAndKeepsTheOutputs) {
  sim::Scenario sc = testing::drive600(imu::ImuGrade::kAutomotive, 7);
  sc.segments = {sim::staticFor(5),       sim::accelerateTo(10, 5), sim::cruise(20),
                 sim::turn(kHalfPi, 10),  sim::cruise(30),          sim::turn(-kHalfPi, 10),
                 sim::cruise(20),         sim::stop(5)};
  const auto sim = sim::simulate(sc);
  ASSERT_TRUE(sim.ok());
  SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  testing::Trajectory lag0, rt0, lag1, rt1;
  so.window_newton_stop = false;
  const WindowStats s0 = runWindow(sim.value().imu_measured, sim.value().gnss, testing::driveStart(sim.value()),
                                   testing::initialCovariance(so.noise), so, testing::collectInto(lag0),
                                   testing::collectInto(rt0));
  so.window_newton_stop = true;
  const WindowStats s1 = runWindow(sim.value().imu_measured, sim.value().gnss, testing::driveStart(sim.value()),
                                   testing::initialCovariance(so.noise), so, testing::collectInto(lag1),
                                   testing::collectInto(rt1));
  ASSERT_TRUE(s0.failure.empty() && s1.failure.empty()) << s0.failure << s1.failure;
  ASSERT_EQ(lag0.nav.size(), lag1.nav.size());
  ASSERT_EQ(rt0.nav.size(), rt1.nav.size());
  EXPECT_EQ(s0.newton_stops, 0u);
  const double lagged = testing::maxNormalizedHorizontal(lag0, lag1);
  const double causal = testing::maxNormalizedHorizontal(rt0, rt1);
  std::printf("solves %zu / %zu, %zu ended by the test; max horizontal difference / sigma: lagged %.2g, causal %.2g\n",
              s0.solves, s1.solves, s1.newton_stops, lagged, causal);
  EXPECT_GT(s1.newton_stops, s1.solves / 2);
  EXPECT_LT(lagged, 0.05);
  EXPECT_LT(causal, 0.05);
}

}  // namespace
}  // namespace tandem::smoother
