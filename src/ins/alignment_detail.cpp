#include "alignment_detail.h"

#include "tandem/geodesy/earth.h"

namespace tandem::ins::detail {

std::optional<Eigen::Vector3d> gnssVelocity(const std::vector<GnssEpoch>& gnss, std::size_t i) {
  if (gnss[i].has_velocity) return gnss[i].v_n;
  if (i == 0 || i + 1 >= gnss.size()) return std::nullopt;
  const double dt = secondsBetween(gnss[i - 1].t, gnss[i + 1].t);
  if (dt <= 0.0 || dt > 3.0) return std::nullopt;
  return geodesy::nedFromLlhDelta(gnss[i - 1].p_llh, gnss[i + 1].p_llh) / dt;
}

MeanImu meanOver(const imu::ImuLog& log, Timestamp t0, Timestamp t1) {
  MeanImu m;
  Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dtheta = Eigen::Vector3d::Zero();
  for (const imu::ImuSample& s : log) {
    if (s.t <= t0) continue;
    if (s.t > t1) break;
    dv += s.dv_b;
    dtheta += s.dtheta_b;
    m.duration += s.dt;
  }
  if (m.duration > 0.0) {
    m.f = dv / m.duration;
    m.w = dtheta / m.duration;
  }
  return m;
}

}  // namespace tandem::ins::detail
