#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace tandem::app {

struct EvalOptions {
  std::string estimate_path;   // Tandem CSV or i2Nav .nav
  std::string reference_path;  // Tandem CSV / i2Nav .nav (states), or a GNSS file (see below)
  // A GNSS reference (RTKLIB .pos or i2Nav GNSS text) is at the antenna: the
  // estimate is moved there with the lever arm; only fixed (Q=1) epochs count.
  std::string reference_gnss_path;
  std::vector<double> lever_arm_m;  // required with reference_gnss_path (x, y, z; 0,0,0 is a choice, not a default)
  std::string periodic_outages;         // score these outages: START:LENGTH:PERIOD
  std::vector<std::string> outages_at;  // T0:T1 each
  double max_reference_gap_s = 1.0;
};

// `tandem eval`: errors of a trajectory against a reference, printed as a table.
int evalCommand(const EvalOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tandem::app
