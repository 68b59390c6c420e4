// io::readImuRatesCsv on arbitrary bytes: an error or finite, increasing samples.
#include "fuzz_support.h"
#include "tandem/io/imu_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tandem::fuzz::expect;
  const std::string path = tandem::fuzz::writeInput(data, size, "imu.csv");
  tandem::io::ReadReport report;
  const auto read = tandem::io::readImuRatesCsv(path, 100.0, &report);
  if (!read) return 0;
  for (std::size_t k = 0; k < read.value().size(); ++k) {
    const auto& s = read.value()[k];
    expect(s.w_ib.allFinite() && s.f_ib.allFinite(), "non-finite rate sample");
    if (k > 0) expect(read.value()[k - 1].t < s.t, "rate times not increasing");
  }
  return 0;
}
