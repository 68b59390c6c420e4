#pragma once
// Internal to the io module: the parts of the scenario YAML shared by drive
// scenarios (scenario_config.cpp) and calibration scenarios
// (calib_scenario_config.cpp): the `imu` section, seeds, the file stem.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>

#include "tandem/imu/imu_model.h"
#include "yaml_fields.h"

namespace tandem::config::detail {

struct ScenarioImu {
  double rate_hz = 200.0;
  std::optional<imu::ImuGrade> grade;
  std::optional<imu::ImuErrorModel> errors;  // none: exact increments
};

// `imu`: rate_hz, grade (a preset) and the error keys of docs/simulator.md
// overriding single figures of it. `rate_hz` keeps its value when absent.
void readScenarioImu(const YAML::Node& n, YamlFields& f, ScenarioImu& out);

// An integer >= 0 under `key` (true if present and valid).
bool unsignedInteger(const YAML::Node& map, YamlFields& f, const std::string& section,
                     const char* key, std::uint64_t& out);

// "data/x/name.yaml" -> "name".
std::string fileStem(const std::string& path);

}  // namespace tandem::config::detail
