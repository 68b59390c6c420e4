#include "commands/calibration_outputs.h"

#include <filesystem>
#include <sstream>

#include "tandem/io/calibration_config.h"

namespace tandem::app {
namespace {

io::CalibrationEstimates calibrationEstimates(const smoother::CalibrationResult& c) {
  io::CalibrationEstimates e;
  e.estimator = "batch";
  if (c.time_offset) {
    e.time_offset_s = c.time_offset_s;
    e.time_offset_std_s = c.timeOffsetStd();
    e.time_offset_prior_std_s = c.time_offset_prior_std_s;
  }
  e.time_offset_prior_s = c.time_offset_prior_s;
  if (c.lever_arm) {
    e.lever_arm_m = c.lever_arm_m;
    e.lever_arm_std_m = c.leverArmStd();
  }
  e.lever_arm_prior_m = c.lever_arm_prior_m;
  e.lever_arm_prior_std_m = c.lever_arm_prior_std_m;
  return e;
}

}  // namespace

// "calibration: time offset ... s +- ... (moved ... from the prior ...); lever arm ...".
std::string calibrationSummary(const smoother::CalibrationResult& c, int passes) {
  std::ostringstream s;
  s.precision(4);
  s << "calibration (batch):";
  if (!c.covariance_ok) s << " [ceres::Covariance failed: std unknown]";
  if (c.time_offset) {
    const double sd = c.timeOffsetStd();
    s << " time offset " << c.time_offset_s << " s +- " << sd << " (moved "
      << c.time_offset_s - c.time_offset_prior_s << " s from the prior "
      << c.time_offset_prior_s << " +- " << c.time_offset_prior_std_s << ", "
      << io::observabilityNote(sd, c.time_offset_prior_std_s) << ")";
  }
  if (c.lever_arm) {
    const Eigen::Vector3d sd = c.leverArmStd();
    const Eigen::Vector3d moved = c.lever_arm_m - c.lever_arm_prior_m;
    const auto vec = [&s](const Eigen::Vector3d& v) {
      s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
    };
    s << (c.time_offset ? ";" : "") << " lever arm ";
    vec(c.lever_arm_m);
    s << " m +- ";
    vec(sd);
    s << " (moved ";
    vec(moved);
    s << " m from the prior ";
    vec(c.lever_arm_prior_m);
    s << " +- " << c.lever_arm_prior_std_m << "; x/y/z "
      << io::observabilityNote(sd.x(), c.lever_arm_prior_std_m) << "/"
      << io::observabilityNote(sd.y(), c.lever_arm_prior_std_m) << "/"
      << io::observabilityNote(sd.z(), c.lever_arm_prior_std_m) << ")";
  }
  s << "; " << passes << (passes == 1 ? " pass" : " passes (GNSS epochs moved by the estimate)")
    << ", " << c.covariance_s << " s of covariance";
  return s.str();
}

// calibration.yaml and calibrated_config.yaml: both or neither.
Status writeCalibrationOutputs(const io::RunConfig& config, const smoother::CalibrationResult& c,
                               const SmootherOutputs& outputs) {
  if (!c.covariance_ok) {
    return Error{"batch: the calibration's covariance (ceres::Covariance) failed: "
                 "calibration.yaml not written"};
  }
  const io::CalibrationEstimates e = calibrationEstimates(c);
  if (Status st = io::writeRunConfig(outputs.calibrated_config_path, io::calibratedConfig(config, e));
      !st) {
    return st;
  }
  if (Status st = io::writeCalibrationFile(outputs.calibration_path, e); !st) {
    std::error_code ignored;
    std::filesystem::remove(outputs.calibrated_config_path, ignored);
    return st;
  }
  return Ok{};
}

}  // namespace tandem::app
