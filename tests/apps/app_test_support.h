#pragma once
// Test helpers for the command tests: a simulated drive written by `tandem sim`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "commands/sim_command.h"

namespace tandem::app::testing {

// Writes `scenario_yaml` to dir/scenario.yaml, runs `tandem sim` on it into dir/data and returns that folder.
inline std::filesystem::path simulateInto(const std::filesystem::path& dir, const std::string& scenario_yaml) {
  const std::filesystem::path scenario = dir / "scenario.yaml";
  std::ofstream(scenario) << scenario_yaml;
  std::ostringstream out, err;
  SimOptions o;
  o.scenario_path = scenario.string();
  o.out_dir = (dir / "data").string();
  EXPECT_EQ(simCommand(o, out, err), 0) << err.str();
  return dir / "data";
}

}  // namespace tandem::app::testing
