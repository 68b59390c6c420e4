// config::loadScenario (drive scenarios) on arbitrary bytes.
#include "fuzz_support.h"
#include "tandem/config/scenario_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "scenario.yaml");
  (void)tandem::config::loadScenario(path);
  return 0;
}
