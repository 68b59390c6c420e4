// The same model smoothed two ways: on a drive with a noise-free IMU (the
// estimators assume tactical-grade noise) and consistent GNSS noise, the batch
// smoother's nodes equal the filter's RTS solution at the same epochs to a small
// fraction of their standard deviation, and their covariances agree.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "smoother_support.h"
#include "tandem/core/perturbation.h"
#include "tandem/geodesy/earth.h"
#include "tandem/smoother/batch.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

// Prior sensor errors: zero, or a calibration-like non-zero prior mean with a short correlation time
// (the Gauss-Markov mean of both estimators is the prior, so they must still agree); or zero and
// the NHC at a point away from the IMU (its lever-arm and rate terms are one model in both); or
// zero and ZUPT/ZARU (the drive starts with 20 s static and ends with a stop and 2 s static).
enum class Variant { kZero, kNonZeroMean, kNhcLever, kZupt };
class BatchVsRts : public ::testing::TestWithParam<Variant> {};

TEST_P(BatchVsRts, NoiseFreeImuDriveAgreesWithinAFractionOfSigma) {
  sim::Scenario scenario = testing::drive600(imu::ImuGrade::kTactical, 11);
  scenario.imu_errors.reset();  // exact increments
  auto simr = sim::simulate(scenario);
  ASSERT_TRUE(simr.ok());
  const sim::SimOutput& sim = simr.value();
  SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kTactical, true);
  ins::FullState start = testing::driveStart(sim);
  if (GetParam() == Variant::kNhcLever) {
    // Position-only GNSS so that the NHC carries weight; the point 0.8 m below the IMU, where the
    // simulated vehicle's NHC still holds to ~1 cm/s (its roll and pitch rates are small).
    so.use_velocity = false;
    so.nhc = true;
    so.nhc_std = Eigen::Vector2d(0.05, 0.08);
    so.nhc_p_b_c_b = Eigen::Vector3d(0.0, 0.0, 0.8);
  }
  // With GNSS velocity (as the Zero variant, measured 0.091 sigma); with position-only GNSS the two
  // agree to 0.22 sigma (roll), the weaker attitude observability of the NhcLever variant.
  if (GetParam() == Variant::kZupt) so.zupt = true;
  if (GetParam() == Variant::kNonZeroMean) {
    start.sensors.gyro_bias = Eigen::Vector3d(2.0, -1.5, 1.0) * units::kDegPerHourToRadPerSec;
    start.sensors.accel_bias = Eigen::Vector3d(0.3, -0.2, 0.4) * 1e-3 * 9.81;
    so.noise.corr_time = 300.0;
  }
  // The same data for both: no outlier decisions (with them the batch drops one
  // GNSS velocity epoch at chi2 = 23.8 > 21.1 that the filter's wider gate keeps,
  // and the two differ by up to 0.16 sigma around it).
  so.chi2_probability = 0.0;
  so.loss = RobustLoss::kNone;
  testing::Trajectory ekf_out, rts_out;
  const ekf::FilterRunSummary filter = testing::runFilterAndRts(sim, so, &ekf_out, &rts_out, start);
  const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, start, testing::initialCovariance(so.noise), so);
  ASSERT_TRUE(batch.stats.converged);
  if (GetParam() == Variant::kZupt) {
    // The same static epochs: the filter's accepted updates are the batch's factors, and the epochs the
    // noise-free IMU shows as static while cruising are the filter's rejections and the batch's dropped ones.
    std::printf("ZUPT/ZARU: filter %zu applied, %zu rejected; batch %zu factors, %zu dropped\n",
                filter.stats.zupt_updates, filter.stats.zupt_rejected, batch.stats.zupt_factors,
                batch.stats.zupt_dropped);
    EXPECT_GT(filter.stats.zupt_updates, 15u);
    EXPECT_EQ(batch.stats.zupt_factors, filter.stats.zupt_updates);
    EXPECT_EQ(batch.stats.zupt_dropped, filter.stats.zupt_rejected);
    // The window decides on its predicted initial values (not the filter's), the same epochs here.
    testing::Trajectory lagged, realtime;
    const WindowStats ws = runWindow(sim.imu_measured, sim.gnss, start, testing::initialCovariance(so.noise), so,
                                     testing::collectInto(lagged), testing::collectInto(realtime));
    ASSERT_TRUE(ws.failure.empty()) << ws.failure;
    std::printf("ZUPT/ZARU: window %zu factors, %zu dropped\n", ws.zupt_factors, ws.zupt_dropped);
    EXPECT_EQ(ws.zupt_factors, filter.stats.zupt_updates);
    EXPECT_EQ(ws.zupt_dropped, filter.stats.zupt_rejected);
  }
  std::map<std::int64_t, std::size_t> rts_at;
  for (std::size_t k = 0; k < rts_out.nav.size(); ++k) rts_at[rts_out.nav[k].t.ns()] = k;

  Eigen::Matrix<double, 9, 1> worst_norm = Eigen::Matrix<double, 9, 1>::Zero();
  Eigen::Matrix<double, 9, 1> worst_abs = Eigen::Matrix<double, 9, 1>::Zero();
  double ratio_lo = 1e9, ratio_hi = 0.0;
  std::size_t compared = 0;
  for (const NodeEstimate& n : batch.nodes) {
    const auto it = rts_at.find(n.t.ns());
    if (it == rts_at.end()) continue;
    const NavState& r = rts_out.nav[it->second];
    Eigen::Matrix<double, 9, 1> d;
    d.segment<3>(0) = geodesy::nedFromLlhExact(r.p_llh, n.state.nav.p_llh);
    d.segment<3>(3) = n.state.nav.v_eb_n - r.v_eb_n;
    d.segment<3>(6) = attitudeMinus(n.state.nav.q_n_b, r.q_n_b);
    const Eigen::Matrix<double, 9, 1> sigma = rts_out.var[it->second].cwiseSqrt();
    const Eigen::Matrix<double, 9, 1> sigma_b = n.P.diagonal().head<9>().cwiseSqrt();
    worst_norm = worst_norm.cwiseMax(d.cwiseAbs().cwiseQuotient(sigma));
    worst_abs = worst_abs.cwiseMax(d.cwiseAbs());
    for (int i = 0; i < 9; ++i) {
      ratio_lo = std::min(ratio_lo, sigma_b[i] / sigma[i]);
      ratio_hi = std::max(ratio_hi, sigma_b[i] / sigma[i]);
    }
    ++compared;
  }
  std::printf(
      "batch vs rts at %zu node epochs: max |difference| / sigma_rts: position %.3f %.3f %.3f, "
      "velocity "
      "%.3f %.3f %.3f, attitude %.3f %.3f %.3f; max |difference| %.2g m, %.2g m/s, %.2g rad; "
      "std ratio batch/rts in [%.3f, %.3f]\n",
      compared, worst_norm[0], worst_norm[1], worst_norm[2], worst_norm[3], worst_norm[4],
      worst_norm[5], worst_norm[6], worst_norm[7], worst_norm[8], worst_abs.head<3>().maxCoeff(),
      worst_abs.segment<3>(3).maxCoeff(), worst_abs.tail<3>().maxCoeff(), ratio_lo, ratio_hi);
  EXPECT_GT(compared, 590u);
  // The NHC variant runs with position-only GNSS: there the two agree to 0.2 sigma (roll, 1.2e-5 rad),
  // and so they do without any NHC, or with it only at the nodes (measured: 0.197 / 0.200 sigma) —
  // the extra 0.1 sigma comes with the weaker attitude observability of position-only GNSS, not
  // from the NHC factors or their lever arm.
  EXPECT_LT(worst_norm.maxCoeff(), GetParam() == Variant::kNhcLever ? 0.25 : 0.1);
  EXPECT_GT(ratio_lo, 0.98);
  EXPECT_LT(ratio_hi, 1.02);
}

INSTANTIATE_TEST_SUITE_P(Prior, BatchVsRts,
                         ::testing::Values(Variant::kZero, Variant::kNonZeroMean, Variant::kNhcLever, Variant::kZupt),
                         [](const ::testing::TestParamInfo<Variant>& i) {
                           switch (i.param) {
                             case Variant::kZero: return "Zero";
                             case Variant::kNonZeroMean: return "NonZeroMean";
                             case Variant::kNhcLever: return "NhcLever";
                             case Variant::kZupt: return "Zupt";
                           }
                           return "";
                         });

}  // namespace
}  // namespace tandem::smoother
