// The `calibrate:` section of a Tandem run config (keys: tandem/config/calibrate_config.h), one key
// table for the parser and the writer.
#include "section_keys.h"
#include "tandem/core/units.h"

namespace tandem::config::detail {
namespace {

using C = CalibrateConfig;

const std::vector<SectionKey<C>>& calibrateKeys() {
  static const std::vector<SectionKey<C>> keys = {
      flagKey<C>("time_offset", &C::time_offset),
      flagKey<C>("lever_arm", &C::lever_arm),
      flagKey<C>("mounting", &C::mounting),
      numberKey<C>("time_offset_std_s", &C::time_offset_std, Sign::kPositive),
      numberKey<C>("lever_arm_std_m", &C::lever_arm_std, Sign::kPositive),
      numberKey<C>("mounting_std_deg", &C::mounting_std, Sign::kPositive, units::kDegToRad),
  };
  return keys;
}

}  // namespace

void parseCalibrateSection(const YAML::Node& c, YamlFields& f, CalibrateConfig& out) {
  parseKeys(calibrateKeys(), c, "calibrate", f, out);
}

void emitCalibrateSection(YAML::Emitter& out, const CalibrateConfig& c) {
  emitKeys(calibrateKeys(), out, "calibrate", c);
}

}  // namespace tandem::config::detail
