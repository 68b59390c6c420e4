// The `ekf:` section of a Tandem run config (keys: tandem/config/estimator_config.h), one key table
// for the parser and the writer.
#include "section_keys.h"
#include "tandem/core/units.h"

namespace tandem::config::detail {
namespace {

using E = EkfConfig;

const std::vector<SectionKey<E>>& ekfKeys() {
  const double deg = units::kDegToRad;
  static const std::vector<SectionKey<E>> keys = {
      choiceKey<E>("mode", &E::mode, {"feedback", "feedforward"}),
      numberKey<E>("gate_probability", &E::gate_probability, Sign::kNonNegative),
      wholeKey<E>("gate_reopen_after", &E::gate_reopen_after, 0.0),
      numberKey<E>("float_std_factor", &E::float_std_factor, Sign::kPositive),
      numberKey<E>("single_std_factor", &E::single_std_factor, Sign::kPositive),
      numberKey<E>("lever_rate_window_s", &E::lever_rate_window, Sign::kNonNegative),
      numberKey<E>("align_min_speed_m_s", &E::align_min_speed, Sign::kPositive),
      numberKey<E>("align_static_speed_m_s", &E::align_static_speed, Sign::kPositive),
      numberKey<E>("align_max_static_s", &E::align_max_static, Sign::kPositive),
      flagKey<E>("gyrocompass", &E::gyrocompass),
      wholeKey<E>("gsf_models", &E::gsf_models, 2.0, 360.0),  // yaw hypotheses
      numberKey<E>("gsf_yaw_std_deg", &E::gsf_yaw_std, Sign::kPositive, deg),
      flagKey<E>("gsf_nhc", &E::gsf_nhc),
      flagKey<E>("nhc", &E::nhc),
      vectorKey<E>("nhc_std_m_s", &E::nhc_std, Sign::kPositive, true),
      numberKey<E>("nhc_rate_hz", &E::nhc_rate_hz, Sign::kPositive),
      vectorKey<E>("nhc_lever_arm_m", &E::nhc_p_b_c_b, Sign::kAny, false),
      vectorKey<E>("nhc_mounting_rpy_deg", &E::nhc_mounting_rpy, Sign::kAny, false, deg),
      flagKey<E>("zupt", &E::zupt),
      numberKey<E>("zupt_rate_hz", &E::zupt_rate_hz, Sign::kPositive),
      numberKey<E>("zupt_std_m_s", &E::zupt_std, Sign::kPositive),
      numberKey<E>("zaru_std_deg_s", &E::zaru_std, Sign::kNonNegative, deg),
      numberKey<E>("static_window_s", &E::static_window, Sign::kPositive),
      numberKey<E>("static_gyro_std_deg_s", &E::static_gyro_std, Sign::kPositive, deg),
      numberKey<E>("static_accel_std_m_s2", &E::static_accel_std, Sign::kPositive),
      numberKey<E>("static_max_rate_deg_s", &E::static_max_rate, Sign::kPositive, deg),
  };
  return keys;
}

}  // namespace

void parseEkfSection(const YAML::Node& ekf, YamlFields& f, EkfConfig& out) {
  parseKeys(ekfKeys(), ekf, "ekf", f, out);
  if (f.ok() && out.gate_probability >= 1.0) {
    f.fail(ekf["gate_probability"], "ekf.gate_probability must be below 1 (0 disables the gate)");
  }
}

void emitEkfSection(YAML::Emitter& out, const EkfConfig& c) { emitKeys(ekfKeys(), out, "ekf", c); }

}  // namespace tandem::config::detail
