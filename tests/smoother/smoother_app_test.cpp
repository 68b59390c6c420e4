// The CLI wiring of window / window_rt / batch end to end: `tandem sim` files
// (drive_mems.yaml, 600 s, 200 Hz, two 60 s outages) read back through the run
// config, the smoothers' CSV files with the filter's columns and epochs, errors
// against the truth file, and the batch's end-to-end time (read, solve, write).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <sstream>

#include "../io/io_test_support.h"
#include "commands/filter_estimators.h"
#include "commands/inputs.h"
#include "commands/sim_command.h"
#include "commands/smoother_estimators.h"
#include "tandem/eval/trajectory_error.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::app {
namespace {

std::vector<NavState> statesOf(const io::Trajectory& t) {
  std::vector<NavState> out;
  for (const io::TrajectoryRow& r : t.rows) out.push_back(r.state);
  return out;
}

TEST(SmootherApp, WindowAndBatchWriteTheFiltersColumnsAtItsEpochs) {
  io::testing::TempDir dir;
  SimOptions sim;
  sim.scenario_path = std::string(TANDEM_SOURCE_DIR) + "/data/scenarios/drive_mems.yaml";
  sim.out_dir = dir.path().string();
  std::ostringstream sim_out, sim_err;
  ASSERT_EQ(simCommand(sim, sim_out, sim_err), 0) << sim_err.str();

  const auto t0 = std::chrono::steady_clock::now();
  auto config = config::loadRunConfig(dir.file("config.yaml"));
  ASSERT_TRUE(config.ok()) << config.error().message;
  auto inputs = loadInputs(config.value());
  ASSERT_TRUE(inputs.ok()) << inputs.error().message;
  SmootherOutputs batch_only;
  batch_only.batch_path = dir.file("batch.csv");
  std::ostringstream out;
  const Status batch = runSmootherEstimators(config.value(), inputs.value(), batch_only, out);
  ASSERT_TRUE(batch.ok()) << batch.error().message;
  const double batch_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  SmootherOutputs window;
  window.window_path = dir.file("window.csv");
  window.window_rt_path = dir.file("window_rt.csv");
  const auto t1 = std::chrono::steady_clock::now();
  const Status win = runSmootherEstimators(config.value(), inputs.value(), window, out);
  ASSERT_TRUE(win.ok()) << win.error().message;
  const double window_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  FilterOutputs filter;
  filter.ekf_path = dir.file("ekf.csv");
  ASSERT_TRUE(runFilterEstimators(config.value(), inputs.value(), filter, out).ok());
  std::printf(
      "%sbatch end to end (config, IMU and GNSS files read, solve, 200 Hz CSV written): %.3f s; "
      "window + window_rt: %.3f s\n",
      out.str().c_str(), batch_s, window_s);

  auto truth = io::readTandemCsv(dir.file("truth.csv"));
  ASSERT_TRUE(truth.ok()) << truth.error().message;
  auto ekf = io::readTandemCsv(dir.file("ekf.csv"));
  ASSERT_TRUE(ekf.ok());
  for (const char* name : {"batch.csv", "window.csv", "window_rt.csv"}) {
    auto t = io::readTandemCsv(dir.file(name));
    ASSERT_TRUE(t.ok()) << t.error().message;
    EXPECT_EQ(t.value().rows.size(), ekf.value().rows.size()) << name;
    EXPECT_EQ(t.value().extra_names, ekf.value().extra_names) << name;
    for (std::size_t k = 0; k < t.value().rows.size() && k < ekf.value().rows.size(); k += 997) {
      EXPECT_EQ(t.value().rows[k].state.t, ekf.value().rows[k].state.t) << name;
    }
    const eval::ErrorStats s = eval::summarize(
        eval::compareToReference(statesOf(t.value()), statesOf(truth.value())).errors);
    std::printf("%s: horizontal RMS %.3f m, max %.3f m against the truth\n", name, s.horizontal_rms,
                s.horizontal_max);
    EXPECT_LT(s.horizontal_max, 25.0) << name;
  }
}

}  // namespace
}  // namespace tandem::app
