#include "tandem/ekf/ekf.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "tandem/core/antenna_model.h"
#include "tandem/core/chi2.h"
#include "tandem/ekf/gnss_measurement.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::ekf {
namespace {

// S = H P H^T + R from PHt = P H^T, its Cholesky factor, and the NIS and innovation std into `result`;
// false when S is not positive definite (the update is then skipped).
template <typename HMatrix, typename PHtMatrix>
bool testInnovation(const MeasVector& y, const HMatrix& H, const PHtMatrix& PHt, const MeasCovariance& R,
                    Eigen::LLT<MeasCovariance>& llt, UpdateResult& result) {
  const MeasCovariance S = H * PHt + R;
  llt.compute(S);
  if (llt.info() != Eigen::Success) return false;
  result.nis = y.dot(llt.solve(y));
  result.innovation = y;
  result.innovation_std = S.diagonal().cwiseSqrt();
  return true;
}

}  // namespace

Ekf::Ekf(const FullState& initial, const StateMatrix& P0, const EkfOptions& options)
    : options_(options),
      mech_(initial.nav),
      nominal_(initial),
      prior_sensors_(initial.sensors),
      P_(P0),
      recent_(std::max(options.lever_rate_window_s, antenna::kAccelerationWindowS)),
      detector_(options.static_detector) {
  transition_ = discreteTransition(initial.nav, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0,
                                   options.noise);
  const bool gated = options.gate_probability > 0.0 && options.gate_probability < 1.0;
  for (int dim = 1; dim <= kMaxMeasDim; ++dim) {
    gate_threshold_[dim] = gated ? chi2Quantile(options.gate_probability, dim) : 0.0;
  }
  layout_ = ekf::calibrationLayout(options.calibrate);
  cal_.p_b_a_b = options.p_b_a_b;
  cal_.R_v_b = options.nhc_R_v_b;
  dc_.setZero(layout_.dim);
  P_xc_.setZero(kStateDim, layout_.dim);
  P_cc_ = initialCalibrationCovariance(options.calibrate, layout_);
}

void Ekf::propagate(const imu::ImuSample& raw) {
  const imu::ImuSample sample = compensate(raw, nominal_.sensors);
  w_ib_b_ = sample.dtheta_b / sample.dt;
  recent_.add(sample);
  if (options_.zupt) detector_.add(sample);
  const Eigen::Vector3d f_ib_b = sample.dv_b / sample.dt;
  discreteTransition(nominal_.nav, w_ib_b_, f_ib_b, sample.dt, options_.noise, transition_);
  mech_.update(sample);
  nominal_.nav = mech_.state();
  propagateCovariance(transition_, P_);
  for (int j = 0; j < layout_.dim; ++j) P_xc_.col(j) = propagateError(transition_, P_xc_.col(j));  // c' = 0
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

void Ekf::leverRate(Eigen::Vector3d* w, Eigen::Vector3d* w_var) const {
  const ins::WindowMean m = recent_.meanRate(options_.lever_rate_window_s);
  *w = m.duration > 0.0 ? m.mean : w_ib_b_;
  *w_var = m.duration > 0.0 ? Eigen::Vector3d(options_.noise.arw.cwiseAbs2() / m.duration) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d Ekf::accelerationN() const {
  const ins::WindowMean f = recent_.meanSpecificForce(antenna::kAccelerationWindowS);
  // No IMU data yet (an epoch at the start): the acceleration is unknown, and the velocity gives
  // no information on the time offset (a_n = 0), rather than the -g of a zero specific force.
  if (!(f.duration > 0.0)) return Eigen::Vector3d::Zero();
  const NavState& nav = nominal_.nav;
  const Eigen::Vector3d& f_b = f.mean;
  return antenna::accelerationN(nav.q_n_b.toRotationMatrix(), f_b, geodesy::normalGravityNed(nav.p_llh.x(), nav.p_llh.z()),
                                geodesy::earthRateNed(nav.p_llh.x()), geodesy::transportRateNed(nav.p_llh, nav.v_eb_n),
                                nav.v_eb_n);
}

Timestamp Ekf::gnssEventTime(const GnssEpoch& epoch) const {
  if (layout_.time_offset < 0) return epoch.t;
  return epoch.t.plusSeconds(-calibration().delta);
}

UpdateResult Ekf::updateGnss(const GnssEpoch& epoch) {
  Eigen::Vector3d w_lever, w_var;
  leverRate(&w_lever, &w_var);
  GnssCalibrationTerms cal;
  if (layout_.dim > 0) {
    cal.layout = layout_;
    // The model's nominal shift: the nominal offset less where the epoch is processed (t_g - t_p).
    if (layout_.time_offset >= 0) cal.delta = cal_.delta - secondsBetween(time(), epoch.t);
    if (options_.use_velocity && epoch.has_velocity) cal.a_n = accelerationN();
  }
  const Measurement m = gnssMeasurement(nominal_.nav, w_lever, cal_.p_b_a_b, epoch, options_.use_velocity,
                                        options_.qualityStdScale(epoch.quality), w_var, layout_.dim > 0 ? &cal : nullptr);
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
  Measurement m =
      nonHolonomicMeasurement(nominal_.nav, options_.nhc_std, options_.nhc_p_b_c_b, w_lever, w_var, cal_.R_v_b);
  if (layout_.mounting >= 0) {
    m.Hc.setZero(2, layout_.dim);
    m.Hc.block<2, 3>(0, layout_.mounting) =
        nonHolonomicMountingJacobian(nominal_.nav, options_.nhc_p_b_c_b, w_lever, cal_.R_v_b);
  }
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
  const double zaru_std = ins::zeroRateStd(options_.zaru_std, options_.noise, detector_.windowDuration());
  const Measurement m = staticMeasurement(nominal_.nav, detector_.meanRate(), options_.zupt_std, zaru_std);
  const UpdateResult r = applyMeasurement(m, false);
  if (r.accepted) {
    ++stats_.zupt_updates;
  } else {
    ++stats_.zupt_rejected;
  }
  return r;
}

bool Ekf::admit(UpdateResult& result, bool gnss_gate) {
  if (!std::isfinite(result.nis)) {  // NaN would pass any "nis > gate" test
    result.non_finite = true;
    ++stats_.non_finite;
    return false;
  }
  if (gate_threshold_[result.dim] > 0.0 && result.nis > gate_threshold_[result.dim]) {
    // GNSS: a long run of rejections re-opens the gate (a jump, not an outlier).
    // Pseudo-measurements (NHC) are simply dropped when violated.
    if (!gnss_gate || consecutive_rejections_ < options_.gate_reopen_after) {
      if (gnss_gate) ++consecutive_rejections_;
      result.gated = true;
      return false;
    }
    result.forced = true;
    ++stats_.reopened;
  }
  if (gnss_gate) consecutive_rejections_ = 0;
  return true;
}

void Ekf::feedBack() {
  last_correction_ = dx_;
  if (options_.mode != EkfOptions::Mode::kFeedback) return;
  nominal_ = applyCorrection(nominal_, dx_);
  mech_.correctState(nominal_.nav);
  dx_.setZero();
  if (layout_.dim > 0) {
    cal_ = applyCalibrationCorrection(cal_, layout_, dc_);
    dc_.setZero();
  }
}

UpdateResult Ekf::applyMeasurement(const Measurement& m, bool gnss_gate) {
  if (layout_.dim > 0) return applyAugmented(m, gnss_gate);
  UpdateResult result;
  result.dim = static_cast<int>(m.z.size());
  // Innovation relative to the current best estimate (dx_ is zero in feedback mode).
  const MeasVector y = m.z - m.H * dx_;
  const Eigen::Matrix<double, kStateDim, Eigen::Dynamic, 0, kStateDim, kMaxMeasDim> PHt = P_ * m.H.transpose();
  Eigen::LLT<MeasCovariance> llt;
  if (!testInnovation(y, m.H, PHt, m.R, llt, result)) {  // its own flag: nothing was repaired, the update is skipped
    ++stats_.singular_innovations;
    return result;
  }
  if (!admit(result, gnss_gate)) return result;
  const Eigen::Matrix<double, kStateDim, Eigen::Dynamic, 0, kStateDim, kMaxMeasDim> K =
      llt.solve(PHt.transpose()).transpose();
  const StateVector correction = K * y;
  const StateMatrix IKH = StateMatrix::Identity() - K * m.H;
  P_ = IKH * P_ * IKH.transpose() + K * m.R * K.transpose();  // Joseph form
  keepCovarianceHealthy();
  dx_ += correction;
  feedBack();
  result.accepted = true;
  return result;
}

UpdateResult Ekf::applyAugmented(const Measurement& m, bool gnss_gate) {
  // The same update on the augmented state [dx; dc] (calibration_states.h), P_a = [P P_xc; P_xc^T P_cc].
  constexpr int kMaxAug = kStateDim + kMaxCalibrationDim;
  using AugMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxAug, kMaxAug>;
  using AugVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxAug, 1>;
  using AugGain = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxAug, kMaxMeasDim>;
  using AugMeas = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasDim, kMaxAug>;
  const int nc = layout_.dim;
  const int n = kStateDim + nc;
  UpdateResult result;
  result.dim = static_cast<int>(m.z.size());
  AugMatrix P(n, n);
  P << P_, P_xc_, P_xc_.transpose(), P_cc_;
  AugMeas H = AugMeas::Zero(result.dim, n);
  H.leftCols<kStateDim>() = m.H;
  if (m.Hc.cols() == nc) H.rightCols(nc) = m.Hc;  // pseudo-measurements have no calibration columns
  AugVector x(n);
  x << dx_, dc_;
  const MeasVector y = m.z - H * x;
  const AugGain PHt = P * H.transpose();
  Eigen::LLT<MeasCovariance> llt;
  if (!testInnovation(y, H, PHt, m.R, llt, result)) {
    ++stats_.singular_innovations;
    return result;
  }
  if (!admit(result, gnss_gate)) return result;
  const AugGain K = llt.solve(PHt.transpose()).transpose();
  const AugVector correction = K * y;
  const AugMatrix IKH = AugMatrix::Identity(n, n) - K * H;
  P = IKH * P * IKH.transpose() + K * m.R * K.transpose();  // Joseph form
  P_ = P.topLeftCorner<kStateDim, kStateDim>();
  P_xc_ = 0.5 * (P.topRightCorner(kStateDim, nc) + P.bottomLeftCorner(nc, kStateDim).transpose());
  P_cc_ = P.bottomRightCorner(nc, nc);
  P_cc_ = 0.5 * (P_cc_ + P_cc_.transpose()).eval();
  keepCovarianceHealthy();
  dx_ += correction.head<kStateDim>();
  dc_ += correction.tail(nc);
  feedBack();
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
  for (int i = 0; i < layout_.dim; ++i) {
    if (!(P_cc_(i, i) > 0.0) || !std::isfinite(P_cc_(i, i))) {
      P_cc_(i, i) = 1e-18;
      repaired = true;
    }
  }
  if (repaired) ++stats_.health_repairs;
}

bool Ekf::finite() const {
  // x * 0 is +-0 for every finite x and NaN for inf and NaN: one vectorized sum instead of
  // allFinite's per-coefficient tests, the same answer.
  const auto allFinite = [](const auto& x) { return (x.array() * 0.0).sum() == 0.0; };
  return isFinite(nominal_) && allFinite(dx_) && allFinite(P_.diagonal()) && allFinite(dc_) &&
         allFinite(P_cc_.diagonal()) && std::isfinite(cal_.delta) && allFinite(cal_.p_b_a_b) &&
         allFinite(cal_.R_v_b);
}

FullState Ekf::estimate() const {
  if (options_.mode == EkfOptions::Mode::kFeedback) return nominal_;
  return applyCorrection(nominal_, dx_);
}

}  // namespace tandem::ekf
