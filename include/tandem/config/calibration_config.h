#pragma once
// The calibration output file and the calibrated run config (the `calibrate:`
// section itself: io/calibrate_config.h).
//
// calibration.yaml (writeCalibrationFile): the estimates under the run
// config's own keys, their 1-sigma under `std:` with the same structure, the
// estimator, the prior, and per component a note: `measured`, or
// `prior-dominated` when the posterior std is above kPriorDominatedRatio of the
// prior std (the data barely reduced it; the value is then the prior's, not a
// measurement). Written completely or not at all.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "tandem/core/result.h"
#include "tandem/config/calibrate_config.h"
#include "tandem/config/config.h"

namespace tandem::config {

inline constexpr double kPriorDominatedRatio = 0.5;

struct CalibrationEstimates {
  std::string estimator;  // "batch"
  std::optional<double> time_offset_s, time_offset_std_s, time_offset_prior_std_s;
  double time_offset_prior_s = 0.0;
  std::optional<Eigen::Vector3d> lever_arm_m, lever_arm_std_m;
  Eigen::Vector3d lever_arm_prior_m = Eigen::Vector3d::Zero();
  double lever_arm_prior_std_m = 0.0;
  // The IMU's mounting in the vehicle (ekf.nhc_mounting_rpy_deg: ZYX angles of R_v_b) [rad].
  std::optional<Eigen::Vector3d> mounting_rpy, mounting_rpy_std;
  Eigen::Vector3d mounting_rpy_prior = Eigen::Vector3d::Zero();
  double mounting_prior_std = 0.0;
};

// "measured" or "prior-dominated" for a posterior std against its prior std.
std::string observabilityNote(double posterior_std, double prior_std);

Status writeCalibrationFile(const std::string& path, const CalibrationEstimates& estimates);

// The config with the estimates applied (imu.time_offset_s, gnss.lever_arm_m,
// ekf.nhc_mounting_rpy), its paths made absolute so that the copy runs from any
// directory.
RunConfig calibratedConfig(const RunConfig& config, const CalibrationEstimates& estimates);

}  // namespace tandem::config
