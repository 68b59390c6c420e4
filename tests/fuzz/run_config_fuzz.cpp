// config::loadRunConfig on arbitrary bytes (both dialects, every section: ekf,
// smoother and calibrate are checked by the same parse).
#include "fuzz_support.h"
#include "tandem/config/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "config.yaml");
  (void)tandem::config::loadRunConfig(path);
  return 0;
}
