// config::loadScenarioKind (the dispatch of `tandem sim`) and config::loadCalibScenario
// (static, rate_table, multi_position) on arbitrary bytes.
#include "fuzz_support.h"
#include "tandem/config/calib_scenario_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "calib.yaml");
  (void)tandem::config::loadScenarioKind(path);
  (void)tandem::config::loadCalibScenario(path);
  return 0;
}
