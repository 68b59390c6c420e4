#pragma once
// Drives an Ekf through an IMU log and GNSS epochs in time order. An IMU
// interval that contains a GNSS epoch is split there (constant rates over the
// interval, imu::splitSample), so every update happens at the measurement time;
// any GNSS rate and irregular epochs work. With a time-offset state the epoch is
// processed where the current estimate places it (Ekf::gnssEventTime,
// calibration_states.h). Outputs are at every IMU sample end.
// With options.nhc the non-holonomic pseudo-measurement is applied at the first
// IMU sample end at or after each multiple of 1/nhc_rate_hz from the start;
// with options.zupt the zero-velocity/zero-rate pair at most every
// 1/zupt_rate_hz while the IMU window is static.
#include <string>
#include <utility>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/ekf/ekf.h"
#include "tandem/imu/imu_sample.h"

namespace tandem::ekf {

class FilterObserver {
 public:
  virtual ~FilterObserver() = default;
  // After each propagation step (a whole IMU interval or a part of one).
  virtual void onPropagate(const Ekf& /*ekf*/, const imu::ImuSample& /*compensated_step*/) {}
  // After each GNSS epoch inside the run (accepted or rejected).
  virtual void onGnss(const Ekf& /*ekf*/, const GnssEpoch& /*epoch*/, const UpdateResult& /*result*/) {}
  // Just before every measurement update, GNSS or pseudo-measurement (the prior).
  virtual void onBeforeUpdate(const Ekf& /*ekf*/) {}
  // After every measurement update, GNSS or pseudo-measurement (accepted or rejected).
  virtual void onUpdate(const Ekf& /*ekf*/, const UpdateResult& /*result*/) {}
  // At each IMU sample end, after any update at that instant.
  virtual void onOutput(const Ekf& /*ekf*/) {}
};

// Forwards every callback to several observers, in order.
class ObserverFanout : public FilterObserver {
 public:
  explicit ObserverFanout(std::vector<FilterObserver*> observers) : observers_(std::move(observers)) {}
  void onPropagate(const Ekf& e, const imu::ImuSample& s) override {
    for (FilterObserver* o : observers_) o->onPropagate(e, s);
  }
  void onGnss(const Ekf& e, const GnssEpoch& g, const UpdateResult& r) override {
    for (FilterObserver* o : observers_) o->onGnss(e, g, r);
  }
  void onBeforeUpdate(const Ekf& e) override {
    for (FilterObserver* o : observers_) o->onBeforeUpdate(e);
  }
  void onUpdate(const Ekf& e, const UpdateResult& r) override {
    for (FilterObserver* o : observers_) o->onUpdate(e, r);
  }
  void onOutput(const Ekf& e) override {
    for (FilterObserver* o : observers_) o->onOutput(e);
  }

 private:
  std::vector<FilterObserver*> observers_;
};

struct FilterRunSummary {
  std::size_t imu_steps = 0;    // propagation steps, splits included
  std::size_t outputs = 0;
  std::size_t gnss_epochs = 0;  // epochs inside the run
  EkfStats stats;
  // Numerical failure: the state or covariance became non-finite. The run stops
  // there, before the broken state reaches any observer callback.
  bool failed = false;
  Timestamp failed_at;               // time of the step or update that broke it
  std::size_t failed_sample = 0;     // index into the IMU log of the sample being processed
  std::string failure;               // "propagation", "GNSS update", "NHC update", "ZUPT/ZARU update"
};

// Runs from ekf.time() to the end of the log (GNSS epochs at or before the
// start are not used; an epoch exactly at the start is applied first).
// Stops at the first non-finite state (summary.failed).
FilterRunSummary runFilter(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss, Ekf& ekf,
                           FilterObserver& observer);

}  // namespace tandem::ekf
