#include "tandem/ekf/calibration_states.h"

#include "tandem/core/rotation.h"

namespace tandem::ekf {

CalibrationLayout calibrationLayout(const CalibrationStateOptions& options) {
  CalibrationLayout layout;
  if (options.time_offset) {
    layout.time_offset = layout.dim;
    layout.dim += 1;
  }
  if (options.lever_arm) {
    layout.lever_arm = layout.dim;
    layout.dim += 3;
  }
  if (options.mounting) {
    layout.mounting = layout.dim;
    layout.dim += 3;
  }
  return layout;
}

CalibrationValues applyCalibrationCorrection(const CalibrationValues& values, const CalibrationLayout& layout,
                                             const CalVector& dc) {
  CalibrationValues out = values;
  if (layout.time_offset >= 0) out.delta += dc[layout.time_offset];
  if (layout.lever_arm >= 0) out.p_b_a_b += dc.segment<3>(layout.lever_arm);
  // R_b_v' = Exp(mu) R_b_v, so R_v_b' = R_v_b Exp(-mu).
  if (layout.mounting >= 0) out.R_v_b = out.R_v_b * rotExp(Eigen::Vector3d(-dc.segment<3>(layout.mounting)));
  return out;
}

CalMatrix initialCalibrationCovariance(const CalibrationStateOptions& options, const CalibrationLayout& layout) {
  CalMatrix P = CalMatrix::Zero(layout.dim, layout.dim);
  if (layout.time_offset >= 0) P(layout.time_offset, layout.time_offset) = options.time_offset_std * options.time_offset_std;
  if (layout.lever_arm >= 0) {
    P.block<3, 3>(layout.lever_arm, layout.lever_arm).diagonal().setConstant(options.lever_arm_std * options.lever_arm_std);
  }
  if (layout.mounting >= 0) {
    P.block<3, 3>(layout.mounting, layout.mounting).diagonal().setConstant(options.mounting_std * options.mounting_std);
  }
  return P;
}

}  // namespace tandem::ekf
