// io::loadRunConfig on arbitrary bytes (both dialects), then the ekf and
// smoother sections it keeps for io::loadEkfConfig / io::loadSmootherConfig.
#include "fuzz_support.h"
#include "tandem/io/config.h"
#include "tandem/io/estimator_config.h"
#include "tandem/io/smoother_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "config.yaml");
  const auto config = tandem::io::loadRunConfig(path);
  if (!config) return 0;
  (void)tandem::io::loadEkfConfig(config.value());
  (void)tandem::io::loadSmootherConfig(config.value());
  return 0;
}
