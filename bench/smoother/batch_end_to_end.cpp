// `batch` on a 600 s, 200 Hz drive end to end, as `tandem run --estimators batch`
// would run it: the files of `tandem sim data/scenarios/drive_*.yaml` (written
// first, not timed), then config + IMU + GNSS reading, the filter initializer,
// the solve, the covariance and the 200 Hz CSV output, timed.
// Usage: bench_batch_end_to_end [scenario.yaml] [repetitions]
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "commands/inputs.h"
#include "commands/sim_command.h"
#include "commands/smoother_estimators.h"

using namespace tandem;

int main(int argc, char** argv) {
  const std::string scenario =
      argc > 1 ? argv[1] : std::string(TANDEM_SOURCE_DIR) + "/data/scenarios/drive_mems.yaml";
  const int reps = argc > 2 ? std::stoi(argv[2]) : 3;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tandem_bench_batch";
  std::filesystem::create_directories(dir);
  app::SimOptions sim;
  sim.scenario_path = scenario;
  sim.out_dir = dir.string();
  std::ostringstream sink, err;
  if (app::simCommand(sim, sink, err) != 0) {
    std::fprintf(stderr, "%s", err.str().c_str());
    return 1;
  }
  double best = 1e9;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    auto config = config::loadRunConfig((dir / "config.yaml").string());
    auto inputs = config ? app::loadInputs(config.value()) : Result<app::RunInputs>(config.error());
    if (!inputs) {
      std::fprintf(stderr, "%s\n", inputs.error().message.c_str());
      return 1;
    }
    const auto t1 = std::chrono::steady_clock::now();
    app::SmootherOutputs out;
    out.batch_path = (dir / "batch.csv").string();
    std::ostringstream report;
    const Status st = app::runSmootherEstimators(config.value(), inputs.value(), out, report);
    if (!st) {
      std::fprintf(stderr, "%s\n", st.error().message.c_str());
      return 1;
    }
    const auto t2 = std::chrono::steady_clock::now();
    const double read_s = std::chrono::duration<double>(t1 - t0).count();
    const double total_s = std::chrono::duration<double>(t2 - t0).count();
    best = std::min(best, total_s);
    std::printf("run %d: read %.3f s, batch + 200 Hz CSV %.3f s, end to end %.3f s\n  %s", r + 1,
                read_s, total_s - read_s, total_s, report.str().c_str());
  }
  std::printf("batch end to end, best of %d: %.3f s (%s)\n", reps, best, scenario.c_str());
  std::filesystem::remove_all(dir);
  return 0;
}
