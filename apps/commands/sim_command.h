#pragma once
#include <iosfwd>
#include <string>

namespace tandem::app {

struct SimOptions {
  std::string scenario_path;
  std::string out_dir = "sim_out";
};

// `tandem sim`: writes imu.txt (i2Nav increments), gnss.txt (i2Nav, 13 columns
// with velocity), truth.nav (i2Nav), truth.csv (Tandem CSV) and config.yaml (a
// ready-to-run Tandem config with the true initial state) into out_dir.
// A calibration scenario (kind: static | rate_table | multi_position) goes to
// simCalibrationCommand (commands/sim_calibration_command.h).
int simCommand(const SimOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tandem::app
