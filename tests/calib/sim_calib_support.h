#pragma once
// `tandem sim` -> `tandem calib` end to end through the built executable
// (TANDEM_EXECUTABLE): each scenario is simulated, the command line the sim
// prints is run as printed, and the report is read back with its truth file.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../io/io_test_support.h"

namespace tandem::testing {

using io::testing::readAll;
using io::testing::TempDir;

// Runs `tandem ARGS` (the executable under test); its exit code, output in `out`.
inline int runTandem(const std::string& args, const std::string& out_file, std::string& out) {
  const std::string command =
      std::string("'") + TANDEM_EXECUTABLE + "' " + args + " > '" + out_file + "' 2>&1";
  const int status = std::system(command.c_str());
  out = readAll(out_file);
  return status;
}

struct SimCalibRun {
  YAML::Node truth;   // calib_truth.yaml
  YAML::Node report;  // the calib report
  std::string calib_line;
};

// tandem sim SCENARIO --out DIR/sim, then the printed `tandem calib ...` line;
// `report` names the calib output (allan.yaml, rate_table.yaml, multi_position.yaml).
// `extra` is appended to the calib line (e.g. --no-plot for allan).
inline SimCalibRun simThenCalib(const TempDir& dir, const std::string& scenario,
                                const std::string& report, const std::string& extra = "") {
  SimCalibRun run;
  std::string out;
  const std::string sim_dir = dir.file("sim");
  EXPECT_EQ(runTandem("sim '" + scenario + "' --out '" + sim_dir + "'", dir.file("sim.txt"), out),
            0)
      << out;
  const std::string marker = "analyse with:\n  tandem ";
  const std::size_t at = out.find(marker);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no calib command printed: " << out;
    return run;
  }
  const std::size_t begin = at + marker.size();
  run.calib_line = out.substr(begin, out.find('\n', begin) - begin);
  std::string calib_out;
  EXPECT_EQ(runTandem(run.calib_line + extra, dir.file("calib.txt"), calib_out), 0)
      << run.calib_line << "\n"
      << calib_out;
  run.truth = YAML::LoadFile(sim_dir + "/calib_truth.yaml");
  EXPECT_EQ(run.truth["calib_command"].as<std::string>(), "tandem " + run.calib_line);
  run.report = YAML::LoadFile(sim_dir + "/calib/" + report);
  return run;
}

inline double at(const YAML::Node& node, int i) { return node[i].as<double>(); }

}  // namespace tandem::testing
