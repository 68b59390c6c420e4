// The batch's initial node values (batch.h): dead reckoning with GNSS resets, or the filter's estimates.
#include "tandem/core/antenna_model.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/geodesy/antenna.h"
#include "tandem/geodesy/earth.h"
#include "tandem/smoother/batch.h"

namespace tandem::smoother {

std::vector<ins::FullState> deadReckonedNodes(const NodeSchedule& schedule,
                                                const std::vector<GnssEpoch>& gnss,
                                                const ins::FullState& initial,
                                                const SmootherOptions& options) {
  std::vector<ins::FullState> out;
  out.push_back(initial);
  ins::Strapdown mech(initial.nav);
  for (std::size_t k = 1; k < schedule.nodes.size(); ++k) {
    ins::FullState s = out.back();
    s.nav = propagateInterval(mech, out.back(), schedule.intervals[k - 1], false, nullptr);
    const NodeSpec& spec = schedule.nodes[k];
    if (spec.gnss_index >= 0) {
      const GnssEpoch& e = gnss[static_cast<std::size_t>(spec.gnss_index)];
      const Eigen::Matrix3d C = s.nav.q_n_b.toRotationMatrix();
      s.nav.p_llh = geodesy::imuPositionFromAntennaLlh(e.p_llh, C, options.p_b_a_b);
      if (e.has_velocity && options.use_velocity) {
        // The filter's compensated rate w = (w_raw - b_g) / (1 + s_g) (imu::compensate).
        const Eigen::Vector3d w = (spec.w_raw_b - s.sensors.gyro_bias)
                                      .cwiseQuotient(Eigen::Vector3d::Ones() + s.sensors.gyro_scale);
        s.nav.v_eb_n = antenna::imuVelocityFromAntennaN(
            C, e.v_n, w, geodesy::earthRateNed(s.nav.p_llh.x()), options.p_b_a_b);
      }
    }
    s.nav.t = spec.t;
    out.push_back(s);
  }
  return out;
}

void filterNodes(const NodeSchedule& schedule, const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                 const ins::FullState& initial, const ins::StateMatrix& P0, const SmootherOptions& options,
                 const NodeValueSink& sink) {
  ekf::EkfOptions o;
  static_cast<ins::MeasurementOptions&>(o) = options;  // the same measurement model
  ekf::Ekf filter(initial, P0, o);
  // The estimate at each node time: after the update there (GNSS nodes), else at the IMU epoch.
  struct AtNodes : ekf::FilterObserver {
    const NodeSchedule* schedule;
    const NodeValueSink* sink;
    ins::FullState last;
    std::size_t next = 1;
    void emit(const ins::FullState& s) {
      last = s;
      (*sink)(next++, last);
    }
    void take(const ekf::Ekf& e) {
      while (next < schedule->nodes.size() && schedule->nodes[next].t < e.time()) {
        ins::FullState s = last;  // (a node the filter stepped over: never with the schedule's epochs)
        s.nav.t = schedule->nodes[next].t;
        emit(s);
      }
      if (next < schedule->nodes.size() && schedule->nodes[next].t == e.time()) emit(e.estimate());
    }
    void onGnss(const ekf::Ekf& e, const GnssEpoch&, const ekf::UpdateResult&) override { take(e); }
    void onOutput(const ekf::Ekf& e) override { take(e); }
  } at;
  at.schedule = &schedule;
  at.sink = &sink;
  at.last = initial;
  sink(0, initial);
  ekf::runFilter(log, gnss, filter, at);
  while (at.next < schedule.nodes.size()) at.emit(filter.estimate());
}

std::vector<ins::FullState> filterNodes(const NodeSchedule& schedule, const imu::ImuLog& log,
                                          const std::vector<GnssEpoch>& gnss,
                                          const ins::FullState& initial,
                                          const ins::StateMatrix& P0,
                                          const SmootherOptions& options) {
  std::vector<ins::FullState> out;
  filterNodes(schedule, log, gnss, initial, P0, options,
              [&out](std::size_t, const ins::FullState& s) { out.push_back(s); });
  return out;
}

}  // namespace tandem::smoother
