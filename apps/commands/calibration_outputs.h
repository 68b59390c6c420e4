#pragma once
// The batch's calibration (calibrate:, issue 12) at the app boundary: the
// summary line (what was estimated, how far it moved from the prior, the
// observability note) and DIR/calibration.yaml + DIR/calibrated_config.yaml
// (io/calibration_config.h), written both or neither.
#include <string>

#include "commands/smoother_estimators.h"
#include "tandem/core/result.h"
#include "tandem/io/config.h"
#include "tandem/smoother/batch.h"

namespace tandem::app {

std::string calibrationSummary(const smoother::CalibrationResult& c, int passes);

Status writeCalibrationOutputs(const io::RunConfig& config, const smoother::CalibrationResult& c,
                               const SmootherOutputs& outputs);

}  // namespace tandem::app
