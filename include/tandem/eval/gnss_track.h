#pragma once
// The GNSS-only reference estimator of `compare`: the antenna track between consecutive GNSS
// epochs as a straight chord (positions on the curvilinear NED offset from the earlier epoch,
// geodesy::llhPlusNed; velocities interpolated linearly when every epoch has one), so a withheld
// stretch is what GNSS alone would give. No attitude.
#include <cstddef>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/core/nav_state.h"

namespace tandem::eval {

class GnssChordTrack {
 public:
  // At least two epochs in strictly increasing time (the GNSS readers' guarantee).
  explicit GnssChordTrack(const std::vector<GnssEpoch>& gnss);

  bool hasVelocity() const { return has_velocity_; }
  Timestamp first() const { return gnss_->front().t; }
  Timestamp last() const { return gnss_->back().t; }
  // The track at t in [first(), last()]; successive calls with non-decreasing t are O(1).
  NavState at(Timestamp t);
  // How many consecutive epochs are further apart than `seconds`.
  std::size_t gapsOver(double seconds) const;

 private:
  const std::vector<GnssEpoch>* gnss_;
  bool has_velocity_ = true;
  std::size_t j_ = 1;  // the chord gnss[j_ - 1] -> gnss[j_]
};

}  // namespace tandem::eval
