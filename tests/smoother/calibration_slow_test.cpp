// Batch self-calibration Monte Carlo (LABELS slow): 20 seeds per grade of
// calibration_support.h's cases (time offsets -0.3..0.3 s, lever-arm errors up
// to 2 m): >= 90 % of the components inside 3 sigma, the errors tabulated
// (RMS, largest, normalized RMS per component).
#include <gtest/gtest.h>

#include <cstdio>

#include "calibration_support.h"

namespace tandem::testing {
namespace {

class BatchCalibrationMonteCarlo : public ::testing::TestWithParam<imu::ImuGrade> {};

TEST_P(BatchCalibrationMonteCarlo, TwentySeedsInsideThreeSigma) {
  constexpr int kSeeds = 20;
  Eigen::Vector4d sum_sq = Eigen::Vector4d::Zero(), worst = Eigen::Vector4d::Zero(),
                  nees_sum = Eigen::Vector4d::Zero(), sigma_sum = Eigen::Vector4d::Zero();
  int inside = 0, total = 0;
  for (std::uint64_t seed = 101; seed < 101 + kSeeds; ++seed) {
    const CalibrationCase c = calibrationCase(GetParam(), seed);
    const CalibrationOutcome o = runCalibration(c);
    ASSERT_TRUE(o.ok) << "seed " << seed;
    std::printf("seed %3llu d %+.3f s | dt error %+.2e s (sigma %.2e) | lever error [%+.3f %+.3f %+.3f] m "
                "(sigma [%.3f %.3f %.3f]) | %d passes %.1f s\n",
                static_cast<unsigned long long>(seed), c.time_offset_s, o.error[3], o.sigma[3], o.error[0],
                o.error[1], o.error[2], o.sigma[0], o.sigma[1], o.sigma[2], o.passes, o.seconds);
    for (int k = 0; k < 4; ++k) {
      inside += std::abs(o.error[k]) <= 3.0 * o.sigma[k] ? 1 : 0;
      ++total;
      sum_sq[k] += o.error[k] * o.error[k];
      worst[k] = std::max(worst[k], std::abs(o.error[k]));
      nees_sum[k] += o.error[k] * o.error[k] / (o.sigma[k] * o.sigma[k]);
      sigma_sum[k] += o.sigma[k];
    }
  }
  const char* names[4] = {"lever x [m]", "lever y [m]", "lever z [m]", "time offset [s]"};
  std::printf("grade %d, %d seeds: component | RMS error | largest | mean sigma | normalized RMS\n",
              static_cast<int>(GetParam()), kSeeds);
  for (int k = 0; k < 4; ++k) {
    std::printf("  %-16s | %.2e | %.2e | %.2e | %.2f\n", names[k], std::sqrt(sum_sq[k] / kSeeds), worst[k],
                sigma_sum[k] / kSeeds, std::sqrt(nees_sum[k] / kSeeds));
  }
  std::printf("inside 3 sigma: %d of %d components\n", inside, total);
  EXPECT_GE(inside, 0.9 * total);
}

INSTANTIATE_TEST_SUITE_P(Grades, BatchCalibrationMonteCarlo,
                         ::testing::Values(imu::ImuGrade::kAutomotive, imu::ImuGrade::kConsumer),
                         [](const ::testing::TestParamInfo<imu::ImuGrade>& info) {
                           return info.param == imu::ImuGrade::kAutomotive ? "Automotive" : "Consumer";
                         });

}  // namespace
}  // namespace tandem::testing
