// io::loadScenarioKind (the dispatch of `tandem sim`) and io::loadCalibScenario
// (static, rate_table, multi_position) on arbitrary bytes.
#include "fuzz_support.h"
#include "tandem/io/calib_scenario_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "calib.yaml");
  (void)tandem::io::loadScenarioKind(path);
  (void)tandem::io::loadCalibScenario(path);
  return 0;
}
