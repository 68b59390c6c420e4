#include "tandem/eval/gnss_track.h"

#include <algorithm>

#include "tandem/core/assert.h"
#include "tandem/geodesy/earth.h"

namespace tandem::eval {

GnssChordTrack::GnssChordTrack(const std::vector<GnssEpoch>& gnss) : gnss_(&gnss) {
  TANDEM_ASSERT(gnss.size() >= 2, "GnssChordTrack: fewer than two GNSS epochs");
  has_velocity_ = std::all_of(gnss.begin(), gnss.end(), [](const GnssEpoch& e) { return e.has_velocity; });
}

NavState GnssChordTrack::at(Timestamp t) {
  const std::vector<GnssEpoch>& gnss = *gnss_;
  TANDEM_ASSERT(t >= gnss.front().t && t <= gnss.back().t, "GnssChordTrack::at: outside the GNSS span");
  if (t < gnss[j_ - 1].t) j_ = 1;  // an earlier time: search again from the start
  while (gnss[j_].t < t) ++j_;
  const GnssEpoch& a = gnss[j_ - 1];
  const GnssEpoch& b = gnss[j_];
  const double r = secondsBetween(a.t, t) / secondsBetween(a.t, b.t);
  NavState n;
  n.t = t;
  n.p_llh = geodesy::llhPlusNed(a.p_llh, r * geodesy::nedFromLlhDelta(a.p_llh, b.p_llh));
  if (has_velocity_) n.v_eb_n = (1.0 - r) * a.v_n + r * b.v_n;
  return n;
}

std::size_t GnssChordTrack::gapsOver(double seconds) const {
  std::size_t gaps = 0;
  for (std::size_t k = 1; k < gnss_->size(); ++k) gaps += secondsBetween((*gnss_)[k - 1].t, (*gnss_)[k].t) > seconds ? 1 : 0;
  return gaps;
}

}  // namespace tandem::eval
