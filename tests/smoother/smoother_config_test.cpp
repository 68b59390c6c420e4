// The `smoother:` section of a run config: every key, the defaults, and
// file:line errors for bad values.
#include "tandem/config/config.h"

#include <gtest/gtest.h>

#include "../io/io_test_support.h"

namespace tandem::config {
namespace {

using io::testing::TempDir;

TEST(SmootherConfig, AllKeys) {
  TempDir dir;
  const std::string path = dir.write("run.yaml", R"(imu: {file: /abs/imu.txt, rate_hz: 200}
smoother:
  window_s: 20
  window_max_iterations: 4
  window_function_tolerance: 1e-5
  outage_node_spacing_s: 0.5
  robust_loss: cauchy
  loss_scale: 2.5
  chi2_probability: 0.999
  outlier_action: reweight
  max_iterations: 50
  function_tolerance: 1e-10
  covariance: ceres
  initializer: dead_reckoning
  num_threads: 2
)");
  auto run = loadRunConfig(path);
  ASSERT_TRUE(run.ok()) << run.error().message;
  const SmootherConfig& s = run.value().smoother;
  EXPECT_EQ(s.window_s, 20.0);
  EXPECT_EQ(s.window_max_iterations, 4);
  EXPECT_EQ(s.window_function_tolerance, 1e-5);
  EXPECT_EQ(s.outage_node_spacing_s, 0.5);
  EXPECT_EQ(s.robust_loss, "cauchy");
  EXPECT_EQ(s.loss_scale, 2.5);
  EXPECT_EQ(s.chi2_probability, 0.999);
  EXPECT_EQ(s.outlier_action, "reweight");
  EXPECT_EQ(s.max_iterations, 50);
  EXPECT_EQ(s.function_tolerance, 1e-10);
  EXPECT_EQ(s.covariance, "ceres");
  EXPECT_EQ(s.initializer, "dead_reckoning");
  EXPECT_EQ(s.num_threads, 2);
}

TEST(SmootherConfig, DefaultsWithoutTheSection) {
  TempDir dir;
  auto run = loadRunConfig(dir.write("run.yaml", "imu: {file: /abs/imu.txt, rate_hz: 200}\n"));
  ASSERT_TRUE(run.ok()) << run.error().message;
  const SmootherConfig& c = run.value().smoother;
  EXPECT_EQ(c.window_s, 30.0);
  EXPECT_EQ(c.robust_loss, "huber");
  EXPECT_EQ(c.covariance, "chain");
}

TEST(SmootherConfig, ErrorsNameFileAndLine) {
  const std::vector<std::string> cases = {
      "smoother:\n  window_seconds: 30\n", "smoother:\n  robust_loss: tukey\n",
      "smoother:\n  window_s: -1\n", "smoother:\n  max_iterations: 2.5\n",
      "smoother:\n  chi2_probability: 1\n",
      // the measurement model's keys live in ekf: only (one value for every estimator)
      "smoother:\n  float_std_factor: 2\n", "smoother:\n  lever_rate_window_s: 0.05\n"};
  for (const std::string& text : cases) {
    TempDir dir;
    auto c = loadRunConfig(dir.write("bad.yaml", "imu: {file: /abs/imu.txt, rate_hz: 200}\n" + text));
    ASSERT_FALSE(c.ok()) << text;
    // The section starts on line 2 of the snippet, i.e. line 3 of the file.
    const std::string expected = "bad.yaml:3:";
    EXPECT_NE(c.error().message.find(expected), std::string::npos) << c.error().message;
  }
}

// The shared keys, read once under ekf:, reach the filter's and the smoothers' options alike.
TEST(SmootherConfig, SharedMeasurementKeysLiveUnderEkf) {
  TempDir dir;
  auto run = loadRunConfig(dir.write("run.yaml", R"(imu: {file: /abs/imu.txt, rate_hz: 200}
ekf:
  float_std_factor: 2
  single_std_factor: 20
  lever_rate_window_s: 0.05
)"));
  ASSERT_TRUE(run.ok()) << run.error().message;
  const EkfConfig& e = run.value().ekf;
  EXPECT_EQ(e.float_std_factor, 2.0);
  EXPECT_EQ(e.single_std_factor, 20.0);
  EXPECT_EQ(e.lever_rate_window, 0.05);
  TempDir bad;
  auto moved = loadRunConfig(bad.write("run.yaml", "imu: {file: /abs/imu.txt, rate_hz: 200}\nsmoother:\n  single_std_factor: 20\n"));
  ASSERT_FALSE(moved.ok());
  EXPECT_NE(moved.error().message.find("set ekf.single_std_factor instead"), std::string::npos) << moved.error().message;
}

}  // namespace
}  // namespace tandem::config
