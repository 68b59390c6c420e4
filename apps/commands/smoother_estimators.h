#pragma once
// Wiring of the factor-graph smoothers `window` (fixed-lag output), `window_rt`
// (the same run's causal output) and `batch`: the filter's start and
// measurement options (filterSetup) plus the config's `smoother:` section; the
// outputs as CSV files with the filter's columns (`tandem run`) or in memory
// (`tandem compare`, `tandem outage`: runSmootherFamily is their registry entry).
#include <iosfwd>
#include <string>
#include <vector>

#include "commands/compare_estimators.h"
#include "commands/filter_estimators.h"
#include "commands/inputs.h"
#include "tandem/core/result.h"
#include "tandem/config/config.h"
#include "tandem/smoother/options.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::app {

Result<smoother::SmootherOptions> smootherOptions(const config::RunConfig& config,
                                                  const FilterSetup& setup);

// The `window:` summary line (tandem run; tandem compare's window and window_rt), the health
// flags (solves at the iteration limit, covariances not positive definite) included when not zero.
std::string windowSummary(const smoother::WindowStats& stats, const smoother::SmootherOptions& options);

struct SmootherOutputs {
  std::string window_path;     // "" = not wanted
  std::string window_rt_path;  // "" = not wanted
  std::string batch_path;      // "" = not wanted
  // calibrate: (batch): the estimates and the config with them applied ("" = not wanted).
  std::string calibration_path;
  std::string calibrated_config_path;
};

Status runSmootherEstimators(const config::RunConfig& config, const RunInputs& inputs,
                             const SmootherOutputs& outputs, std::ostream& out);

// Members: any of "window", "window_rt" (one run serves both), "batch".
Result<std::vector<EstimatorOutput>> runSmootherFamily(const EstimatorContext& context,
                                                       const std::vector<std::string>& members);

}  // namespace tandem::app
