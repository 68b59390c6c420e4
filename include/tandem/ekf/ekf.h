#pragma once
// Loosely coupled error-state Kalman filter on the shared strapdown
// mechanization (tandem/ins/strapdown.h), with GNSS position/velocity updates
// at the antenna; the INS is corrected closed loop or open loop (Groves 2013 Ch. 14):
//   kFeedback    closed loop: after each update the estimated errors are fed
//                back into the mechanization and the sensor compensation, and
//                the error state is reset to zero;
//   kFeedforward open loop: the mechanization runs unaided (sensor compensation
//                fixed at the initial values); the error estimate is propagated
//                with Phi and corrects the output only. Valid while the errors
//                stay small enough for the linearization (docs/ekf.md).
// Update: Joseph form (Bucy & Joseph 1968; Groves 2013 eq. 3.25), NIS gate.
#include <array>
#include <cstddef>

#include "tandem/core/gnss_epoch.h"
#include "tandem/ekf/calibration_states.h"
#include "tandem/ekf/error_state.h"
#include "tandem/ekf/gnss_measurement.h"
#include "tandem/ekf/process_model.h"
#include "tandem/imu/imu_model.h"
#include "tandem/imu/imu_sample.h"
#include "tandem/ins/measurement_options.h"
#include "tandem/ins/recent_increments.h"
#include "tandem/ins/static_detector.h"
#include "tandem/ins/strapdown.h"

namespace tandem::ekf {

// The shared measurement model (ins/measurement_options.h) and the filter's own choices.
struct EkfOptions : ins::MeasurementOptions {
  enum class Mode { kFeedback, kFeedforward };
  Mode mode = Mode::kFeedback;
  // Calibration states (time offset, lever arm, mounting; calibration_states.h): off by default.
  CalibrationStateOptions calibrate;
};

struct UpdateResult {
  bool accepted = false;
  bool forced = false;  // accepted by the re-opened gate
  bool gated = false;   // rejected by the NIS gate
  bool non_finite = false;  // innovation or its covariance not finite: not applied (the state is broken)
  double nis = 0.0;
  int dim = 0;
  MeasVector innovation;      // y = z - H dx: position NED [m], then velocity NED [m/s]
  MeasVector innovation_std;  // sqrt(diag(H P H^T + R))
};

struct EkfStats {
  std::size_t updates = 0;
  std::size_t rejected = 0;
  std::size_t reopened = 0;
  std::size_t health_repairs = 0;  // updates after which a non-positive variance of P was reset to 1e-18
  std::size_t singular_innovations = 0;  // updates skipped: H P H^T + R not positive definite
  std::size_t non_finite = 0;      // updates refused because their innovation was not finite
  std::size_t nhc_updates = 0;
  std::size_t nhc_rejected = 0;
  std::size_t zupt_updates = 0;   // zero-velocity + zero-rate pairs applied
  std::size_t zupt_rejected = 0;  // static epochs whose joint zero-velocity/zero-rate update was rejected
};

class Ekf {
 public:
  Ekf(const FullState& initial, const StateMatrix& P0, const EkfOptions& options);

  // One IMU interval; the sample must start at the current time.
  void propagate(const imu::ImuSample& raw);
  // GNSS update at the current time (the caller splits the IMU step there).
  UpdateResult updateGnss(const GnssEpoch& epoch);
  // Non-holonomic pseudo-measurement at the current time (options.nhc_std).
  UpdateResult updateNonHolonomic();
  // Whether the recent IMU window is static, and the zero-velocity / zero-rate
  // updates for that case (one joint 6-dim update: z = [-v; w - C^T w_ie]).
  bool isStatic() const { return detector_.isStatic(); }
  UpdateResult updateStatic();
  const EkfOptions& options() const { return options_; }

  // Best estimate: the nominal state (feedback) or nominal (+) dx (feed-forward).
  FullState estimate() const;
  const FullState& nominal() const { return nominal_; }
  const StateVector& errorEstimate() const { return dx_; }
  const StateMatrix& covariance() const { return P_; }
  const Transition& lastTransition() const { return transition_; }
  // What a replay of the propagation needs (RtsRecorder): the mechanization with its
  // coning/sculling history, and the Gauss-Markov mean the feedback sensor errors relax to.
  const ins::Strapdown& mechanization() const { return mech_; }
  const SensorErrors& priorSensors() const { return prior_sensors_; }
  const EkfStats& stats() const { return stats_; }
  // The calibration states (options.calibrate): the estimate (nominal (+) dc), their
  // covariance and their cross-covariance with the 21 states; layout().dim == 0 without.
  const CalibrationLayout& calibrationLayout() const { return layout_; }
  CalibrationValues calibration() const { return applyCalibrationCorrection(cal_, layout_, dc_); }
  const CalMatrix& calibrationCovariance() const { return P_cc_; }
  const CrossCovariance& calibrationCrossCovariance() const { return P_xc_; }
  // Where runFilter processes a GNSS epoch: at its stamp less the estimated time offset
  // (calibration_states.h); its stamp when the offset is not estimated.
  Timestamp gnssEventTime(const GnssEpoch& epoch) const;
  // Numerical health: the nominal state, the error estimate and the covariance
  // diagonal are all finite (checked by runFilter after every step and update).
  bool finite() const;
  Timestamp time() const { return nominal_.nav.t; }
  // The correction of the last accepted update (in feedback mode: what was
  // fed back into the nominal state).
  const StateVector& lastCorrection() const { return last_correction_; }

 private:
  UpdateResult applyMeasurement(const Measurement& m, bool gnss_gate);
  // The update with the calibration states (P, P_xc, P_cc as one covariance).
  UpdateResult applyAugmented(const Measurement& m, bool gnss_gate);
  // NIS checks and the gate; false when the update must not be applied.
  bool admit(UpdateResult& result, bool gnss_gate);
  // Feedback of the accumulated correction into the nominal state (feedback mode).
  void feedBack();
  void keepCovarianceHealthy();
  // The IMU's acceleration over the Earth (NED) from the specific force averaged over
  // antenna::kAccelerationWindowS (the time-offset Jacobian of the GNSS velocity).
  Eigen::Vector3d accelerationN() const;

  EkfOptions options_;
  ins::Strapdown mech_;
  FullState nominal_;
  SensorErrors prior_sensors_;  // the Gauss-Markov mean of the sensor errors: the initial ones
  StateVector dx_ = StateVector::Zero();
  StateVector last_correction_ = StateVector::Zero();
  StateMatrix P_;
  Transition transition_;
  Eigen::Vector3d w_ib_b_ = Eigen::Vector3d::Zero();
  // The compensated steps of the lever-arm rate and acceleration windows.
  ins::RecentIncrements recent_;
  // The averaged rate for a lever-arm term and its white-noise variance ARW^2 / window.
  void leverRate(Eigen::Vector3d* w, Eigen::Vector3d* w_var) const;
  int consecutive_rejections_ = 0;
  ins::StaticDetector detector_;
  std::array<double, kMaxMeasDim + 1> gate_threshold_{};  // by measurement dimension
  EkfStats stats_;
  // Calibration states (empty unless options.calibrate.any()).
  CalibrationLayout layout_;
  CalibrationValues cal_;  // nominal
  CalVector dc_;           // error estimate (feed-forward; zero in feedback mode)
  CrossCovariance P_xc_;
  CalMatrix P_cc_;
};

}  // namespace tandem::ekf
