#include "tandem/ekf/filter_run.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "tandem/imu/imu_conversion.h"

namespace tandem::ekf {

FilterRunSummary runFilter(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss, Ekf& ekf,
                           FilterObserver& observer) {
  FilterRunSummary summary;
  const Timestamp t0 = ekf.time();
  auto next = std::lower_bound(gnss.begin(), gnss.end(), t0,
                               [](const GnssEpoch& e, Timestamp t) { return e.t < t; });
  std::size_t index = 0;  // the IMU sample being processed
  // Health guard after every step and update: a broken state stops the run before any observer sees it.
  const auto broken = [&](const char* what) {
    if (ekf.finite()) return false;
    summary.failed = true;
    summary.failed_at = ekf.time();
    summary.failed_sample = index;
    summary.failure = what;
    return true;
  };
  const auto update = [&](const GnssEpoch& epoch) {
    observer.onBeforeUpdate(ekf);
    const UpdateResult r = ekf.updateGnss(epoch);
    ++summary.gnss_epochs;
    if (broken("GNSS update")) return false;
    observer.onGnss(ekf, epoch, r);
    observer.onUpdate(ekf, r);
    return true;
  };
  const auto step = [&](const imu::ImuSample& s) {
    ekf.propagate(s);
    ++summary.imu_steps;
    if (broken("propagation")) return false;
    observer.onPropagate(ekf, s);
    return true;
  };
  const auto finish = [&]() {
    summary.stats = ekf.stats();
    return summary;
  };
  // Where each epoch is processed: its stamp, less the estimated time offset when the filter estimates
  // one (Ekf::gnssEventTime; re-read after every update as the estimate moves).
  const auto at = [&](const GnssEpoch& e) { return ekf.gnssEventTime(e); };
  if (next != gnss.end() && at(*next) == t0 && !update(*next++)) return finish();
  // The smoother's ChainGraph keeps the same two clocks.
  std::optional<ins::NhcUpdateClock> nhc_clock;
  if (ekf.options().nhc) nhc_clock.emplace(ekf.options().nhc_rate_hz, t0);
  std::optional<ins::StaticUpdateClock> zupt_clock;
  if (ekf.options().zupt) zupt_clock.emplace(ekf.options().zupt_rate_hz, t0);

  for (; index < log.size(); ++index) {
    const imu::ImuSample& sample = log[index];
    if (sample.t <= ekf.time()) continue;
    imu::ImuSample rest = sample;
    if (rest.t.plusSeconds(-rest.dt) < ekf.time()) rest = imu::splitSample(sample, ekf.time()).second;
    bool consumed = false;
    while (next != gnss.end() && at(*next) <= rest.t) {
      const Timestamp t_event = at(*next);
      if (t_event < rest.t) {
        if (t_event > ekf.time()) {
          const auto parts = imu::splitSample(rest, t_event);
          if (!step(parts.first)) return finish();
          rest = parts.second;
        }
      } else {
        if (!step(rest)) return finish();
        consumed = true;
      }
      if (!update(*next++)) return finish();
    }
    if (!consumed && !step(rest)) return finish();
    if (zupt_clock && zupt_clock->due(ekf.time(), ekf.isStatic())) {
      observer.onBeforeUpdate(ekf);
      const UpdateResult r = ekf.updateStatic();
      if (broken("ZUPT/ZARU update")) return finish();
      observer.onUpdate(ekf, r);
    }
    if (nhc_clock && nhc_clock->due(ekf.time())) {
      observer.onBeforeUpdate(ekf);
      const UpdateResult r = ekf.updateNonHolonomic();
      if (broken("NHC update")) return finish();
      observer.onUpdate(ekf, r);
    }
    ++summary.outputs;
    observer.onOutput(ekf);
  }
  return finish();
}

}  // namespace tandem::ekf
