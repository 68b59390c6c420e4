// The `ekf:` section of a Tandem run config (keys: tandem/io/estimator_config.h).
#include <cmath>

#include "config_sections.h"
#include "tandem/core/units.h"

namespace tandem::config::detail {

void parseEkfSection(const YAML::Node& ekf, YamlFields& f, EkfConfig& out) {
  const std::string s = "ekf";
  f.checkMap(ekf, s,
             {"mode", "gate_probability", "gate_reopen_after", "float_std_factor", "single_std_factor", "lever_rate_window_s",
              "align_min_speed_m_s", "align_static_speed_m_s", "align_max_static_s", "gyrocompass", "gsf_models", "gsf_yaw_std_deg", "nhc",
              "nhc_std_m_s", "nhc_rate_hz", "nhc_lever_arm_m", "nhc_mounting_rpy_deg", "zupt", "zupt_rate_hz", "zupt_std_m_s", "zaru_std_deg_s",
              "static_window_s", "static_gyro_std_deg_s", "static_accel_std_m_s2", "static_max_rate_deg_s"});
  f.choice(ekf, s, "mode", {"feedback", "feedforward"}, out.mode);
  f.number(ekf, s, "gate_probability", 1.0, Sign::kNonNegative, Need::kOptional,
           out.gate_probability);
  double reopen = out.gate_reopen_after;
  f.number(ekf, s, "gate_reopen_after", 1.0, Sign::kNonNegative, Need::kOptional, reopen);
  f.number(ekf, s, "float_std_factor", 1.0, Sign::kPositive, Need::kOptional,
           out.float_std_factor);
  f.number(ekf, s, "single_std_factor", 1.0, Sign::kPositive, Need::kOptional,
           out.single_std_factor);
  f.number(ekf, s, "lever_rate_window_s", 1.0, Sign::kNonNegative, Need::kOptional,
           out.lever_rate_window);
  f.number(ekf, s, "align_min_speed_m_s", 1.0, Sign::kPositive, Need::kOptional,
           out.align_min_speed);
  f.number(ekf, s, "align_static_speed_m_s", 1.0, Sign::kPositive, Need::kOptional,
           out.align_static_speed);
  f.number(ekf, s, "align_max_static_s", 1.0, Sign::kPositive, Need::kOptional,
           out.align_max_static);
  f.boolean(ekf, s, "gyrocompass", out.gyrocompass);
  double models = out.gsf_models;
  f.number(ekf, s, "gsf_models", 1.0, Sign::kPositive, Need::kOptional, models);
  f.number(ekf, s, "gsf_yaw_std_deg", units::kDegToRad, Sign::kPositive, Need::kOptional,
           out.gsf_yaw_std);
  f.boolean(ekf, s, "nhc", out.nhc);
  f.vector2(ekf, s, "nhc_std_m_s", 1.0, Sign::kPositive, true, out.nhc_std);
  f.number(ekf, s, "nhc_rate_hz", 1.0, Sign::kPositive, Need::kOptional, out.nhc_rate_hz);
  f.vector3(ekf, s, "nhc_lever_arm_m", 1.0, Sign::kAny, false, out.nhc_p_b_c_b);
  f.vector3(ekf, s, "nhc_mounting_rpy_deg", units::kDegToRad, Sign::kAny, false, out.nhc_mounting_rpy);
  const double deg = units::kDegToRad;
  f.boolean(ekf, s, "zupt", out.zupt);
  f.number(ekf, s, "zupt_rate_hz", 1.0, Sign::kPositive, Need::kOptional, out.zupt_rate_hz);
  f.number(ekf, s, "zupt_std_m_s", 1.0, Sign::kPositive, Need::kOptional, out.zupt_std);
  f.number(ekf, s, "zaru_std_deg_s", deg, Sign::kNonNegative, Need::kOptional, out.zaru_std);
  f.number(ekf, s, "static_window_s", 1.0, Sign::kPositive, Need::kOptional, out.static_window);
  f.number(ekf, s, "static_gyro_std_deg_s", deg, Sign::kPositive, Need::kOptional,
           out.static_gyro_std);
  f.number(ekf, s, "static_accel_std_m_s2", 1.0, Sign::kPositive, Need::kOptional,
           out.static_accel_std);
  f.number(ekf, s, "static_max_rate_deg_s", deg, Sign::kPositive, Need::kOptional,
           out.static_max_rate);
  if (!f.ok()) return;
  if (out.gate_probability >= 1.0) {
    f.fail(ekf["gate_probability"], "ekf.gate_probability must be below 1 (0 disables the gate)");
    return;
  }
  if (!(std::fabs(reopen) <= 1e9) || reopen != std::floor(reopen)) {  // bounded before the int cast
    f.fail(ekf["gate_reopen_after"], "ekf.gate_reopen_after must be a whole number of epochs (at most 1e9)");
    return;
  }
  out.gate_reopen_after = static_cast<int>(reopen);
  if (!(models >= 2.0 && models <= 360.0) || models != std::floor(models)) {
    f.fail(ekf["gsf_models"], "ekf.gsf_models must be a whole number of yaw hypotheses in [2, 360]");
    return;
  }
  out.gsf_models = static_cast<int>(models);
}

void emitEkfSection(YAML::Emitter& out, const EkfConfig& c) {
  const EkfConfig d;
  const double deg = units::kDegToRad;
  SectionEmitter e(out, "ekf");
  e.text("mode", c.mode, d.mode);
  e.number("gate_probability", c.gate_probability, d.gate_probability);
  e.number("gate_reopen_after", c.gate_reopen_after, d.gate_reopen_after);
  e.number("float_std_factor", c.float_std_factor, d.float_std_factor);
  e.number("single_std_factor", c.single_std_factor, d.single_std_factor);
  e.number("lever_rate_window_s", c.lever_rate_window, d.lever_rate_window);
  e.number("align_min_speed_m_s", c.align_min_speed, d.align_min_speed);
  e.number("align_static_speed_m_s", c.align_static_speed, d.align_static_speed);
  e.number("align_max_static_s", c.align_max_static, d.align_max_static);
  e.boolean("gyrocompass", c.gyrocompass, d.gyrocompass);
  e.number("gsf_models", c.gsf_models, d.gsf_models);
  e.number("gsf_yaw_std_deg", c.gsf_yaw_std, d.gsf_yaw_std, deg);
  e.boolean("nhc", c.nhc, d.nhc);
  e.vector2("nhc_std_m_s", c.nhc_std, d.nhc_std);
  e.number("nhc_rate_hz", c.nhc_rate_hz, d.nhc_rate_hz);
  e.vector3("nhc_lever_arm_m", c.nhc_p_b_c_b, d.nhc_p_b_c_b);
  e.vector3("nhc_mounting_rpy_deg", c.nhc_mounting_rpy, d.nhc_mounting_rpy, deg);
  e.boolean("zupt", c.zupt, d.zupt);
  e.number("zupt_rate_hz", c.zupt_rate_hz, d.zupt_rate_hz);
  e.number("zupt_std_m_s", c.zupt_std, d.zupt_std);
  e.number("zaru_std_deg_s", c.zaru_std, d.zaru_std, deg);
  e.number("static_window_s", c.static_window, d.static_window);
  e.number("static_gyro_std_deg_s", c.static_gyro_std, d.static_gyro_std, deg);
  e.number("static_accel_std_m_s2", c.static_accel_std, d.static_accel_std);
  e.number("static_max_rate_deg_s", c.static_max_rate, d.static_max_rate, deg);
}

}  // namespace tandem::config::detail
