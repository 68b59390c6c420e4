// Writer of `tandem calib allan`'s report (see calib_io.h): allan.yaml with the figures, fits, the
// drift block and the imu.noise block; the curves as CSV.
#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>

#include "calib_yaml.h"
#include "tandem/core/units.h"
#include "tandem/imu/imu_model.h"
#include "tandem/config/calib_io.h"
#include "tandem/io/text_writer.h"

namespace tandem::config {
using namespace calib_yaml;  // NOLINT: the report helpers of this module
namespace u = units;
namespace {

// ---- Allan --------------------------------------------------------------

using Pick = const calib::TermFit& (*)(const calib::AxisAllanFit&);
const calib::TermFit& white(const calib::AxisAllanFit& f) { return f.white; }
const calib::TermFit& flat(const calib::AxisAllanFit& f) { return f.bias_instability; }
const calib::TermFit& walk(const calib::AxisAllanFit& f) { return f.random_walk; }

void figure(Yaml& y, const char* key, const std::array<calib::AxisAllanFit, 3>& fits, Pick pick,
            double si_per_unit) {
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) v[a] = pick(fits[a]).value;
  y.vec(key, v, si_per_unit);
}

void statuses(Yaml& y, const char* key, const std::array<calib::AxisAllanFit, 3>& fits, Pick pick) {
  y.out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int a = 0; a < 3; ++a) y.out << statusName(pick(fits[a]).status);
  y.out << YAML::EndSeq;
}

void term(Yaml& y, const char* key, const calib::TermFit& t) {
  y.out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  y.put("status", statusName(t.status));
  if (t.points > 0) {
    y.out << YAML::Key << "tau_s" << YAML::Value << YAML::Flow << YAML::BeginSeq
          << significant(t.tau_lo, 6) << significant(t.tau_hi, 6) << YAML::EndSeq;
    y.put("points", t.points);
    y.num("free_slope", t.free_slope, 1.0, 4);
    y.num("rms_residual_pct", t.rms_residual, 0.01, 3);
  }
  y.out << YAML::EndMap;
}

void channelFits(Yaml& y, const std::string& name, const calib::AxisAllanFit& f,
                 double si_per_csv) {
  y.out << YAML::Key << name << YAML::Value << YAML::BeginMap;
  term(y, "white", f.white);
  term(y, "bias_instability", f.bias_instability);
  term(y, "random_walk", f.random_walk);
  y.num("tau_lowest_point_s", f.tau_min, 1.0);
  y.out << YAML::Key << "gauss_markov" << YAML::Value << YAML::Flow << YAML::BeginMap;
  y.put("valid", f.gauss_markov.valid);
  y.num(si_per_csv == 1.0 ? "sigma_mgal" : "sigma_deg_h", f.gauss_markov.sigma,
        si_per_csv == 1.0 ? u::kMilliGalToMPerSec2 : u::kDegPerHourToRadPerSec);
  y.num("corr_time_s", f.gauss_markov.corr_time, 1.0);
  y.num("rms_residual_pct", f.gauss_markov.rms_residual, 0.01, 3);
  y.out << YAML::EndMap;
  // Plot lines in the CSV units: sigma = white/sqrt(tau), flat, rw*sqrt(tau/3).
  y.out << YAML::Key << "lines" << YAML::Value << YAML::Flow << YAML::BeginMap;
  y.num("white_at_1s", f.white.value, si_per_csv);
  y.num("flat", f.adev_min, si_per_csv);
  y.num("rw_at_3s", f.random_walk.value, si_per_csv);
  y.out << YAML::EndMap;
  y.notes(f.notes);
  y.out << YAML::EndMap;
}

void noiseBlock(Yaml& y, const imu::ImuNoise& n) {
  y.out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  y.out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  y.vec("arw_deg_sqrt_h", n.arw, u::kDegPerSqrtHourToRadPerSqrtSec, 15);
  y.vec("vrw_m_s_sqrt_h", n.vrw, u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec, 15);
  y.vec("gyro_bias_std_deg_h", n.gyro_bias_std, u::kDegPerHourToRadPerSec, 15);
  y.vec("accel_bias_std_mgal", n.accel_bias_std, u::kMilliGalToMPerSec2, 15);
  y.num("corr_time_h", n.corr_time, u::kSecondsPerHour, 15);
  y.out << YAML::EndMap << YAML::EndMap;
}

// The in-run drift read off the curves (calib::DriftReading), from which imu.noise is made.
void driftBlock(Yaml& y, const calib::ImuAllanFit& fit) {
  y.out << YAML::Key << "drift" << YAML::Value << YAML::BeginMap;
  y.vec("gyro_instability_deg_h", fit.gyro_drift.instability, u::kDegPerHourToRadPerSec, 15);
  y.vec("gyro_drift_gm_std_deg_h", fit.gyro_drift.gm_std, u::kDegPerHourToRadPerSec, 15);
  y.vec("gyro_drift_gm_corr_time_s", fit.gyro_drift.gm_corr_time, 1.0);
  y.vec("gyro_rrw_deg_h_sqrt_h", fit.gyro_drift.rrw, kRadPerSecPerSqrtSecPerDegHourSqrtHour, 15);
  y.vec("accel_instability_mgal", fit.accel_drift.instability, u::kMilliGalToMPerSec2, 15);
  y.vec("accel_drift_gm_std_mgal", fit.accel_drift.gm_std, u::kMilliGalToMPerSec2, 15);
  y.vec("accel_drift_gm_corr_time_s", fit.accel_drift.gm_corr_time, 1.0);
  y.vec("accel_rrw_m_s2_sqrt_s", fit.accel_drift.rrw, 1.0, 15);
  y.out << YAML::EndMap;
}

Status curveCsv(const std::string& path, const calib::AllanCurves& curves, bool gyro,
                std::optional<io::detail::AtomicTextFile>& file) {
  auto opened = io::detail::AtomicTextFile::open(path);
  if (!opened) return opened.error();
  file.emplace(std::move(opened.value()));
  const char* unit = gyro ? "deg_h" : "m_s2";
  const double si = gyro ? u::kDegPerHourToRadPerSec : 1.0;
  file->append("tau_s,clusters,rel_error");
  for (const char* a : kAxes) file->append(std::string(",") + a + "_" + unit);
  for (const char* a : kAxes) {
    file->append(std::string(",") + a + "_lo_" + unit + "," + a + "_hi_" + unit);
  }
  file->endLine();
  for (const calib::AllanPoint& p : curves.points) {
    const Eigen::Vector3d adev = (gyro ? p.gyro_adev : p.accel_adev) / si;
    if (!adev.allFinite() || !std::isfinite(p.rel_error)) {
      return fileError(path, 0, "internal: non-finite Allan deviation (not written)");
    }
    file->append(significant(p.tau, 8) + "," + significant(p.clusters, 6) + "," +
                 significant(p.rel_error, 4));
    for (int a = 0; a < 3; ++a) file->append("," + significant(adev[a], 7));
    for (int a = 0; a < 3; ++a) {
      file->append("," + significant(adev[a] * std::max(0.0, 1.0 - p.rel_error), 7) + "," +
                   significant(adev[a] * (1.0 + p.rel_error), 7));
    }
    file->endLine();
  }
  return Ok{};
}


}  // namespace

Status writeAllanReport(const std::string& dir, const CalibSource& src,
                        const calib::AllanCurves& curves, const calib::ImuAllanFit& fit) {
  namespace fs = std::filesystem;
  Yaml y;
  y.out << YAML::Comment("tandem calib allan: overlapping Allan deviation of a static log");
  y.out << YAML::BeginMap;
  source(y, src);
  y.put("samples", curves.samples);
  y.num("duration_s", curves.duration, 1.0);
  y.num("tau0_s", curves.tau0, 1.0);
  y.out << YAML::Key << "tau_range_s" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << significant(curves.points.front().tau, 6) << significant(curves.points.back().tau, 6)
        << YAML::EndSeq;
  figure(y, "arw_deg_sqrt_h", fit.gyro, white, u::kDegPerSqrtHourToRadPerSqrtSec);
  figure(y, "vrw_m_s_sqrt_h", fit.accel, white, u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
  figure(y, "gyro_bias_instability_deg_h", fit.gyro, flat, u::kDegPerHourToRadPerSec);
  figure(y, "accel_bias_instability_mgal", fit.accel, flat, u::kMilliGalToMPerSec2);
  figure(y, "gyro_rrw_deg_h_sqrt_h", fit.gyro, walk, kRadPerSecPerSqrtSecPerDegHourSqrtHour);
  figure(y, "accel_rrw_m_s2_sqrt_s", fit.accel, walk, 1.0);
  y.out << YAML::Key << "status" << YAML::Value << YAML::BeginMap;
  statuses(y, "arw", fit.gyro, white);
  statuses(y, "vrw", fit.accel, white);
  statuses(y, "gyro_bias_instability", fit.gyro, flat);
  statuses(y, "accel_bias_instability", fit.accel, flat);
  statuses(y, "gyro_rrw", fit.gyro, walk);
  statuses(y, "accel_rrw", fit.accel, walk);
  y.out << YAML::EndMap;
  y.out << YAML::Key << "fits" << YAML::Value << YAML::BeginMap;
  for (int a = 0; a < 3; ++a) {
    channelFits(y, std::string("gyro_") + kAxes[a], fit.gyro[a], u::kDegPerHourToRadPerSec);
  }
  for (int a = 0; a < 3; ++a) channelFits(y, std::string("accel_") + kAxes[a], fit.accel[a], 1.0);
  y.out << YAML::EndMap;
  driftBlock(y, fit);
  y.out << YAML::Newline
        << YAML::Comment(
               "paste into a run config: imu.noise, the drift (bias priors: multi_position.yaml "
               "with --allan; scale-factor stds are not observable here and keep their defaults)");
  noiseBlock(y, fit.noise);
  y.notes(fit.notes);
  y.out << YAML::EndMap;

  std::optional<io::detail::AtomicTextFile> yaml_file, gyro_file, accel_file;
  const std::string yaml_path = (fs::path(dir) / "allan.yaml").string();
  if (Status s = finish(y, yaml_path, yaml_file); !s) return s;
  if (Status s = curveCsv((fs::path(dir) / "allan_gyro.csv").string(), curves, true, gyro_file);
      !s) {
    return s;
  }
  if (Status s = curveCsv((fs::path(dir) / "allan_accel.csv").string(), curves, false, accel_file);
      !s) {
    return s;
  }
  for (auto* f : {&gyro_file, &accel_file, &yaml_file}) {
    if (Status s = (*f)->commit(); !s) return s;
  }
  return Ok{};
}

}  // namespace tandem::config
