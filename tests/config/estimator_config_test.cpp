// The ekf: section: the NHC std as one number for both components or as
// [lateral, vertical], and a wrong length as a file:line error.
#include <gtest/gtest.h>

#include "../io/io_test_support.h"
#include "tandem/config/config.h"

namespace tandem::config {
namespace {

using io::testing::TempDir;

Result<EkfConfig> ekfFrom(const TempDir& dir, const std::string& ekf_section) {
  const std::string path = dir.write("config.yaml", "imu: {file: imu.txt, rate_hz: 100}\n" + ekf_section);
  const Result<RunConfig> run = loadRunConfig(path);
  if (!run.ok()) return run.error();
  return run.value().ekf;
}

TEST(EkfConfigNhc, OneStdForBothOrLateralAndVertical) {
  const TempDir dir;
  const Result<EkfConfig> both = ekfFrom(dir, "ekf: {nhc: true, nhc_std_m_s: 0.2}\n");
  ASSERT_TRUE(both.ok()) << both.error().message;
  EXPECT_TRUE(both.value().nhc);
  EXPECT_EQ(both.value().nhc_std, Eigen::Vector2d(0.2, 0.2));
  const Result<EkfConfig> split = ekfFrom(dir, "ekf: {nhc: true, nhc_std_m_s: [0.2, 0.5]}\n");
  ASSERT_TRUE(split.ok()) << split.error().message;
  EXPECT_EQ(split.value().nhc_std, Eigen::Vector2d(0.2, 0.5));
  const Result<EkfConfig> fallback = ekfFrom(dir, "ekf: {nhc: true}\n");
  ASSERT_TRUE(fallback.ok()) << fallback.error().message;
  EXPECT_EQ(fallback.value().nhc_std, Eigen::Vector2d(0.1, 0.1));
  EXPECT_EQ(fallback.value().nhc_p_b_c_b, Eigen::Vector3d::Zero());  // at the IMU
  const Result<EkfConfig> lever = ekfFrom(dir, "ekf: {nhc: true, nhc_lever_arm_m: [1.2, 0, 0.65]}\n");
  ASSERT_TRUE(lever.ok()) << lever.error().message;
  EXPECT_EQ(lever.value().nhc_p_b_c_b, Eigen::Vector3d(1.2, 0.0, 0.65));
}

TEST(EkfConfigNhc, WrongLengthOrSignIsAFileLineError) {
  const TempDir dir;
  EXPECT_ERROR_HAS(ekfFrom(dir, "ekf:\n  nhc_std_m_s: [0.2, 0.5, 0.1]\n"), "config.yaml:3:",
                   "ekf.nhc_std_m_s: expected a number or a sequence of 2 numbers, found 3 elements");
  EXPECT_ERROR_HAS(ekfFrom(dir, "ekf:\n  nhc_std_m_s: [0.2, -0.5]\n"), "config.yaml:3:",
                   "ekf.nhc_std_m_s[1]");
  EXPECT_ERROR_HAS(ekfFrom(dir, "ekf:\n  nhc_lever_arm_m: 0.5\n"), "config.yaml:3:",
                   "ekf.nhc_lever_arm_m: expected a sequence of 3 numbers");
}

}  // namespace
}  // namespace tandem::config
