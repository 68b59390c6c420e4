#include "tandem/imu/imu_conversion.h"

#include <gtest/gtest.h>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"

namespace tandem::imu {
namespace {

TEST(IncrementsFromRates, TrapezoidIsExactForLinearRates) {
  // w(t) = a + b t integrates exactly with the trapezoid rule.
  std::vector<ImuRateSample> rates;
  const Eigen::Vector3d a(0.1, -0.2, 0.3), b(0.01, 0.02, -0.03);
  for (int k = 0; k <= 100; ++k) {
    const double t = 10.0 + 0.01 * k;
    rates.push_back({Timestamp::fromSeconds(t), a + b * t, 2.0 * a + b * t});
  }
  const ImuLog log = incrementsFromRates(rates);
  ASSERT_EQ(log.size(), 100u);
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double t1 = rates[k + 1].t.seconds(), t0 = rates[k].t.seconds();
    const Eigen::Vector3d exact = a * (t1 - t0) + 0.5 * b * (t1 * t1 - t0 * t0);
    EXPECT_LT((log[k].dtheta_b - exact).norm(), 1e-14);
    EXPECT_EQ(log[k].t, rates[k + 1].t);
    EXPECT_NEAR(log[k].dt, 0.01, 1e-15);
  }
}

TEST(IncrementsFromRates, FewerThanTwoSamplesGiveNothing) {
  EXPECT_TRUE(incrementsFromRates({}).empty());
  EXPECT_TRUE(incrementsFromRates({ImuRateSample{}}).empty());
}

TEST(MedianSampleInterval, IgnoresGapsAndJitter) {
  ImuLog log;
  std::int64_t t_ns = 0;
  for (int k = 0; k < 101; ++k) {
    t_ns += k == 50 ? 1'000'000'000 : (k % 2 == 0 ? 4'900'000 : 5'100'000);  // 200 Hz with jitter, one 1 s gap
    ImuSample s;
    s.t = Timestamp::fromNanoseconds(t_ns);
    log.push_back(s);
  }
  EXPECT_NEAR(medianSampleInterval(log), 0.005, 0.0001 + 1e-12);
  EXPECT_EQ(medianSampleInterval(ImuLog(log.begin(), log.begin() + 1)), 0.0);
}

TEST(RotateToBody, AppliesMountingRotation) {
  ImuLog log(1);
  log[0].dtheta_b = Eigen::Vector3d(1, 0, 0);
  log[0].dv_b = Eigen::Vector3d(0, 0, 1);
  // Sensor x backward, z up: roll 180, yaw 180 (drive_0708 nominal mounting).
  const Eigen::Quaterniond q_b_s = quatFromEuler(Eigen::Vector3d(units::kPi, 0.0, units::kPi));
  rotateToBody(q_b_s, log);
  EXPECT_LT((log[0].dtheta_b - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((log[0].dv_b - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
}

TEST(SplitSample, PartsAddUpAndKeepTimes) {
  ImuSample s;
  s.t = Timestamp::fromSeconds(100.01);
  s.dt = 0.01;
  s.dtheta_b = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  s.dv_b = Eigen::Vector3d(0.1, 0.2, 0.098);
  const auto [first, second] = splitSample(s, Timestamp::fromSeconds(100.0025));
  EXPECT_EQ(first.t, Timestamp::fromSeconds(100.0025));
  EXPECT_EQ(second.t, s.t);
  EXPECT_NEAR(first.dt, 0.0025, 1e-15);
  EXPECT_NEAR(first.dt + second.dt, s.dt, 1e-15);
  EXPECT_LT((first.dtheta_b + second.dtheta_b - s.dtheta_b).norm(), 1e-18);
  EXPECT_LT((first.dv_b - 0.25 * s.dv_b).norm(), 1e-15);
}

TEST(ShiftTime, AddsOffset) {
  ImuLog log(2);
  log[0].t = Timestamp::fromSeconds(1.0);
  log[1].t = Timestamp::fromSeconds(1.01);
  shiftTime(-0.125, log);
  EXPECT_EQ(log[0].t, Timestamp::fromSeconds(0.875));
  EXPECT_EQ(log[1].t, Timestamp::fromSeconds(0.885));
}

}  // namespace
}  // namespace tandem::imu
