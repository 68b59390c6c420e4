#pragma once
// `tandem sim` of a calibration scenario (kind: static | rate_table |
// multi_position, io/calib_scenario_config.h): generates the log with
// sim/calibration_logs.h, writes imu.txt (i2Nav increments, as the drive sim)
// and calib_truth.yaml (the injected errors in the units of the calib
// reports) into out_dir, and prints the `tandem calib` command that analyses
// it (timed --rates / --positions windows from the generated segments).
#include <iosfwd>
#include <string>

#include "commands/calib_command.h"
#include "commands/sim_command.h"
#include "tandem/config/calib_scenario_config.h"

namespace tandem::app {

// The `tandem calib` run for a generated log: the options of its subcommand.
struct CalibInvocation {
  config::ScenarioKind kind = config::ScenarioKind::kStatic;
  CalibAllanOptions allan;
  CalibRateTableOptions rate_table;
  CalibMultiPositionOptions multi_position;

  std::string commandLine() const;
  int run(std::ostream& out, std::ostream& err) const;
};

CalibInvocation calibInvocation(const config::CalibScenario& scenario, const sim::CalibrationLog& log,
                                const std::string& imu_path, const std::string& calib_out_dir);

// out_dir/imu.txt and out_dir/calib_truth.yaml; the command writes to out_dir/calib.
int simCalibrationCommand(const SimOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tandem::app
