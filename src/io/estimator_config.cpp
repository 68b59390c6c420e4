#include "tandem/io/estimator_config.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "tandem/core/units.h"
#include "yaml_fields.h"

namespace tandem::io {

Result<EkfConfig> loadEkfConfig(const RunConfig& config) {
  EkfConfig out;
  if (config.reserved_sections.count("ekf") == 0) return out;
  const Result<YAML::Node> loaded = detail::loadYamlFile(config.source_path, "config file");
  if (!loaded) return loaded.error();
  const YAML::Node& root = loaded.value();
  const YAML::Node ekf = root["ekf"];
  detail::YamlFields f(config.source_path);
  const std::string s = "ekf";
  f.checkMap(ekf, s,
             {"mode", "gate_probability", "gate_reopen_after", "float_std_factor", "single_std_factor",
              "align_min_speed_m_s", "align_static_speed_m_s", "align_max_static_s", "gyrocompass", "gsf_models", "gsf_yaw_std_deg", "nhc",
              "nhc_std_m_s", "nhc_rate_hz", "nhc_lever_arm_m", "nhc_mounting_rpy_deg", "zupt", "zupt_rate_hz", "zupt_std_m_s", "zaru_std_deg_s",
              "static_window_s", "static_gyro_std_deg_s", "static_accel_std_m_s2", "static_max_rate_deg_s"});
  f.choice(ekf, s, "mode", {"feedback", "feedforward"}, out.mode);
  f.number(ekf, s, "gate_probability", 1.0, detail::Sign::kNonNegative, detail::Need::kOptional,
           out.gate_probability);
  double reopen = out.gate_reopen_after;
  f.number(ekf, s, "gate_reopen_after", 1.0, detail::Sign::kNonNegative, detail::Need::kOptional, reopen);
  f.number(ekf, s, "float_std_factor", 1.0, detail::Sign::kPositive, detail::Need::kOptional,
           out.float_std_factor);
  f.number(ekf, s, "single_std_factor", 1.0, detail::Sign::kPositive, detail::Need::kOptional,
           out.single_std_factor);
  f.number(ekf, s, "align_min_speed_m_s", 1.0, detail::Sign::kPositive, detail::Need::kOptional,
           out.align_min_speed);
  f.number(ekf, s, "align_static_speed_m_s", 1.0, detail::Sign::kPositive, detail::Need::kOptional,
           out.align_static_speed);
  f.number(ekf, s, "align_max_static_s", 1.0, detail::Sign::kPositive, detail::Need::kOptional,
           out.align_max_static);
  f.boolean(ekf, s, "gyrocompass", out.gyrocompass);
  double models = out.gsf_models;
  f.number(ekf, s, "gsf_models", 1.0, detail::Sign::kPositive, detail::Need::kOptional, models);
  f.number(ekf, s, "gsf_yaw_std_deg", units::kDegToRad, detail::Sign::kPositive, detail::Need::kOptional,
           out.gsf_yaw_std);
  f.boolean(ekf, s, "nhc", out.nhc);
  f.vector2(ekf, s, "nhc_std_m_s", 1.0, detail::Sign::kPositive, true, out.nhc_std);
  f.number(ekf, s, "nhc_rate_hz", 1.0, detail::Sign::kPositive, detail::Need::kOptional, out.nhc_rate_hz);
  f.vector3(ekf, s, "nhc_lever_arm_m", 1.0, detail::Sign::kAny, false, out.nhc_p_b_c_b);
  f.vector3(ekf, s, "nhc_mounting_rpy_deg", units::kDegToRad, detail::Sign::kAny, false, out.nhc_mounting_rpy);
  const double deg = units::kDegToRad;
  f.boolean(ekf, s, "zupt", out.zupt);
  f.number(ekf, s, "zupt_rate_hz", 1.0, detail::Sign::kPositive, detail::Need::kOptional, out.zupt_rate_hz);
  f.number(ekf, s, "zupt_std_m_s", 1.0, detail::Sign::kPositive, detail::Need::kOptional, out.zupt_std);
  f.number(ekf, s, "zaru_std_deg_s", deg, detail::Sign::kNonNegative, detail::Need::kOptional, out.zaru_std);
  f.number(ekf, s, "static_window_s", 1.0, detail::Sign::kPositive, detail::Need::kOptional, out.static_window);
  f.number(ekf, s, "static_gyro_std_deg_s", deg, detail::Sign::kPositive, detail::Need::kOptional,
           out.static_gyro_std);
  f.number(ekf, s, "static_accel_std_m_s2", 1.0, detail::Sign::kPositive, detail::Need::kOptional,
           out.static_accel_std);
  f.number(ekf, s, "static_max_rate_deg_s", deg, detail::Sign::kPositive, detail::Need::kOptional,
           out.static_max_rate);
  if (!f.ok()) return f.error();
  if (out.gate_probability >= 1.0) {
    f.fail(ekf["gate_probability"], "ekf.gate_probability must be below 1 (0 disables the gate)");
    return f.error();
  }
  if (!(std::fabs(reopen) <= 1e9) || reopen != std::floor(reopen)) {  // bounded before the int cast
    f.fail(ekf["gate_reopen_after"], "ekf.gate_reopen_after must be a whole number of epochs (at most 1e9)");
    return f.error();
  }
  out.gate_reopen_after = static_cast<int>(reopen);
  if (!(models >= 2.0 && models <= 360.0) || models != std::floor(models)) {
    f.fail(ekf["gsf_models"], "ekf.gsf_models must be a whole number of yaw hypotheses in [2, 360]");
    return f.error();
  }
  out.gsf_models = static_cast<int>(models);
  return out;
}

}  // namespace tandem::io
