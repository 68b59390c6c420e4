#include "tandem/ekf/ekf.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "tandem/core/chi2.h"
#include "tandem/ekf/gnss_measurement.h"

namespace tandem::ekf {

Ekf::Ekf(const FilterState& initial, const StateMatrix& P0, const EkfOptions& options)
    : options_(options),
      mech_(initial.nav),
      nominal_(initial),
      prior_sensors_(initial.sensors),
      P_(P0),
      detector_(options.static_detector) {
  transition_ = discreteTransition(initial.nav, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0,
                                   options.noise);
  const bool gated = options.gate_probability > 0.0 && options.gate_probability < 1.0;
  for (int dim = 1; dim <= kMaxMeasDim; ++dim) {
    gate_threshold_[dim] = gated ? chi2Quantile(options.gate_probability, dim) : 0.0;
  }
}

void Ekf::propagate(const imu::ImuSample& raw) {
  const imu::ImuSample sample = compensate(raw, nominal_.sensors);
  w_ib_b_ = sample.dtheta_b / sample.dt;
  recent_head_ = (recent_head_ + 1) % kRateRing;
  recent_dtheta_[recent_head_] = sample.dtheta_b;
  recent_dt_[recent_head_] = sample.dt;
  recent_count_ = std::min(recent_count_ + 1, kRateRing);
  if (options_.zupt) detector_.add(sample);
  const Eigen::Vector3d f_ib_b = sample.dv_b / sample.dt;
  transition_ = discreteTransition(nominal_.nav, w_ib_b_, f_ib_b, sample.dt, options_.noise);
  mech_.update(sample);
  nominal_.nav = mech_.state();
  propagateCovariance(transition_, P_);
  if (options_.mode == EkfOptions::Mode::kFeedforward) {
    dx_ = propagateError(transition_, dx_);
  } else {
    // Feedback: the nominal sensor errors follow the Gauss-Markov mean, which relaxes towards the prior
    // mean (the initial sensor errors, e.g. a calibration) with e^(-dt/tau): s = s0 + e^(-dt/tau) (s - s0).
    const double decay = transition_.lambda[0];
    const auto relax = [decay](Eigen::Vector3d& s, const Eigen::Vector3d& s0) { s = s0 + decay * (s - s0); };
    relax(nominal_.sensors.gyro_bias, prior_sensors_.gyro_bias);
    relax(nominal_.sensors.accel_bias, prior_sensors_.accel_bias);
    relax(nominal_.sensors.gyro_scale, prior_sensors_.gyro_scale);
    relax(nominal_.sensors.accel_scale, prior_sensors_.accel_scale);
  }
}

void Ekf::averagedRate(Eigen::Vector3d* w, double* window) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double t = 0.0;
  for (int i = 0; i < recent_count_ && t < options_.lever_rate_window_s; ++i) {
    const int k = (recent_head_ - i + kRateRing) % kRateRing;
    sum += recent_dtheta_[k];
    t += recent_dt_[k];
  }
  if (t > 0.0) *w = sum / t;
  *window = t;
}

double Ekf::stdScale(int quality) const {
  if (quality == 2) return options_.float_std_factor;
  if (quality >= 3) return options_.single_std_factor;
  return 1.0;  // 1 = fix, 0 = not given
}

void Ekf::leverRate(Eigen::Vector3d* w, Eigen::Vector3d* w_var) const {
  *w = w_ib_b_;
  double window = 0.0;
  averagedRate(w, &window);
  *w_var = window > 0.0 ? Eigen::Vector3d(options_.noise.arw.cwiseAbs2() / window) : Eigen::Vector3d::Zero();
}

UpdateResult Ekf::updateGnss(const GnssEpoch& epoch) {
  Eigen::Vector3d w_lever, w_var;
  leverRate(&w_lever, &w_var);
  const Measurement m = gnssMeasurement(nominal_.nav, w_lever, options_.p_b_a_b, epoch,
                                        options_.use_velocity, stdScale(epoch.quality), w_var);
  UpdateResult result = applyMeasurement(m, true);
  if (result.accepted) {
    ++stats_.updates;
  } else if (result.gated) {
    ++stats_.rejected;
  }
  return result;
}

UpdateResult Ekf::updateNonHolonomic() {
  Eigen::Vector3d w_lever, w_var;
  leverRate(&w_lever, &w_var);
  const Measurement m =
      nonHolonomicMeasurement(nominal_.nav, options_.nhc_std, options_.nhc_p_b_c_b, w_lever, w_var);
  UpdateResult result = applyMeasurement(m, false);
  if (result.accepted) {
    ++stats_.nhc_updates;
  } else if (result.gated) {
    ++stats_.nhc_rejected;
  }
  return result;
}

UpdateResult Ekf::updateStatic() {
  // Zero velocity and zero rate as ONE 6-dim update: one result, one correction and one covariance for
  // the RTS pass to record.
  const double zaru_std = zeroRateStd(options_.zaru_std, options_.noise, detector_.windowDuration());
  const Measurement m = staticMeasurement(nominal_.nav, detector_.meanRate(), options_.zupt_std, zaru_std);
  const UpdateResult r = applyMeasurement(m, false);
  if (r.accepted) {
    ++stats_.zupt_updates;
  } else {
    ++stats_.zupt_rejected;
  }
  return r;
}

UpdateResult Ekf::applyMeasurement(const Measurement& m, bool gnss_gate) {
  UpdateResult result;
  result.dim = static_cast<int>(m.z.size());
  // Innovation relative to the current best estimate (dx_ is zero in feedback mode).
  const MeasVector y = m.z - m.H * dx_;
  const Eigen::Matrix<double, kStateDim, Eigen::Dynamic, 0, kStateDim, kMaxMeasDim> PHt = P_ * m.H.transpose();
  const MeasCovariance S = m.H * PHt + m.R;
  const Eigen::LLT<MeasCovariance> llt(S);
  if (llt.info() != Eigen::Success) {  // its own flag: nothing was repaired, the update is skipped
    ++stats_.singular_innovations;
    return result;
  }
  result.nis = y.dot(llt.solve(y));
  result.innovation = y;
  result.innovation_std = S.diagonal().cwiseSqrt();
  if (!std::isfinite(result.nis)) {  // NaN would pass any "nis > gate" test
    result.non_finite = true;
    ++stats_.non_finite;
    return result;
  }
  if (gate_threshold_[result.dim] > 0.0 && result.nis > gate_threshold_[result.dim]) {
    // GNSS: a long run of rejections re-opens the gate (a jump, not an outlier).
    // Pseudo-measurements (NHC) are simply dropped when violated.
    if (!gnss_gate || consecutive_rejections_ < options_.gate_reopen_after) {
      if (gnss_gate) ++consecutive_rejections_;
      result.gated = true;
      return result;
    }
    result.forced = true;
    ++stats_.reopened;
  }
  if (gnss_gate) consecutive_rejections_ = 0;
  const Eigen::Matrix<double, kStateDim, Eigen::Dynamic, 0, kStateDim, kMaxMeasDim> K =
      llt.solve(PHt.transpose()).transpose();
  const StateVector correction = K * y;
  const StateMatrix IKH = StateMatrix::Identity() - K * m.H;
  P_ = IKH * P_ * IKH.transpose() + K * m.R * K.transpose();  // Joseph form
  keepCovarianceHealthy();
  dx_ += correction;
  last_correction_ = dx_;
  if (options_.mode == EkfOptions::Mode::kFeedback) {
    nominal_ = applyCorrection(nominal_, dx_);
    mech_.correctState(nominal_.nav);
    dx_.setZero();
  }
  result.accepted = true;
  return result;
}

void Ekf::keepCovarianceHealthy() {
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  bool repaired = false;
  for (int i = 0; i < kStateDim; ++i) {
    if (!(P_(i, i) > 0.0) || !std::isfinite(P_(i, i))) {
      P_(i, i) = 1e-18;
      repaired = true;
    }
  }
  if (repaired) ++stats_.health_repairs;
}

bool Ekf::finite() const { return isFinite(nominal_) && dx_.allFinite() && P_.diagonal().allFinite(); }

FilterState Ekf::estimate() const {
  if (options_.mode == EkfOptions::Mode::kFeedback) return nominal_;
  return applyCorrection(nominal_, dx_);
}

}  // namespace tandem::ekf
