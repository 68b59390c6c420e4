#pragma once
// Run configuration: YAML -> typed options, converted to SI once here.
// Two dialects are accepted (detected from the keys):
//  - Tandem's own (sections imu, gnss, initial, ...); unknown keys are an error.
//  - KF-GINS' (imupath, gnsspath, initpos, imunoise, antlever, ...); mapping in
//    docs/formats.md. KF-GINS resolves paths against the working directory:
//    a path not found next to the config but found there is used (noted).
// Paths are resolved relative to the config file's directory.
// Keys and units: docs/formats.md#run-configuration.
// Errors name the file, the line (yaml-cpp mark) and what was expected. The file
// is read once: every section (ekf, smoother, calibrate too) is checked here,
// before any data file is read.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/result.h"
#include "tandem/imu/imu_model.h"
#include "tandem/config/calibrate_config.h"
#include "tandem/config/estimator_config.h"
#include "tandem/config/smoother_config.h"

namespace tandem::config {

struct ImuConfig {
  enum class Format { kIncrements, kRates };
  std::string file;                                // absolute or relative to cwd after resolving
  Format format = Format::kIncrements;
  double rate_hz = 200.0;                          // nominal rate [Hz]
  Eigen::Vector3d mounting_rpy = Eigen::Vector3d::Zero();  // sensor -> body FRD, ZYX [rad]
  double time_offset_s = 0.0;                      // added to IMU times [s]
  imu::ImuNoise noise;                             // SI
};

struct GnssConfig {
  enum class Format { kI2nav, kRtklib };
  std::string file;
  Format format = Format::kI2nav;
  Eigen::Vector3d p_b_a_b = Eigen::Vector3d::Zero();  // lever arm, antenna rel. to IMU, FRD [m]
  bool use_velocity = true;
};

struct InitialConfig {
  std::optional<double> time_s;           // GPS s of week (input time scale)
  std::optional<Eigen::Vector3d> p_llh;   // lat rad, lon rad, h m
  std::optional<Eigen::Vector3d> v_n;     // NED [m/s]
  std::optional<Eigen::Vector3d> rpy;     // [rad]
  Eigen::Vector3d pos_std_n = Eigen::Vector3d(1.0, 1.0, 2.0);   // [m]
  Eigen::Vector3d vel_std_n = Eigen::Vector3d(0.1, 0.1, 0.1);   // [m/s]
  Eigen::Vector3d rpy_std = Eigen::Vector3d(0.5, 0.5, 2.0) * 0.017453292519943295;  // [rad]
  std::string align = "none";             // none | static | motion | track (none without rpy = motion)
  // Initial sensor-error estimates (e.g. from `tandem calib`), SI.
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();    // [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   // [m/s^2]
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();   // [-]
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();  // [-]
};

struct RunConfig {
  std::string source_path;  // the YAML file itself
  std::string dialect;      // "tandem" or "kf-gins"
  ImuConfig imu;
  std::optional<GnssConfig> gnss;
  InitialConfig initial;
  std::optional<double> end_time_s;  // stop processing after this time (input scale)
  std::string output_dir;            // default output dir ("" = caller decides)
  // The estimators' sections, read and checked with the rest (defaults when absent).
  EkfConfig ekf;
  SmootherConfig smoother;
  CalibrateConfig calibrate;
  // What the loader accepted but ignored or resolved unusually (file:line each),
  // e.g. KF-GINS keys without a Tandem meaning. For the CLI's summary.
  std::vector<std::string> notes;
};

Result<RunConfig> loadRunConfig(const std::string& path);

// Writes a Tandem-dialect config (used by `tandem sim` to make a ready-to-run
// case, and for the calibrated config). Paths are written as given; the ekf,
// smoother and calibrate sections hold the keys that differ from the defaults.
// Completely or not at all.
Status writeRunConfig(const std::string& path, const RunConfig& config);

}  // namespace tandem::config
