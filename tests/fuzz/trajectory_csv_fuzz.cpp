// io::readTandemCsv on arbitrary bytes.
#include "trajectory_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "ekf.csv");
  if (const auto read = tandem::io::readTandemCsv(path)) tandem::fuzz::checkTrajectory(read.value());
  return 0;
}
