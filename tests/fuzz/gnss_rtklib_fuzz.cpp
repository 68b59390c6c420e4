// io::readRtklibPos on arbitrary bytes: an error or finite epochs with positive stds
// and increasing times.
#include "fuzz_support.h"
#include "tandem/io/gnss_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tandem::fuzz::expect;
  const std::string path = tandem::fuzz::writeInput(data, size, "gnss.pos");
  tandem::io::ReadReport report;
  const auto read = tandem::io::readRtklibPos(path, &report);
  if (!read) return 0;
  for (std::size_t k = 0; k < read.value().size(); ++k) {
    const auto& e = read.value()[k];
    expect(e.p_llh.allFinite() && e.pos_std_n.allFinite(), "non-finite position");
    expect((e.pos_std_n.array() > 0.0).all(), "position std not positive");
    if (e.has_velocity) {
      expect(e.v_n.allFinite() && e.vel_std_n.allFinite(), "non-finite velocity");
      expect((e.vel_std_n.array() > 0.0).all(), "velocity std not positive");
    }
    if (k > 0) expect(read.value()[k - 1].t < e.t, "GNSS times not increasing");
  }
  return 0;
}
