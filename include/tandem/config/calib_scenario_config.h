#pragma once
// Calibration scenarios: YAML (`kind: static | rate_table | multi_position`)
// -> the options of sim/calibration_logs.h, and the truth file of a generated
// log (the injected errors in the units `tandem calib` writes, so the two
// reports compare key by key). Keys: docs/simulator.md#calibration-scenarios.
// Units are converted once here; unknown or duplicate keys, wrong types and
// invalid values are errors with file:line, as in config::loadScenario.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/result.h"
#include "tandem/imu/imu_model.h"
#include "tandem/sim/calibration_logs.h"

namespace tandem::config {

enum class ScenarioKind { kDrive, kStatic, kRateTable, kMultiPosition };

// "drive" | "static" | "rate_table" | "multi_position".
const char* scenarioKindName(ScenarioKind kind);

// The top-level `kind` of a scenario file (kDrive when absent).
Result<ScenarioKind> loadScenarioKind(const std::string& path);

struct CalibScenario {
  std::string name;  // default: the file stem
  ScenarioKind kind = ScenarioKind::kStatic;
  std::optional<imu::ImuGrade> grade;
  // Only the options of `kind` are used; each carries the same `common`
  // (rate, start, site, errors with the seed).
  sim::StaticLogOptions static_log;
  sim::RateTableLogOptions rate_table;
  sim::MultiPositionLogOptions multi_position;
  // multi_position: each attitude as an ORIENT of `tandem calib --positions`
  // (xup ... zdown, or R/P/Y in deg).
  std::vector<std::string> position_labels;

  const sim::LogCommon& common() const;
};

Result<CalibScenario> loadCalibScenario(const std::string& path);

// The truth of a generated log (YAML, datasheet units as in calib_io.h):
// white noise, bias instability (flicker B), Gauss-Markov and random-walk
// figures of the model; the drawn or given scale factors and misalignment; the
// mean injected bias over the log; and the `tandem calib` command line that
// analyses it. Completely or not at all.
Status writeCalibrationTruth(const std::string& path, const CalibScenario& scenario,
                             const sim::CalibrationLog& log, const std::string& calib_command);

}  // namespace tandem::config
