// RecentIncrements: the newest-first window mean against a direct sum, the span it keeps, and a
// 0.1 s window at 1 kHz (the filter's old 64-step ring covered only 64 ms of it).
#include "tandem/ins/recent_increments.h"

#include <gtest/gtest.h>

#include <vector>

namespace tandem::ins {
namespace {

imu::ImuSample step(int k, double dt) {
  imu::ImuSample s;
  s.dt = dt;
  s.t = Timestamp::fromNanoseconds(static_cast<std::int64_t>(k) * 1'000'000);
  s.dtheta_b = Eigen::Vector3d(0.001 * k, -0.002, 0.0005 * (k % 7)) * dt;
  s.dv_b = Eigen::Vector3d(0.1, 0.01 * k, -9.8) * dt;
  return s;
}

TEST(RecentIncrements, NewestFirstMeanOverTheWindow) {
  RecentIncrements recent(0.1);
  std::vector<imu::ImuSample> all;
  for (int k = 1; k <= 1000; ++k) {  // 1 kHz, 1 s
    all.push_back(step(k, 0.001));
    recent.add(all.back());
  }
  for (double window : {0.0005, 0.02, 0.1}) {
    Eigen::Vector3d sum_w = Eigen::Vector3d::Zero(), sum_f = Eigen::Vector3d::Zero();
    double t = 0.0;
    for (auto it = all.rbegin(); it != all.rend() && t < window; ++it) {
      sum_w += it->dtheta_b;
      sum_f += it->dv_b;
      t += it->dt;
    }
    const WindowMean w = recent.meanRate(window);
    const WindowMean f = recent.meanSpecificForce(window);
    EXPECT_EQ(w.duration, t) << window;
    EXPECT_EQ(w.mean, Eigen::Vector3d(sum_w / t)) << window;
    EXPECT_EQ(f.mean, Eigen::Vector3d(sum_f / t)) << window;
  }
  EXPECT_NEAR(recent.meanSpecificForce(0.1).duration, 0.1, 1e-12);  // the whole 0.1 s at 1 kHz
  // Longer than the span kept: what is held, at least the span.
  const double held = recent.meanRate(10.0).duration;
  EXPECT_GE(held, 0.1 - 1e-12);
  EXPECT_LT(held, 0.1 + 0.0011);
}

TEST(RecentIncrements, NothingYetAndShortLogs) {
  RecentIncrements recent(0.02);
  EXPECT_EQ(recent.meanRate(0.02).duration, 0.0);
  EXPECT_EQ(recent.meanRate(0.02).mean, Eigen::Vector3d::Zero());
  recent.add(step(1, 0.005));
  EXPECT_EQ(recent.meanRate(0.02).duration, 0.005);
  NewestFirstWindow w(0.01);
  EXPECT_FALSE(w.add(Eigen::Vector3d::Ones() * 0.005, 0.005));
  EXPECT_TRUE(w.add(Eigen::Vector3d::Ones() * 0.015, 0.005));
  EXPECT_TRUE(w.add(Eigen::Vector3d::Ones() * 100.0, 0.005));  // covered: ignored
  EXPECT_EQ(w.mean().mean, Eigen::Vector3d::Ones() * 2.0);
}

}  // namespace
}  // namespace tandem::ins
