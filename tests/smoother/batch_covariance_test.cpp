// On short drives: the batch covariance two ways (ceres::Covariance, SPARSE_QR,
// against the chain's block-tridiagonal information recursion); the node
// schedule and the IMU-rate output count; robust GNSS with injected outliers
// (batch chi-square drop / re-weight, window innovation gate), counts checked.
#include <gtest/gtest.h>

#include <cstdio>

#include "smoother_support.h"
#include "tandem/geodesy/earth.h"
#include "tandem/sim/gnss_sim.h"
#include "tandem/smoother/batch.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

sim::SimOutput shortDrive() {
  sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 3);
  s.segments = {sim::staticFor(5), sim::accelerateTo(10, 5),
                sim::cruise(10),   sim::turn(units::degToRad(90), 6),
                sim::cruise(15),   sim::stop(5)};
  s.gnss.outages = {{20.0, 32.5}};
  auto r = sim::simulate(s);
  TANDEM_ASSERT(r.ok(), "shortDrive");
  return std::move(r).value();
}

TEST(BatchCovariance, ChainRecursionEqualsCeresCovariance) {
  const sim::SimOutput sim = shortDrive();
  SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  so.covariance = CovarianceMethod::kCeres;
  const BatchResult ceres_run = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                         testing::initialCovariance(so.noise), so);
  so.covariance = CovarianceMethod::kChain;
  const BatchResult chain_run = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                         testing::initialCovariance(so.noise), so);
  ASSERT_EQ(ceres_run.stats.covariance_method, "ceres");
  ASSERT_EQ(chain_run.stats.covariance_method, "chain");
  ASSERT_EQ(ceres_run.nodes.size(), chain_run.nodes.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < ceres_run.nodes.size(); ++k) {
    const ekf::StateMatrix& A = ceres_run.nodes[k].P;
    const ekf::StateMatrix& B = chain_run.nodes[k].P;
    // Relative to the std of the row and column: (A - B)_ij / sqrt(A_ii A_jj).
    const ekf::StateVector s = A.diagonal().cwiseSqrt();
    const ekf::StateMatrix rel = (A - B).cwiseQuotient(s * s.transpose());
    worst = std::max(worst, rel.cwiseAbs().maxCoeff());
  }
  std::printf(
      "batch covariance, ceres::Covariance vs chain recursion over %zu nodes: worst difference "
      "%.2g of "
      "sigma_i sigma_j (ceres %.3f s, chain %.3f s)\n",
      ceres_run.nodes.size(), worst, ceres_run.stats.covariance_s, chain_run.stats.covariance_s);
  EXPECT_LT(worst, 1e-6);
}

TEST(BatchSchedule, NodesAtGnssEpochsAndEverySpacingInGaps) {
  const sim::SimOutput sim = shortDrive();
  SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  so.outage_node_spacing_s = 2.0;
  const BatchResult r = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                 testing::initialCovariance(so.noise), so);
  EXPECT_EQ(r.stats.gnss_nodes, sim.gnss.size());
  // The 12.5 s gap (epochs 20..32 withheld: 19 -> 33 s) gets nodes at 21, 23, ..., 31 s.
  std::size_t in_gap = 0;
  for (const NodeEstimate& n : r.nodes) {
    const double t = secondsBetween(sim.truth.front().t, n.t);
    if (t > 19.5 && t < 32.5) ++in_gap;
  }
  EXPECT_EQ(in_gap, 6u);
  std::size_t rows = 0;
  emitBatchOutput(r, [&](const ins::FullState&, const ekf::StateMatrix&) { ++rows; });
  EXPECT_EQ(rows, sim.imu_measured.size());
}

// GNSS outliers (5 m, 15 % of the epochs): the batch's chi-square test drops
// exactly them, the window rejects or drops them, and both stay accurate.
TEST(RobustGnss, OutliersAreDroppedAndCounted) {
  sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 5);
  s.segments = {sim::staticFor(5), sim::accelerateTo(10, 5), sim::cruise(30),
                sim::turn(units::degToRad(90), 6), sim::cruise(40)};
  s.gnss.outages.clear();
  s.gnss.outlier_probability = 0.15;
  s.gnss.outlier_magnitude = 5.0;
  auto r = sim::simulate(s);
  ASSERT_TRUE(r.ok());
  const sim::SimOutput& sim = r.value();
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < sim.gnss.size(); ++k) {
    const Eigen::Vector3d p_a =
        geodesy::llhPlusNed(sim.gnss_truth[k].p_llh, sim.gnss_truth[k].q_n_b * s.gnss.p_b_a_b);
    outliers += geodesy::nedFromLlhDelta(p_a, sim.gnss[k].p_llh).head<2>().norm() > 1.0 ? 1 : 0;
  }
  const SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                     testing::initialCovariance(so.noise), so);
  std::vector<NavState> b, w;
  emitBatchOutput(batch,
                  [&](const ins::FullState& x, const ekf::StateMatrix&) { b.push_back(x.nav); });
  const WindowStats ws = runWindow(
      sim.imu_measured, sim.gnss, testing::driveStart(sim), testing::initialCovariance(so.noise),
      so, [&](const ins::FullState& x, const ekf::StateMatrix&) { w.push_back(x.nav); },
      [](const ins::FullState&, const ekf::StateMatrix&) {});
  const OutlierCounts& bo = batch.stats.outliers;
  const OutlierCounts& wo = ws.outliers;
  const double b_err =
      eval::summarize(eval::compareToReference(b, sim.truth).errors).horizontal_max;
  const double w_err =
      eval::summarize(eval::compareToReference(w, sim.truth).errors).horizontal_max;
  std::printf(
      "%zu GNSS epochs, %zu outliers of 5 m: batch dropped %zu position epochs (max horizontal "
      "error %.3f m); "
      "window: %zu rejected by the innovation gate, %zu dropped after the solve (max error %.3f "
      "m)\n",
      sim.gnss.size(), outliers, bo.position_dropped, b_err, wo.position_gated, wo.position_dropped,
      w_err);
  EXPECT_GT(outliers, 5u);
  EXPECT_EQ(bo.position_dropped, outliers);
  EXPECT_EQ(wo.position_gated + wo.position_dropped, outliers);
  EXPECT_LT(b_err, 0.2);
  EXPECT_LT(w_err, 0.3);

  // Cauchy loss and re-weighting onto the gate instead of dropping.
  SmootherOptions soft = so;
  soft.loss = RobustLoss::kCauchy;
  soft.outlier_action = OutlierAction::kReweight;
  const BatchResult rw = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                  testing::initialCovariance(so.noise), soft);
  std::vector<NavState> c;
  emitBatchOutput(rw,
                  [&](const ins::FullState& x, const ekf::StateMatrix&) { c.push_back(x.nav); });
  const double c_err =
      eval::summarize(eval::compareToReference(c, sim.truth).errors).horizontal_max;
  std::printf(
      "batch with a Cauchy loss and re-weighting: %zu position epochs re-weighted, max error %.3f "
      "m\n",
      rw.stats.outliers.position_reweighted, c_err);
  EXPECT_EQ(rw.stats.outliers.position_reweighted, outliers);
  EXPECT_LT(c_err, 0.3);
}

// A non-finite IMU sample (e.g. a corrupt record given to the library directly): the smoothers stop
// with a failure that names the node, instead of Ceres' CHECK abort (issue 13, item 2).
TEST(SmootherHealth, ANonFiniteStateIsAFailureNotAnAbort) {
  sim::SimOutput sim = shortDrive();
  const std::size_t k = sim.imu_measured.size() / 2;
  sim.imu_measured[k].dv_b.x() = 1e300 * 1e300;  // inf
  const SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                     testing::initialCovariance(so.noise), so);
  EXPECT_NE(batch.stats.failure.find("is not finite"), std::string::npos) << batch.stats.failure;
  std::size_t non_finite_rows = 0;
  const WindowStats ws = runWindow(
      sim.imu_measured, sim.gnss, testing::driveStart(sim), testing::initialCovariance(so.noise), so,
      [&](const ins::FullState& x, const ekf::StateMatrix&) { non_finite_rows += ekf::isFinite(x) ? 0 : 1; },
      [](const ins::FullState&, const ekf::StateMatrix&) {});
  EXPECT_NE(ws.failure.find("is not finite"), std::string::npos) << ws.failure;
  EXPECT_EQ(non_finite_rows, 0u) << "the lagged stream stops before a broken node";
  // The same drive without the corrupt sample has no failure.
  sim.imu_measured[k].dv_b.x() = 0.0;
  const BatchResult fine = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                    testing::initialCovariance(so.noise), so);
  EXPECT_TRUE(fine.stats.failure.empty()) << fine.stats.failure;
}

}  // namespace
}  // namespace tandem::smoother
