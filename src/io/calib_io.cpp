// Writers of the `tandem calib` reports (see calib_io.h): SI -> datasheet
// units once, here, with the constants of tandem/core/units.h.
#include "tandem/io/calib_io.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <vector>

#include "tandem/core/units.h"
#include "text_writer.h"

namespace tandem::io {
namespace {

namespace u = units;
constexpr const char* kAxes[] = {"x", "y", "z"};
constexpr double kRadPerSecPerSqrtSecPerDegHourSqrtHour =
    u::kDegPerHourToRadPerSec / u::kSqrtSecondsPerHour;
constexpr double kMrad = 1e-3;
constexpr double kMilliG = u::kMilliGToMPerSec2;

std::string significant(double value, int digits) {
  char text[40];
  const auto r =
      std::to_chars(text, text + sizeof(text), value, std::chars_format::general, digits);
  return std::string(text, r.ptr);
}

// A YAML emitter that refuses non-finite numbers (the first one is reported).
class Yaml {
 public:
  YAML::Emitter out;
  std::string bad_key;

  void num(const std::string& key, double value_si, double si_per_unit, int digits = 6) {
    const double v = value_si / si_per_unit;
    if (!std::isfinite(v) && bad_key.empty()) bad_key = key;
    out << YAML::Key << key << YAML::Value << significant(std::isfinite(v) ? v : 0.0, digits);
  }
  void vec(const std::string& key, const Eigen::Vector3d& value_si, double si_per_unit,
           int digits = 6) {
    out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 3; ++k) {
      const double v = value_si[k] / si_per_unit;
      if (!std::isfinite(v) && bad_key.empty()) bad_key = key;
      out << significant(std::isfinite(v) ? v : 0.0, digits);
    }
    out << YAML::EndSeq;
  }
  template <typename T>
  void put(const std::string& key, const T& value) {
    out << YAML::Key << key << YAML::Value << value;
  }
  void notes(const std::vector<std::string>& notes) {
    out << YAML::Key << "notes" << YAML::Value << YAML::BeginSeq;
    for (const std::string& n : notes) out << n;
    out << YAML::EndSeq;
  }
};

// One matrix row inside a sequence (no key).
void rowInSeq(Yaml& y, const Eigen::Vector3d& v, double si_per_unit) {
  y.out << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < 3; ++k) {
    const double x = v[k] / si_per_unit;
    if (!std::isfinite(x) && y.bad_key.empty()) y.bad_key = "matrix";
    y.out << significant(std::isfinite(x) ? x : 0.0, 6);
  }
  y.out << YAML::EndSeq;
}

void matrix(Yaml& y, const std::string& key, const Eigen::Matrix3d& m, double si_per_unit) {
  y.out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) rowInSeq(y, m.row(r).transpose(), si_per_unit);
  y.out << YAML::EndSeq;
}

void source(Yaml& y, const CalibSource& s) {
  y.out << YAML::Key << "source" << YAML::Value << YAML::BeginMap;
  y.put("file", s.file);
  y.put("format", s.format);
  y.num("rate_hz", s.rate_hz, 1.0);
  if (s.lat) {
    y.num("lat_deg", *s.lat, u::kDegToRad, 10);
    y.num("h_m", s.h, 1.0);
  }
  y.out << YAML::EndMap;
}

Status finish(const Yaml& y, const std::string& path, std::optional<detail::AtomicTextFile>& file) {
  if (!y.bad_key.empty()) {
    return fileError(path, 0, "internal: non-finite value for " + y.bad_key + " (not written)");
  }
  if (!y.out.good()) return fileError(path, 0, "internal: YAML emitter: " + y.out.GetLastError());
  auto opened = detail::AtomicTextFile::open(path);
  if (!opened) return opened.error();
  file.emplace(std::move(opened.value()));
  file->append(y.out.c_str());
  file->endLine();
  return Ok{};
}

const char* statusName(calib::FitStatus s) {
  return s == calib::FitStatus::kFit ? "fit" : "upper_bound";
}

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
                std::optional<detail::AtomicTextFile>& file) {
  auto opened = detail::AtomicTextFile::open(path);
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

  std::optional<detail::AtomicTextFile> yaml_file, gyro_file, accel_file;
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
  for (const calib::AxisRateFit& f : r.axes) {
    bias[f.axis] = f.bias;
    scale[f.axis] = f.scale;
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
  y.notes(r.notes);
  y.out << YAML::EndMap;
  std::optional<detail::AtomicTextFile> file;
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
  std::optional<detail::AtomicTextFile> file;
  if (Status s = finish(y, path, file); !s) return s;
  return file->commit();
}

}  // namespace tandem::io
