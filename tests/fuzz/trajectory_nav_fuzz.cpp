// io::readI2navNav and the io::readReference dispatch on arbitrary bytes.
#include "trajectory_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "reference.nav");
  if (const auto read = tandem::io::readI2navNav(path)) tandem::fuzz::checkTrajectory(read.value());
  if (const auto read = tandem::io::readReference(path)) tandem::fuzz::checkTrajectory(read.value());
  return 0;
}
