#pragma once
// Loading a run's inputs as the config describes them: the IMU log in body
// axes on the corrected time scale, the GNSS epochs, and the initial state.
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/core/nav_state.h"
#include "tandem/core/result.h"
#include "tandem/eval/outages.h"
#include "tandem/imu/imu_sample.h"
#include "tandem/config/config.h"
#include "tandem/io/read_report.h"

namespace tandem::app {

struct RunInputs {
  imu::ImuLog imu;                 // body FRD, time offset applied, trimmed to the run
  std::vector<GnssEpoch> gnss;     // empty when the config has no gnss section
  io::ReadReport imu_report;
  io::ReadReport gnss_report;
  // Plausibility warnings (IMU values, rates, IMU-GNSS overlap): printed in the summary and the report.
  std::vector<std::string> warnings;
};

// Errors (bad input) when the IMU values cannot be in the documented units, when the IMU log is empty after
// end_time_s, and when no GNSS epoch falls inside the IMU log; GNSS epochs outside the IMU log are warned
// about (kept: they set the outage schedule's origin and serve as reference; no estimator uses them).
Result<RunInputs> loadInputs(const config::RunConfig& config);

// The initial state from the config; missing position/time come from the first
// GNSS epoch, missing velocity from its GNSS velocity. Attitude must be given
// (alignment is the filter's job).
Result<NavState> initialState(const config::RunConfig& config, const RunInputs& inputs);

// Removes the GNSS epochs inside any outage from inputs.gnss (every estimator
// sees only what is left) and returns them.
std::vector<GnssEpoch> withholdGnss(const std::vector<eval::Interval>& outages, RunInputs& inputs);

}  // namespace tandem::app
