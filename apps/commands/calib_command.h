#pragma once
// `tandem calib allan | rate-table | multi-position`: load an IMU log, run the
// tandem::calib characterization, write the report (tandem::io calib_io.h).
#include <iosfwd>
#include <optional>
#include <string>

namespace tandem::app {

struct CalibInput {
  std::string file;
  std::string format = "increments";  // increments | rates
  std::optional<double> rate_hz;      // nominal; from the median interval if not given
  std::string out_dir = "calib_out";
};

struct CalibAllanOptions {
  CalibInput input;
  std::optional<double> from_s;  // window, seconds from the log start
  std::optional<double> to_s;
  std::string plot_script;  // default: scripts/plot_allan.py found from the executable
  bool plot = true;
};

struct CalibRateTableOptions {
  CalibInput input;
  std::string rates;                // SPEC (calib/spec.h)
  std::string axis = "z";           // x | y | z, or a list "x,y,z"
  std::string table_axis = "down";  // down | up: the tested sensor axis along the vertical
  std::optional<double> lat_deg;
  double settle_s = 5.0;
};

struct CalibMultiPositionOptions {
  CalibInput input;
  std::string positions;  // SPEC (calib/spec.h)
  std::optional<double> lat_deg;
  double h_m = 0.0;
  double settle_s = 2.0;
  std::string allan_yaml;  // optional: the unit's allan.yaml (in-run instability)
};

int calibAllanCommand(const CalibAllanOptions& options, std::ostream& out, std::ostream& err);
int calibRateTableCommand(const CalibRateTableOptions& options, std::ostream& out,
                          std::ostream& err);
int calibMultiPositionCommand(const CalibMultiPositionOptions& options, std::ostream& out,
                              std::ostream& err);

}  // namespace tandem::app
