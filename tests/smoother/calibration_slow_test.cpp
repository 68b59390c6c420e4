// Self-calibration Monte Carlo (LABELS slow): 20 seeds per grade of calibration_support.h's cases
// (time offsets -0.3..0.3 s, lever-arm errors up to 2 m), the batch and the filter's calibration
// states on the same drives: >= 90 % of the components inside 3 sigma for each, the errors
// tabulated (RMS, largest, normalized RMS per component), the filter's NEES at the end of the
// drive over [position, velocity, attitude, lever arm, time offset] inside two-sided chi-square
// bounds, filter and batch agreeing within the larger sigma, and the bridging of the two 60 s
// outages with the estimates within 10 % of the same estimator given the true values.
#include <gtest/gtest.h>

#include <cstdio>

#include "calibration_support.h"
#include "tandem/core/chi2.h"

namespace tandem::testing {
namespace {

struct ComponentTable {
  Eigen::Vector4d sum_sq = Eigen::Vector4d::Zero(), worst = Eigen::Vector4d::Zero(),
                  nees_sum = Eigen::Vector4d::Zero(), sigma_sum = Eigen::Vector4d::Zero();
  int inside = 0, total = 0;
  void add(const CalibrationOutcome& o) {
    for (int k = 0; k < 4; ++k) {
      inside += std::abs(o.error[k]) <= 3.0 * o.sigma[k] ? 1 : 0;
      ++total;
      sum_sq[k] += o.error[k] * o.error[k];
      worst[k] = std::max(worst[k], std::abs(o.error[k]));
      nees_sum[k] += o.error[k] * o.error[k] / (o.sigma[k] * o.sigma[k]);
      sigma_sum[k] += o.sigma[k];
    }
  }
  void print(const char* who, int seeds) const {
    const char* names[4] = {"lever x [m]", "lever y [m]", "lever z [m]", "time offset [s]"};
    std::printf("%s, %d seeds: component | RMS error | largest | mean sigma | normalized RMS\n", who, seeds);
    for (int k = 0; k < 4; ++k) {
      std::printf("  %-16s | %.2e | %.2e | %.2e | %.2f\n", names[k], std::sqrt(sum_sq[k] / seeds), worst[k],
                  sigma_sum[k] / seeds, std::sqrt(nees_sum[k] / seeds));
    }
    std::printf("  inside 3 sigma: %d of %d components\n", inside, total);
  }
};

class CalibrationMonteCarlo : public ::testing::TestWithParam<imu::ImuGrade> {};

TEST_P(CalibrationMonteCarlo, TwentySeedsBatchAndFilter) {
  constexpr int kSeeds = 20;
  ComponentTable batch, filter;
  double nees_sum = 0.0, nees_nav = 0.0, nees_cal = 0.0;
  int agree = 0, compared = 0;
  double bridge[4] = {0, 0, 0, 0};  // batch calibrated, batch true, ekf calibrated, ekf true
  for (std::uint64_t seed = 101; seed < 101 + kSeeds; ++seed) {
    const CalibrationCase c = calibrationCase(GetParam(), seed);
    const sim::SimOutput sim = calibrationDrive(c);
    const Eigen::Vector3d lever_true = drive600(c.grade, c.seed).gnss.p_b_a_b;
    const Eigen::Vector3d lever0 = lever_true + c.lever_error_m;
    std::vector<NavState> t_batch, t_batch_true, t_ekf, t_ekf_true;
    const CalibrationOutcome b = runCalibration(sim, c, 0.0, lever0, true, &t_batch);
    const FilterCalibrationOutcome f = runFilterCalibration(sim, c, 0.0, lever0, true, &t_ekf);
    ASSERT_TRUE(b.ok && f.ok) << "seed " << seed;
    ASSERT_TRUE(runCalibration(sim, c, c.time_offset_s, lever_true, false, &t_batch_true).ok);
    ASSERT_TRUE(runFilterCalibration(sim, c, c.time_offset_s, lever_true, false, &t_ekf_true).ok);
    const double br[4] = {outageBridging(t_batch, sim), outageBridging(t_batch_true, sim), outageBridging(t_ekf, sim),
                          outageBridging(t_ekf_true, sim)};
    for (int k = 0; k < 4; ++k) bridge[k] += br[k] / kSeeds;
    batch.add(b);
    filter.add(f);
    nees_sum += f.nees;
    nees_nav += f.nees_nav;
    nees_cal += f.nees_cal;
    for (int k = 0; k < 4; ++k) {
      agree += std::abs(f.estimate[k] - b.estimate[k]) <= std::max(f.sigma[k], b.sigma[k]) ? 1 : 0;
      ++compared;
    }
    std::printf("seed %3llu d %+.3f s | batch dt %+.2e (%.1e) lever [%+.3f %+.3f %+.3f] | ekf dt %+.2e (%.1e) lever "
                "[%+.3f %+.3f %+.3f] NEES %.1f | bridging batch %.3f/%.3f ekf %.2f/%.2f m (estimated/true) | %.1f s "
                "%.1f s\n",
                static_cast<unsigned long long>(seed), c.time_offset_s, b.error[3], b.sigma[3], b.error[0], b.error[1],
                b.error[2], f.error[3], f.sigma[3], f.error[0], f.error[1], f.error[2], f.nees, br[0], br[1], br[2],
                br[3], b.seconds, f.seconds);
  }
  std::printf("grade %d\n", static_cast<int>(GetParam()));
  batch.print("batch", kSeeds);
  filter.print("ekf (calibration states, at the end of the drive)", kSeeds);
  // The mean of 20 NEES(13): 20 * mean ~ chi-square(260); two-sided 99 %.
  const double lo = chi2Quantile(0.005, 13 * kSeeds) / kSeeds, hi = chi2Quantile(0.995, 13 * kSeeds) / kSeeds;
  std::printf("ekf NEES at the end: mean %.2f (13 dof, 99 %% bounds [%.2f, %.2f]); nav %.2f (9), calibration %.2f (4)\n",
              nees_sum / kSeeds, lo, hi, nees_nav / kSeeds, nees_cal / kSeeds);
  std::printf("ekf and batch within the larger sigma: %d of %d components\n", agree, compared);
  std::printf("bridging (mean over seeds of the outage RMS): batch %.3f vs %.3f with the true values (%.3f), ekf %.3f vs "
              "%.3f (%.3f)\n",
              bridge[0], bridge[1], bridge[0] / bridge[1], bridge[2], bridge[3], bridge[2] / bridge[3]);
  EXPECT_GE(batch.inside, 0.9 * batch.total);
  EXPECT_GE(filter.inside, 0.9 * filter.total);
  EXPECT_GT(nees_sum / kSeeds, lo);
  EXPECT_LT(nees_sum / kSeeds, hi);
  EXPECT_GE(agree, 0.9 * compared);
  EXPECT_LE(bridge[0], 1.10 * bridge[1]);
  EXPECT_LE(bridge[2], 1.10 * bridge[3]);
}

INSTANTIATE_TEST_SUITE_P(Grades, CalibrationMonteCarlo,
                         ::testing::Values(imu::ImuGrade::kAutomotive, imu::ImuGrade::kConsumer),
                         [](const ::testing::TestParamInfo<imu::ImuGrade>& info) {
                           return info.param == imu::ImuGrade::kAutomotive ? "Automotive" : "Consumer";
                         });

}  // namespace
}  // namespace tandem::testing
