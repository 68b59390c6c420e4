#pragma once
// Wiring of the `ekf` and `rts` estimators: initial state (given or aligned),
// options from the config, the forward run, the RTS pass; the outputs either as
// CSV files (`tandem run`) or in memory (`tandem compare`, `tandem outage`).
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "commands/inputs.h"
#include "tandem/core/result.h"
#include "tandem/ekf/ekf.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/eval/estimate.h"
#include "tandem/config/calibration_config.h"
#include "tandem/config/config.h"

namespace tandem::app {

// The filter's start and options, as the config (and the alignment) give them.
struct FilterSetup {
  ins::FullState state;
  ekf::StateMatrix P;
  ekf::EkfOptions options;
  std::string how;  // how the initial state was obtained
  bool heading_converged = true;  // false: started with a wide heading std (the log never showed it)
  double time_offset0 = 0.0;      // the config's imu.time_offset_s (the calibration states' origin) [s]
  // A static start whose heading was found later (ins::AlignmentResult::levelled_start): the state
  // there, yaw open (std of a uniform heading), where the window begins (docs/smoother.md).
  struct BeforeHeading {
    ins::FullState state;
    ekf::StateMatrix P;
  };
  std::optional<BeforeHeading> before_heading;
};
Result<FilterSetup> filterSetup(const config::RunConfig& config, const RunInputs& inputs);
// The start of the free-inertial `ins`: the filter's (aligned, sensors compensated) with a gnss section,
// else the config's initial state (attitude required).
Result<FilterSetup> insSetup(const config::RunConfig& config, const RunInputs& inputs);

struct FilterOutputs {
  std::string ekf_path;  // "" = not wanted
  std::string rts_path;  // "" = not wanted
  std::string innovations_path;  // per-GNSS-epoch NIS table ("" = not wanted)
  // The filter's calibration (calibrate:, when the batch does not run): "" = not written.
  std::string calibration_path;
  std::string calibrated_config_path;
};

// A run on the calibrated config (the IMU log shifted by the estimated offset's change, the
// estimated lever arm), without calibration states: the RTS pass of a calibrating filter.
struct RecalibratedRun {
  config::RunConfig config;
  RunInputs inputs;
  FilterSetup setup;
};
Result<RecalibratedRun> recalibratedRun(const config::RunConfig& config, const RunInputs& inputs,
                                        const config::CalibrationEstimates& estimates);

Status runFilterEstimators(const config::RunConfig& config, const RunInputs& inputs, const FilterOutputs& outputs,
                           std::ostream& out);

struct FilterRunRequest {
  bool ekf = true;
  bool rts = false;
  bool keep_covariance = true;           // navigation covariance and sensor errors at every epoch
  std::function<void(double)> progress;  // fraction of the forward run done (may be empty)
  // The run config: needed by rts when the filter estimates calibration states (its pass smooths a
  // second forward run on the calibrated config, recalibratedRun).
  const config::RunConfig* config = nullptr;
};

struct FilterRunResult {
  std::optional<eval::EstimatedTrajectory> ekf;
  std::optional<eval::EstimatedTrajectory> rts;
  ekf::FilterRunSummary summary;
  double forward_s = 0.0;            // wall time of the forward run [s]
  double backward_s = 0.0;           // of the RTS pass [s]
  std::size_t rts_failed_steps = 0;  // updates with a non-positive-definite prior (RtsRecorder::smooth)
  std::vector<Timestamp> gnss_used;  // every GNSS epoch the filter processed (accepted or not)
  std::optional<config::CalibrationEstimates> calibration;  // the filter's, with calibration states
};

// One forward run (and the RTS pass on it when asked), in memory.
Result<FilterRunResult> runFilterInMemory(const FilterSetup& setup, const RunInputs& inputs,
                                          const FilterRunRequest& request);

// "N epochs, M GNSS epochs: U used, R rejected ..." (the summary `tandem run` prints).
std::string filterSummaryText(const ekf::FilterRunSummary& summary, bool nhc);

}  // namespace tandem::app
