#pragma once
// `tandem compare`: every estimator on identical inputs with the same GNSS
// epochs withheld, scored against one reference; metrics.json, report.md,
// plots (scripts/plot_compare.py) and a KML file. Layout of DIR: docs/compare.md.
#include <iosfwd>
#include <string>
#include <vector>

#include "commands/compare_estimators.h"
#include "commands/inputs.h"
#include "tandem/core/result.h"
#include "tandem/eval/metrics.h"
#include "tandem/config/config.h"

namespace tandem::app {

struct CompareOptions {
  std::string config_path;
  std::string reference_path;            // "" = the GNSS epochs of the input (withheld ones score the outages)
  std::string periodic_outages;          // START:LENGTH:PERIOD
  std::vector<std::string> outages_at;   // T0:T1 each
  std::vector<std::string> estimators{"all"};
  std::string out_dir;                   // "" = <config output_dir>/compare, else out/compare
  bool quiet = false;                    // no progress lines on stderr
  bool plots = true;
  double series_rate_hz = 10.0;          // rate of the series written for plotting (0 = every epoch)
};

int compareCommand(const CompareOptions& options, std::ostream& out, std::ostream& err);

// The pieces of the command, in the order it runs them (also used by `tandem
// outage` and the tests).
struct CompareCase {
  config::RunConfig config;
  RunInputs inputs;                      // GNSS: the epochs kept (given to every estimator)
  std::vector<GnssEpoch> all_gnss;       // as read
  std::vector<GnssEpoch> withheld;
  std::vector<eval::Interval> outages;
};
// Loads the config and inputs and withholds the outages (specs already checked
// by eval::parse*Outage* give no usage errors here).
Result<CompareCase> loadCompareCase(const std::string& config_path, const std::string& periodic_outages,
                                    const std::vector<std::string>& outages_at);

// The reference: `path` a truth (Tandem CSV or i2Nav .nav), an RTKLIB .pos
// (fixed epochs) or i2Nav GNSS text; "" = every fixed GNSS epoch of the input.
Result<eval::Reference> loadReference(const std::string& path, const CompareCase& c);

// Runs `names` on the case from the filter's start (the same for all); `start_note` (if given)
// receives how that start was obtained.
Result<std::vector<EstimatorOutput>> runComparison(const CompareCase& c, const std::vector<std::string>& names,
                                                   bool keep_covariance, std::ostream* progress,
                                                   const std::string& progress_label, std::string* start_note = nullptr);

}  // namespace tandem::app
