#include "tandem/ins/recent_increments.h"

namespace tandem::ins {

void RecentIncrements::add(const imu::ImuSample& s) {
  samples_.push_back(s);
  held_s_ += s.dt;
  // Drop the oldest while the rest still spans the longest window.
  while (samples_.size() > 1 && held_s_ - samples_.front().dt >= span_s_) {
    held_s_ -= samples_.front().dt;
    samples_.pop_front();
  }
}

WindowMean RecentIncrements::meanRate(double window_s) const {
  NewestFirstWindow w(window_s);
  for (auto it = samples_.rbegin(); it != samples_.rend() && !w.add(it->dtheta_b, it->dt);) ++it;
  return w.mean();
}

WindowMean RecentIncrements::meanSpecificForce(double window_s) const {
  NewestFirstWindow w(window_s);
  for (auto it = samples_.rbegin(); it != samples_.rend() && !w.add(it->dv_b, it->dt);) ++it;
  return w.mean();
}

}  // namespace tandem::ins
