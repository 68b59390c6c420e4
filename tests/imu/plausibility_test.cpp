#include "tandem/imu/plausibility.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace tandem::imu {
namespace {

// A level, slowly turning 100 Hz log with gyro spikes above 2000 deg/s at three samples and an accel
// spike above 16 g at one; `n` below and above the size from which the rate statistics run on a
// second thread (plausibility.cpp) give the same report.
ImuLog spikyLog(std::size_t n) {
  ImuLog log(n);
  const double dt = 0.01;
  for (std::size_t k = 0; k < n; ++k) {
    log[k].t = Timestamp::fromNanoseconds(static_cast<std::int64_t>(k + 1) * 10'000'000);
    log[k].dt = dt;
    log[k].dtheta_b = Eigen::Vector3d(0.0, 0.0, 0.1 * dt * static_cast<double>(k % 7));
    log[k].dv_b = Eigen::Vector3d(0.0, 0.0, -9.81 * dt);
  }
  for (const std::size_t k : {n / 3, n / 2, n - 2}) log[k].dtheta_b.x() = 40.0 * dt;  // 40 rad/s
  log[n / 4].dv_b.x() = 200.0 * dt;                                                 // 200 m/s^2
  return log;
}

TEST(Plausibility, SpikesAreCountedWithTheirFirstTimeForShortAndLongLogs) {
  for (const std::size_t n : {std::size_t{2000}, std::size_t{100'000}}) {
    const ImuLog log = spikyLog(n);
    const PlausibilityReport r = checkPlausibility(log, 100.0, "imu.txt");
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_NEAR(r.median_force, 9.81, 1e-9) << n;
    EXPECT_NEAR(r.median_dt, 0.01, 1e-15) << n;
    EXPECT_NEAR(r.p99_rate, 0.6, 1e-9) << n;  // the slow turn's largest rate: 3 spikes are under 1 %
    ASSERT_EQ(r.warnings.size(), 2u) << n;
    char first_gyro[32], first_accel[32];
    std::snprintf(first_gyro, sizeof first_gyro, "%.6f", log[n / 3].t.seconds());
    std::snprintf(first_accel, sizeof first_accel, "%.6f", log[n / 4].t.seconds());
    EXPECT_NE(r.warnings[0].find("imu.txt: 3 samples above 2000 deg/s"), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[0].find(std::string("the first at t = ") + first_gyro), std::string::npos) << r.warnings[0];
    EXPECT_NE(r.warnings[1].find("imu.txt: 1 samples above 16 g"), std::string::npos) << r.warnings[1];
    EXPECT_NE(r.warnings[1].find(std::string("the first at t = ") + first_accel), std::string::npos) << r.warnings[1];
  }
}

}  // namespace
}  // namespace tandem::imu
