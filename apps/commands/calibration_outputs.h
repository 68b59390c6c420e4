#pragma once
// The calibration (calibrate:, issue 12) at the app boundary, for the batch and
// the filter alike: the summary line (what was estimated, how far it moved from
// the prior, the observability note) and DIR/calibration.yaml +
// DIR/calibrated_config.yaml (io/calibration_config.h), written both or neither.
#include <string>

#include "commands/smoother_estimators.h"
#include "tandem/core/result.h"
#include "tandem/ekf/ekf.h"
#include "tandem/config/calibration_config.h"
#include "tandem/config/config.h"
#include "tandem/smoother/batch.h"

namespace tandem::app {

// The estimates in the config's terms: the batch's, and the filter's at its current time
// (imu.time_offset_s = the configured offset + delta, gnss.lever_arm_m).
config::CalibrationEstimates batchCalibrationEstimates(const smoother::CalibrationResult& c);
config::CalibrationEstimates filterCalibrationEstimates(const ekf::Ekf& filter, double configured_time_offset_s);

// "calibration (<estimator>): time offset ... s +- ... (moved ... from the prior ...); lever arm ...".
std::string calibrationSummary(const config::CalibrationEstimates& e);
// The batch's, with its passes and the covariance's cost.
std::string calibrationSummary(const smoother::CalibrationResult& c, int passes);

Status writeCalibrationOutputs(const config::RunConfig& config, const config::CalibrationEstimates& e,
                               const std::string& calibration_path, const std::string& calibrated_config_path);
Status writeCalibrationOutputs(const config::RunConfig& config, const smoother::CalibrationResult& c,
                               const SmootherOutputs& outputs);

}  // namespace tandem::app
