// The `calibrate:` section of a Tandem run config (keys: tandem/io/calibrate_config.h).
#include "config_sections.h"
#include "tandem/core/units.h"

namespace tandem::config::detail {

void parseCalibrateSection(const YAML::Node& c, YamlFields& f, CalibrateConfig& out) {
  const std::string s = "calibrate";
  f.checkMap(c, s,
             {"time_offset", "lever_arm", "mounting", "time_offset_std_s", "lever_arm_std_m",
              "mounting_std_deg"});
  f.boolean(c, s, "time_offset", out.time_offset);
  f.boolean(c, s, "lever_arm", out.lever_arm);
  f.boolean(c, s, "mounting", out.mounting);
  f.number(c, s, "time_offset_std_s", 1.0, Sign::kPositive, Need::kOptional, out.time_offset_std);
  f.number(c, s, "lever_arm_std_m", 1.0, Sign::kPositive, Need::kOptional, out.lever_arm_std);
  f.number(c, s, "mounting_std_deg", units::kDegToRad, Sign::kPositive, Need::kOptional,
           out.mounting_std);
}

void emitCalibrateSection(YAML::Emitter& out, const CalibrateConfig& c) {
  const CalibrateConfig d;
  SectionEmitter e(out, "calibrate");
  e.boolean("time_offset", c.time_offset, d.time_offset);
  e.boolean("lever_arm", c.lever_arm, d.lever_arm);
  e.boolean("mounting", c.mounting, d.mounting);
  e.number("time_offset_std_s", c.time_offset_std, d.time_offset_std);
  e.number("lever_arm_std_m", c.lever_arm_std, d.lever_arm_std);
  e.number("mounting_std_deg", c.mounting_std, d.mounting_std, units::kDegToRad);
}

}  // namespace tandem::config::detail
