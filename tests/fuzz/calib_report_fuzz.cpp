// config::readAllanInstability (the allan.yaml of `tandem calib allan`) on
// arbitrary bytes: an error or finite, non-negative drift figures.
#include "fuzz_support.h"
#include "tandem/config/calib_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tandem::fuzz::expect;
  const std::string path = tandem::fuzz::writeInput(data, size, "allan.yaml");
  const auto read = tandem::config::readAllanInstability(path);
  if (!read) return 0;
  const auto& d = read.value();
  for (const Eigen::Vector3d* v : {&d.gyro, &d.accel, &d.gyro_rrw, &d.accel_rrw}) {
    expect(v->allFinite() && (v->array() >= 0.0).all(), "drift figure not finite and >= 0");
  }
  return 0;
}
