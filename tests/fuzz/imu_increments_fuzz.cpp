// io::readImuIncrements on arbitrary bytes: an error or finite, increasing,
// end-stamped increments with positive intervals.
#include "fuzz_support.h"
#include "tandem/io/imu_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tandem::fuzz::expect;
  const std::string path = tandem::fuzz::writeInput(data, size, "imu.txt");
  tandem::io::ReadReport report;
  const auto read = tandem::io::readImuIncrements(path, 200.0, &report);
  if (!read) return 0;
  for (std::size_t k = 0; k < read.value().size(); ++k) {
    const auto& s = read.value()[k];
    expect(s.dtheta_b.allFinite() && s.dv_b.allFinite(), "non-finite increment");
    expect(std::isfinite(s.dt) && s.dt > 0.0, "interval not positive");
    if (k > 0) expect(read.value()[k - 1].t < s.t, "increment times not increasing");
  }
  return 0;
}
