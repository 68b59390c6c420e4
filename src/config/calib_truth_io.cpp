// The truth file of a simulated calibration log (calib_scenario_config.h):
// SI -> the datasheet units of the `tandem calib` reports (calib_io.h), once,
// here. 10 significant digits: the truth is compared, not pasted.
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>

#include "tandem/core/units.h"
#include "tandem/config/calib_scenario_config.h"
#include "tandem/io/text_writer.h"

namespace tandem::config {
namespace {

namespace u = units;
constexpr double kMrad = 1e-3;
constexpr double kRrwSiPerDegHourSqrtHour = u::kDegPerHourToRadPerSec / u::kSqrtSecondsPerHour;

class TruthYaml {
 public:
  YAML::Emitter out;
  std::string bad_key;

  void num(const std::string& key, double si, double si_per_unit) {
    out << YAML::Key << key << YAML::Value << text(key, si / si_per_unit);
  }
  void vec(const std::string& key, const Eigen::Vector3d& si, double si_per_unit) {
    out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 3; ++k) out << text(key, si[k] / si_per_unit);
    out << YAML::EndSeq;
  }
  void matrix(const std::string& key, const Eigen::Matrix3d& si, double si_per_unit) {
    out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (int r = 0; r < 3; ++r) {
      out << YAML::Flow << YAML::BeginSeq;
      for (int c = 0; c < 3; ++c) out << text(key, si(r, c) / si_per_unit);
      out << YAML::EndSeq;
    }
    out << YAML::EndSeq;
  }

 private:
  std::string text(const std::string& key, double v) {
    if (!std::isfinite(v)) {
      if (bad_key.empty()) bad_key = key;
      v = 0.0;
    }
    char buffer[40];
    const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, 10);
    return std::string(buffer, r.ptr);
  }
};

void noise(TruthYaml& y, const imu::ImuErrorModel& m, const sim::FlickerBias& flicker) {
  y.out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  y.vec("arw_deg_sqrt_h", m.arw, u::kDegPerSqrtHourToRadPerSqrtSec);
  y.vec("vrw_m_s_sqrt_h", m.vrw, u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec);
  y.vec("gyro_bias_instability_deg_h", flicker.gyro, u::kDegPerHourToRadPerSec);
  y.vec("accel_bias_instability_mgal", flicker.accel, u::kMilliGalToMPerSec2);
  y.vec("gyro_gauss_markov_std_deg_h", m.gyro_gm_std, u::kDegPerHourToRadPerSec);
  y.vec("accel_gauss_markov_std_mgal", m.accel_gm_std, u::kMilliGalToMPerSec2);
  y.num("gauss_markov_corr_time_s", m.gm_corr_time, 1.0);
  y.vec("gyro_rrw_deg_h_sqrt_h", m.gyro_rrw, kRrwSiPerDegHourSqrtHour);
  y.vec("accel_rrw_m_s2_sqrt_s", m.accel_rrw, 1.0);
  y.vec("gyro_turn_on_std_deg_h", m.gyro_turn_on_std, u::kDegPerHourToRadPerSec);
  y.vec("accel_turn_on_std_mg", m.accel_turn_on_std, u::kMilliGToMPerSec2);
  y.out << YAML::EndMap;
}

void errors(TruthYaml& y, const sim::CalibrationLog& log) {
  y.out << YAML::Key << "errors" << YAML::Value << YAML::BeginMap;
  y.vec("gyro_bias_deg_h", log.gyro_bias_mean, u::kDegPerHourToRadPerSec);
  y.vec("accel_bias_mg", log.accel_bias_mean, u::kMilliGToMPerSec2);
  y.vec("gyro_scale_ppm", log.gyro_scale, u::kPpm);
  y.vec("accel_scale_ppm", log.accel_scale, u::kPpm);
  y.matrix("gyro_misalignment_mrad", log.gyro_misalignment, kMrad);
  y.matrix("accel_misalignment_mrad", log.accel_misalignment, kMrad);
  y.out << YAML::EndMap;
}

}  // namespace

Status writeCalibrationTruth(const std::string& path, const CalibScenario& s,
                             const sim::CalibrationLog& log, const std::string& calib_command) {
  const sim::LogCommon& c = s.common();
  TruthYaml y;
  y.out << YAML::BeginMap;
  y.out << YAML::Key << "name" << YAML::Value << s.name;
  y.out << YAML::Key << "kind" << YAML::Value << scenarioKindName(s.kind);
  y.out << YAML::Key << "grade" << YAML::Value << (s.grade ? imu::gradeName(*s.grade) : "none");
  y.out << YAML::Key << "seed" << YAML::Value << c.errors.seed;
  y.num("rate_hz", c.rate_hz, 1.0);
  y.num("lat_deg", c.site.lat, u::kDegToRad);
  y.num("h_m", c.site.h, 1.0);
  y.out << YAML::Key << "samples" << YAML::Value << log.measured.size();
  noise(y, c.errors.model, c.errors.flicker);
  errors(y, log);
  y.out << YAML::Key << "calib_command" << YAML::Value << calib_command;
  y.out << YAML::Key << "notes" << YAML::Value << YAML::BeginSeq
        << "bias_instability: the flicker bias B of IEEE 952 (Allan floor 0.664 B), 0 = none"
        << "errors.*_bias: the mean over the log of every injected bias term"
        << "misalignment: off-diagonal, row = sensor axis, column = true axis" << YAML::EndSeq;
  y.out << YAML::EndMap;
  if (!y.bad_key.empty()) {
    return fileError(path, 0, "internal: non-finite value for " + y.bad_key + " (not written)");
  }
  if (!y.out.good()) return fileError(path, 0, "internal: YAML emitter: " + y.out.GetLastError());
  auto file = io::detail::AtomicTextFile::open(path);
  if (!file) return file.error();
  file.value().append(y.out.c_str());
  file.value().endLine();
  return file.value().commit();
}

}  // namespace tandem::config
