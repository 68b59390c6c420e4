#pragma once
// The promises of a successful GNSS read (gnss_reader.h), for the fuzz targets: finite epochs with
// positive stds and increasing times.
#include <vector>

#include "fuzz_support.h"
#include "tandem/core/gnss_epoch.h"

namespace tandem::fuzz {

inline void checkGnssEpochs(const std::vector<GnssEpoch>& epochs) {
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    const GnssEpoch& e = epochs[k];
    expect(e.p_llh.allFinite() && e.pos_std_n.allFinite(), "non-finite position");
    expect((e.pos_std_n.array() > 0.0).all(), "position std not positive");
    if (e.has_velocity) {
      expect(e.v_n.allFinite() && e.vel_std_n.allFinite(), "non-finite velocity");
      expect((e.vel_std_n.array() > 0.0).all(), "velocity std not positive");
    }
    if (k > 0) expect(epochs[k - 1].t < e.t, "GNSS times not increasing");
  }
}

}  // namespace tandem::fuzz
