// io::readGnssI2nav on arbitrary bytes: an error or finite epochs with positive stds
// and increasing times.
#include "gnss_check.h"
#include "tandem/io/gnss_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tandem::fuzz::writeInput(data, size, "gnss.txt");
  tandem::io::ReadReport report;
  const auto read = tandem::io::readGnssI2nav(path, &report);
  if (read) tandem::fuzz::checkGnssEpochs(read.value());
  return 0;
}
