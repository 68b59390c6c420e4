// Writers of the `tandem calib` reports (see calib_io.h): SI -> datasheet
// units once, here, with the constants of tandem/core/units.h.
#include "tandem/config/calib_io.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "calib_yaml.h"
#include "tandem/core/units.h"
#include "tandem/io/text_writer.h"

namespace tandem::config {
using namespace calib_yaml;  // NOLINT: the report helpers of this module
namespace u = units;
namespace {

// The run config's prior stds for the `initial` values (see calib_io.h).
void multiPositionNoise(Yaml& y, const CalibSource& src, const calib::MultiPositionResult& r,
                        const std::optional<InRunInstability>& in_run) {
  y.out << YAML::Comment("run config imu.noise: the priors of the initial sensor errors");
  y.out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  y.out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  if (in_run) {
    // The random walk since power-up: its mean over a test ending D after the log start has
    // variance K^2 D / 3 about the power-up value.
    const double span =
        r.segments.empty() ? 0.0 : secondsBetween(src.log_start, r.segments.back().mean.t1);
    const auto prior = [span](const Eigen::Vector3d& sigma, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& k) {
      return Eigen::Vector3d((sigma.array().square() + 2.0 * b.array().square() +
                              k.array().square() * span / 3.0)
                                 .sqrt());
    };
    y.vec("gyro_bias_initial_std_deg_h", prior(r.gyro_bias_std, in_run->gyro, in_run->gyro_rrw),
          u::kDegPerHourToRadPerSec, 8);
    y.vec("accel_bias_initial_std_mgal",
          prior(r.accel_bias_std, in_run->accel, in_run->accel_rrw), u::kMilliGalToMPerSec2, 8);
  }
  y.vec("accel_scale_initial_std_ppm", r.accel_scale_std, u::kPpm, 8);
  y.vec("accel_scale_std_ppm", imu::kScaleDriftFraction * r.accel_scale_std, u::kPpm, 8);
  y.out << YAML::EndMap << YAML::EndMap;
}

}  // namespace

Status writeRateTableReport(const std::string& path, const CalibSource& src,
                            const calib::RateTableResult& r, calib::TableAxisDirection direction) {
  Yaml y;
  y.out << YAML::Comment("tandem calib rate-table: gyro scale factor, bias and misalignment");
  y.out << YAML::BeginMap;
  source(y, src);
  y.put("table_axis", direction == calib::TableAxisDirection::kDown ? "down" : "up");
  y.put("earth_rate_removed", r.earth_rate_removed);
  y.out << YAML::Key << "axes" << YAML::Value << YAML::BeginMap;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero(), scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale_std = Eigen::Vector3d::Zero();
  std::array<bool, 3> tested{};
  for (const calib::AxisRateFit& f : r.axes) {
    bias[f.axis] = f.bias;
    scale[f.axis] = f.scale;
    scale_std[f.axis] = f.scale_std;
    tested[static_cast<std::size_t>(f.axis)] = true;
    y.out << YAML::Key << kAxes[f.axis] << YAML::Value << YAML::BeginMap;
    y.num("scale_ppm", f.scale, u::kPpm);
    y.num("scale_std_ppm", f.scale_std, u::kPpm);
    y.num("bias_deg_h", f.bias, u::kDegPerHourToRadPerSec);
    y.num("bias_std_deg_h", f.bias_std, u::kDegPerHourToRadPerSec);
    y.put("segments", f.segments);
    y.num("chi2_per_dof", f.chi2_per_dof, 1.0, 4);
    y.out << YAML::Key << "linearity" << YAML::Value << YAML::BeginSeq;
    for (const calib::RateResidual& res : f.residuals) {
      y.out << YAML::Flow << YAML::BeginMap;
      y.num("rate_deg_s", res.commanded, u::kDegToRad);
      y.num("residual_deg_h", res.residual, u::kDegPerHourToRadPerSec, 4);
      y.num("residual_ppm", res.relative, u::kPpm, 4);
      y.num("std_error_deg_h", res.std_error, u::kDegPerHourToRadPerSec, 3);
      y.out << YAML::EndMap;
    }
    y.out << YAML::EndSeq;
    Eigen::Vector3d cross = f.cross, cross_std = f.cross_std;
    y.vec("cross_axis_mrad", cross, kMrad);
    y.vec("cross_axis_std_mrad", cross_std, kMrad);
    y.out << YAML::EndMap;
  }
  y.out << YAML::EndMap;
  y.out << YAML::Comment("M: row = sensor axis, column = table axis; untested columns are 0");
  matrix(y, "misalignment_mrad", r.misalignment, kMrad);
  matrix(y, "misalignment_std_mrad", r.misalignment_std, kMrad);
  y.put("misalignment_complete", r.misalignment_complete);
  y.out << YAML::Key << "segments" << YAML::Value << YAML::BeginSeq;
  for (const calib::RateSegment& s : r.segments) {
    y.out << YAML::Flow << YAML::BeginMap;
    y.put("axis", kAxes[s.axis]);
    y.num("rate_deg_s", s.commanded, u::kDegToRad);
    y.num("t0_s", secondsBetween(src.log_start, s.mean.t0), 1.0, 9);
    y.num("t1_s", secondsBetween(src.log_start, s.mean.t1), 1.0, 9);
    y.put("samples", s.mean.samples);
    y.vec("mean_deg_s", s.mean.w_mean, u::kDegToRad, 9);
    y.out << YAML::EndMap;
  }
  y.out << YAML::EndSeq;
  y.out << YAML::Comment("run config initial sensor errors (untested axes: 0)");
  y.out << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
  y.vec("gyro_bias_deg_h", bias, u::kDegPerHourToRadPerSec, 8);
  y.vec("gyro_scale_ppm", scale, u::kPpm, 8);
  y.out << YAML::EndMap;
  std::vector<std::string> notes = r.notes;
  if (tested[0] && tested[1] && tested[2]) {
    // The scale factors are constants (docs/ekf.md#sensor-error-model): prior = the calibration's
    // 1-sigma, drift a tenth of it, as imu::noiseFromErrorModel does for a known scale factor.
    y.out << YAML::Comment("run config imu.noise: the prior of the initial gyro scale factors");
    y.out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
    y.out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
    y.vec("gyro_scale_initial_std_ppm", scale_std, u::kPpm, 8);
    y.vec("gyro_scale_std_ppm", imu::kScaleDriftFraction * scale_std, u::kPpm, 8);
    y.out << YAML::EndMap << YAML::EndMap;
  } else {
    notes.push_back("imu.noise not written: the gyro scale prior needs all three axes on the table "
                    "(--axis x,y,z)");
  }
  y.notes(notes);
  y.out << YAML::EndMap;
  std::optional<io::detail::AtomicTextFile> file;
  if (Status s = finish(y, path, file); !s) return s;
  return file->commit();
}

Status writeMultiPositionReport(const std::string& path, const CalibSource& src,
                                const calib::MultiPositionResult& r,
                                const std::optional<InRunInstability>& in_run) {
  Yaml y;
  y.out << YAML::Comment("tandem calib multi-position: accelerometer and gyro errors");
  y.out << YAML::BeginMap;
  source(y, src);
  y.num("gravity_m_s2", r.gravity, 1.0, 9);
  y.vec("accel_bias_mg", r.accel_bias, kMilliG);
  y.vec("accel_bias_std_mg", r.accel_bias_std, kMilliG);
  y.vec("accel_scale_ppm", r.accel_scale, u::kPpm);
  y.vec("accel_scale_std_ppm", r.accel_scale_std, u::kPpm);
  y.out << YAML::Comment("M: row = sensor axis, column = reference axis (the fixture's)");
  matrix(y, "accel_misalignment_mrad", r.accel_misalignment, kMrad);
  matrix(y, "accel_misalignment_std_mrad", r.accel_misalignment_std, kMrad);
  y.vec("accel_residual_rms_mg", r.accel_residual_rms, kMilliG);
  y.vec("gyro_bias_deg_h", r.gyro_bias, u::kDegPerHourToRadPerSec);
  y.vec("gyro_bias_std_deg_h", r.gyro_bias_std, u::kDegPerHourToRadPerSec);
  y.out << YAML::Key << "gyro_earth_rate_removed" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (bool removed : r.gyro_earth_removed) y.out << removed;
  y.out << YAML::EndSeq;
  y.out << YAML::Key << "positions" << YAML::Value << YAML::BeginSeq;
  for (const calib::PositionSegment& s : r.segments) {
    y.out << YAML::Flow << YAML::BeginMap;
    y.put("label", s.label);
    y.num("t0_s", secondsBetween(src.log_start, s.mean.t0), 1.0, 9);
    y.num("t1_s", secondsBetween(src.log_start, s.mean.t1), 1.0, 9);
    y.put("samples", s.mean.samples);
    y.vec("f_mean_m_s2", s.mean.f_mean, 1.0, 9);
    y.vec("f_ref_m_s2", s.f_ref, 1.0, 9);
    y.vec("w_mean_deg_h", s.mean.w_mean, u::kDegPerHourToRadPerSec, 6);
    y.out << YAML::EndMap;
  }
  y.out << YAML::EndSeq;
  y.out << YAML::Comment("run config initial sensor errors");
  y.out << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
  y.vec("accel_bias_mgal", r.accel_bias, u::kMilliGalToMPerSec2, 8);
  y.vec("accel_scale_ppm", r.accel_scale, u::kPpm, 8);
  y.vec("gyro_bias_deg_h", r.gyro_bias, u::kDegPerHourToRadPerSec, 8);
  y.out << YAML::EndMap;
  multiPositionNoise(y, src, r, in_run);
  std::vector<std::string> notes = r.notes;
  notes.push_back(in_run ? "bias prior std = sqrt(sigma^2 + 2 B^2 + K^2 D / 3), B and K the in-run "
                               "instability and random walk of " +
                               in_run->file +
                               ": the calibration error, two independent in-run values (test and "
                               "drive) and the walk over the test (D from the log start); the walk "
                               "between test and drive in one power-up (K^2 dt) and a turn-on bias "
                               "that does not repeat between power-ups are not included"
                         : "no --allan: no bias prior stds (they need the in-run instability)");
  y.notes(notes);
  y.out << YAML::EndMap;
  std::optional<io::detail::AtomicTextFile> file;
  if (Status s = finish(y, path, file); !s) return s;
  return file->commit();
}

}  // namespace tandem::config
