#pragma once
// Output of `tandem calib`: YAML reports in datasheet units (the unit in every
// key, converted once here from the SI results of tandem::calib) and the
// Allan curves as CSV. Every file is written completely or not at all; the
// files of one report are committed together after all were written.
//
// allan.yaml (writeAllanReport):
//   arw_deg_sqrt_h, vrw_m_s_sqrt_h, gyro_bias_instability_deg_h,
//   accel_bias_instability_mgal, gyro_rrw_deg_h_sqrt_h, accel_rrw_m_s2_sqrt_s:
//     3-vectors; status: fit | upper_bound per figure and axis;
//   fits.<channel>: tau ranges, free slopes, residuals, notes; plot lines in
//     the CSV units (white_at_1s, flat, rw_at_3s);
//   imu.noise: the block of a run config (docs/formats.md), 15 significant
//     digits so config::loadRunConfig reads back the same SI values.
// allan_gyro.csv / allan_accel.csv: tau_s, clusters, rel_error, then per axis
//   the deviation and its 1-sigma band (deg/h for gyros, m/s^2 for accels).
//   drift: the in-run drift read off the curves (calib::DriftReading):
//     {gyro,accel}_instability (Gauss-Markov std), ..._corr_time_s, ..._rrw;
//     imu.noise's bias stds and corr_time are made from it by imu::driftNoise.
// rate_table.yaml / multi_position.yaml: the figures with 1-sigma
//   uncertainties, per-segment details and an `initial` block with the run
//   config's initial sensor-error keys (gyro_bias_deg_h, gyro_scale_ppm,
//   accel_bias_mgal, accel_scale_ppm). multi_position.yaml also has an
//   imu.noise block: accel_scale_initial_std_ppm = sigma, accel_scale_std_ppm =
//   imu::kScaleDriftFraction sigma, and, given the unit's in-run instability
//   B and random walk K (from allan.yaml), {gyro,accel}_bias_initial_std =
//   sqrt(sigma^2 + 2 B^2 + K^2 D / 3) (calibration error, two independent
//   in-run values, test and drive, and the walk over a test ending D after the
//   log start).
// Non-finite values are never written: they are an error.
#include <optional>
#include <string>

#include "tandem/calib/allan.h"
#include "tandem/calib/allan_fit.h"
#include "tandem/calib/multi_position.h"
#include "tandem/calib/rate_table.h"
#include "tandem/core/result.h"

namespace tandem::config {

struct CalibSource {
  std::string file;
  std::string format;  // "increments" | "rates"
  double rate_hz = 0.0;
  Timestamp log_start;        // segment times are written relative to it
  std::optional<double> lat;  // [rad], as used
  double h = 0.0;             // [m]
};

// dir/allan.yaml, dir/allan_gyro.csv, dir/allan_accel.csv.
Status writeAllanReport(const std::string& dir, const CalibSource& source,
                        const calib::AllanCurves& curves, const calib::ImuAllanFit& fit);

Status writeRateTableReport(const std::string& path, const CalibSource& source,
                            const calib::RateTableResult& result,
                            calib::TableAxisDirection direction);

// The in-run drift of a unit, from an allan.yaml: instability (Gauss-Markov std) and random walk
// per axis, SI.
struct InRunInstability {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();       // [rad/s]
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();      // [m/s^2]
  Eigen::Vector3d gyro_rrw = Eigen::Vector3d::Zero();   // [rad/s/sqrt(s)]
  Eigen::Vector3d accel_rrw = Eigen::Vector3d::Zero();  // [m/s^2/sqrt(s)]
  std::string file;
};
Result<InRunInstability> readAllanInstability(const std::string& allan_yaml);

Status writeMultiPositionReport(const std::string& path, const CalibSource& source,
                                const calib::MultiPositionResult& result,
                                const std::optional<InRunInstability>& in_run = std::nullopt);

}  // namespace tandem::config
