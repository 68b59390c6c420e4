#pragma once
// The estimators `tandem compare` and `tandem outage` run, as a small registry; `tandem run` takes its names
// from it too (all but gnss, compare's reference track).
// A family is one run that yields one or more named trajectories (ekf and rts
// come out of one forward pass). Every family gets the same EstimatorContext:
// the same config, the same IMU log, the same GNSS epochs (outages already
// withheld — the only GNSS an estimator ever sees) and the same filter start.
// Adding an estimator (the smoothers: window, window_rt, batch) is one entry in
// estimatorFamilies() in compare_estimators.cpp.
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "commands/filter_estimators.h"
#include "commands/inputs.h"
#include "tandem/core/result.h"
#include "tandem/eval/estimate.h"
#include "tandem/config/config.h"

namespace tandem::app {

struct EstimatorContext {
  const config::RunConfig& config;
  const RunInputs& inputs;       // GNSS: the kept epochs only
  const FilterSetup& setup;      // the filter's initial state and options (the common start)
  bool keep_covariance = true;   // false: states only (the outage study)
  std::ostream* progress = nullptr;  // progress lines (null = quiet)
  std::string progress_label;        // e.g. "tandem compare:"
};

struct EstimatorOutput {
  eval::EstimatedTrajectory trajectory;
  double run_time_s = 0.0;           // wall time, including any shared forward pass
  std::string summary;               // one line about the run
  std::vector<Timestamp> gnss_used;  // every GNSS epoch the estimator consumed
};

using EstimatorRunner =
    std::function<Result<std::vector<EstimatorOutput>>(const EstimatorContext&, const std::vector<std::string>&)>;

struct EstimatorInfo {
  std::string name;
  std::string description;  // one line for the report
  std::string color;        // "#rrggbb", used by the plots and the KML
  bool causal = true;       // uses only past measurements
};

struct EstimatorFamily {
  std::vector<EstimatorInfo> members;
  EstimatorRunner run;             // empty: not available in this build
  std::string unavailable_reason;  // why not
};

const std::vector<EstimatorFamily>& estimatorFamilies();
const EstimatorInfo* findEstimator(const std::string& name);  // nullptr if unknown
bool estimatorRunnable(const std::string& name);
std::string referenceColor();

// The registered names in registry order, comma separated, without `excluded` ("gnss, ins, ekf, ...").
std::string estimatorNames(const std::vector<std::string>& excluded = {});

// Resolves a --estimators list ("all" = every available one, minus `excluded`)
// into registry order (each name once). Unknown, unavailable or excluded names are errors that say
// what exists (the names less `excluded`).
Result<std::vector<std::string>> resolveEstimators(const std::vector<std::string>& requested,
                                                   const std::vector<std::string>& excluded = {});
// (name, reason) of every registered estimator that cannot run in this build.
std::vector<std::pair<std::string, std::string>> unavailableEstimators();

// The `ins` estimator (one for run, compare and outage): free inertial from setup.state, the IMU compensated
// with its sensor errors. Progress lines to progress_out (may be null) under progress_label.
Result<EstimatorOutput> runFreeInertial(const FilterSetup& setup, const RunInputs& inputs, std::ostream* progress_out,
                                        const std::string& progress_label);

// Runs the families that provide `names`; outputs in the order of `names`.
Result<std::vector<EstimatorOutput>> runEstimators(const EstimatorContext& context,
                                                   const std::vector<std::string>& names);

}  // namespace tandem::app
