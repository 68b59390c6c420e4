#include "commands/calibration_outputs.h"

#include <cmath>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include <filesystem>
#include <sstream>

namespace tandem::app {

namespace {

// The ZYX angles of R_v_b and their std from the covariance of mu (R = R_v_b Exp(-mu)):
// J P_mu J^T, J = d rpy(R_v_b Exp(-mu)) / d mu (numerical).
void setMounting(const Eigen::Matrix3d& R_v_b, const Eigen::Matrix3d& P_mu, config::CalibrationEstimates& e) {
  e.mounting_rpy = eulerFromDcm(R_v_b);
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(k) * 1e-6;
    Eigen::Vector3d diff = eulerFromDcm(R_v_b * rotExp(-d)) - eulerFromDcm(R_v_b * rotExp(d));
    for (int i = 0; i < 3; ++i) diff[i] = wrapPi(diff[i]);
    J.col(k) = diff / 2e-6;
  }
  e.mounting_rpy_std = (J * P_mu * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace

config::CalibrationEstimates batchCalibrationEstimates(const smoother::CalibrationResult& c) {
  config::CalibrationEstimates e;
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
  e.mounting_rpy_prior = eulerFromDcm(c.R_v_b_prior);
  e.mounting_prior_std = c.mounting_prior_std;
  if (c.mounting) setMounting(c.R_v_b, c.mountingCovariance(), e);
  return e;
}

config::CalibrationEstimates filterCalibrationEstimates(const ekf::Ekf& filter, double configured_time_offset_s) {
  const ekf::CalibrationLayout& layout = filter.calibrationLayout();
  const ekf::CalibrationStateOptions& o = filter.options().calibrate;
  const ekf::CalibrationValues v = filter.calibration();
  const ekf::CalMatrix& P = filter.calibrationCovariance();
  config::CalibrationEstimates e;
  e.estimator = "ekf";
  e.time_offset_prior_s = configured_time_offset_s;
  if (layout.time_offset >= 0) {
    e.time_offset_s = configured_time_offset_s + v.delta;
    e.time_offset_std_s = std::sqrt(std::max(P(layout.time_offset, layout.time_offset), 0.0));
    e.time_offset_prior_std_s = o.time_offset_std;
  }
  e.lever_arm_prior_m = filter.options().p_b_a_b;
  e.lever_arm_prior_std_m = o.lever_arm_std;
  if (layout.lever_arm >= 0) {
    e.lever_arm_m = v.p_b_a_b;
    e.lever_arm_std_m = P.diagonal().segment<3>(layout.lever_arm).cwiseMax(0.0).cwiseSqrt();
  }
  e.mounting_rpy_prior = eulerFromDcm(filter.options().nhc_R_v_b);
  e.mounting_prior_std = o.mounting_std;
  if (layout.mounting >= 0) setMounting(v.R_v_b, P.block<3, 3>(layout.mounting, layout.mounting), e);
  return e;
}

std::string calibrationSummary(const config::CalibrationEstimates& e) {
  std::ostringstream s;
  s.precision(4);
  s << "calibration (" << e.estimator << "):";
  if (e.time_offset_s) {
    const double sd = e.time_offset_std_s.value_or(NAN);
    const double prior_sd = e.time_offset_prior_std_s.value_or(NAN);
    s << " time offset " << *e.time_offset_s << " s +- " << sd << " (moved " << *e.time_offset_s - e.time_offset_prior_s
      << " s from the prior " << e.time_offset_prior_s << " +- " << prior_sd << ", "
      << config::observabilityNote(sd, prior_sd) << ")";
  }
  if (e.lever_arm_m) {
    const Eigen::Vector3d sd = e.lever_arm_std_m.value_or(Eigen::Vector3d::Constant(NAN));
    const Eigen::Vector3d moved = *e.lever_arm_m - e.lever_arm_prior_m;
    const auto vec = [&s](const Eigen::Vector3d& v) { s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]"; };
    s << (e.time_offset_s ? ";" : "") << " lever arm ";
    vec(*e.lever_arm_m);
    s << " m +- ";
    vec(sd);
    s << " (moved ";
    vec(moved);
    s << " m from the prior ";
    vec(e.lever_arm_prior_m);
    s << " +- " << e.lever_arm_prior_std_m << "; x/y/z " << config::observabilityNote(sd.x(), e.lever_arm_prior_std_m)
      << "/" << config::observabilityNote(sd.y(), e.lever_arm_prior_std_m) << "/"
      << config::observabilityNote(sd.z(), e.lever_arm_prior_std_m) << ")";
  }
  if (e.mounting_rpy) {
    const double deg = units::kRadToDeg;
    const Eigen::Vector3d rpy = *e.mounting_rpy * deg;
    const Eigen::Vector3d sd = e.mounting_rpy_std.value_or(Eigen::Vector3d::Constant(NAN)) * deg;
    const Eigen::Vector3d prior = e.mounting_rpy_prior * deg;
    s << (e.time_offset_s || e.lever_arm_m ? ";" : "") << " NHC mounting rpy [" << rpy.x() << ", " << rpy.y() << ", "
      << rpy.z() << "] deg +- [" << sd.x() << ", " << sd.y() << ", " << sd.z() << "] (prior [" << prior.x() << ", "
      << prior.y() << ", " << prior.z() << "] +- " << e.mounting_prior_std * deg << "; roll/pitch/yaw ";
    for (int k = 0; k < 3; ++k) {
      s << (k ? "/" : "") << config::observabilityNote(sd[k] / deg, e.mounting_prior_std);
    }
    s << ")";
  }
  return s.str();
}

std::string calibrationSummary(const smoother::CalibrationResult& c, int passes) {
  std::ostringstream s;
  s.precision(4);
  s << calibrationSummary(batchCalibrationEstimates(c));
  if (!c.covariance_ok) s << " [ceres::Covariance failed: std unknown]";
  s << "; " << passes << (passes == 1 ? " pass" : " passes (GNSS epochs moved by the estimate)") << ", "
    << c.covariance_s << " s of covariance";
  return s.str();
}

// calibration.yaml and calibrated_config.yaml: both or neither.
Status writeCalibrationOutputs(const config::RunConfig& config, const config::CalibrationEstimates& e,
                               const std::string& calibration_path, const std::string& calibrated_config_path) {
  if (Status st = config::writeRunConfig(calibrated_config_path, config::calibratedConfig(config, e)); !st) return st;
  if (Status st = config::writeCalibrationFile(calibration_path, e); !st) {
    std::error_code ignored;
    std::filesystem::remove(calibrated_config_path, ignored);
    return st;
  }
  return Ok{};
}

Status writeCalibrationOutputs(const config::RunConfig& config, const smoother::CalibrationResult& c,
                               const SmootherOutputs& outputs) {
  if (!c.covariance_ok) {
    return Error{"batch: the calibration's covariance (ceres::Covariance) failed: calibration.yaml not written"};
  }
  return writeCalibrationOutputs(config, batchCalibrationEstimates(c), outputs.calibration_path,
                                 outputs.calibrated_config_path);
}

}  // namespace tandem::app
