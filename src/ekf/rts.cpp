#include "tandem/ekf/rts.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "tandem/core/assert.h"

namespace tandem::ekf {
namespace {

bool sameSample(const imu::ImuSample& a, const imu::ImuSample& b) {
  return a.t == b.t && a.dt == b.dt && a.dtheta_b == b.dtheta_b && a.dv_b == b.dv_b;
}

StateMatrix symmetric(const StateMatrix& M) { return 0.5 * (M + M.transpose()); }

SmoothedEpoch smoothedEpoch(const FullState& nominal, const StateVector& x_s, const StateMatrix& P_s) {
  SmoothedEpoch out;
  out.state = applyCorrection(nominal, x_s);
  out.P_nav = P_s.topLeftCorner<kNavDim, kNavDim>();
  out.sensor_var = P_s.diagonal().tail<kSensorDim>();
  return out;
}

// The adjoints at the end of a segment as the rows of an information factor (process_model.h):
// rows 0..20 with weights w such that Lambda = Nt^T diag(w) Nt, from the pivoted LDLT
// Lambda = T^T L D L^T T (Nt = |D|^1/2 L^T T, w = sign(D): no square root of a negative
// round-off pivot is needed), and row 21 lambda^T (weight 0), carried along by the same recursions.
struct InformationFactor {
  FactorRows Nt;
  Eigen::Matrix<double, kFactorRows, 1> w;
};

InformationFactor informationFactor(const StateMatrix& Lambda, const StateVector& lambda) {
  const Eigen::LDLT<StateMatrix> ldlt(Lambda);
  const StateVector d = ldlt.vectorD();
  StateMatrix L = ldlt.matrixL();
  L = L * d.cwiseAbs().cwiseSqrt().asDiagonal();
  const StateMatrix V = ldlt.transpositionsP().transpose() * L;  // Lambda = V diag(sign d) V^T
  InformationFactor f;
  f.Nt.topRows<kStateDim>() = V.transpose();
  f.Nt.row(kStateDim) = lambda.transpose();
  f.w.head<kStateDim>() = d.cwiseSign();
  f.w[kStateDim] = 0.0;
  return f;
}

// x_s = x + P lambda, P_s = P - P Lambda P from Mt = (P N)^T: P lambda is its last row and
// P Lambda P = M diag(w) M^T, of which the navigation block and the sensor diagonal.
SmoothedEpoch smoothedFromFactor(const FullState& nominal, const StateVector& x,
                                 const Eigen::Matrix<double, kNavDim, kNavDim>& P_nav,
                                 const Eigen::Matrix<double, kSensorDim, 1>& sensor_var, const FactorRows& Mt,
                                 const Eigen::Matrix<double, kFactorRows, 1>& w) {
  SmoothedEpoch out;
  out.state = applyCorrection(nominal, StateVector(x + Mt.row(kStateDim).transpose()));
  const FactorRows WMt = w.asDiagonal() * Mt;
  for (int b = 0; b < kNavDim; ++b) {  // the upper triangle, mirrored
    for (int a = 0; a <= b; ++a) out.P_nav(a, b) = out.P_nav(b, a) = P_nav(a, b) - WMt.col(a).dot(Mt.col(b));
  }
  out.sensor_var =
      sensor_var - WMt.rightCols<kSensorDim>().cwiseProduct(Mt.rightCols<kSensorDim>()).colwise().sum().transpose();
  return out;
}

}  // namespace

RtsRecorder::RtsRecorder(const Ekf& ekf, const imu::ImuNoise& noise, bool feedback, const imu::ImuLog* log)
    : noise_(noise), feedback_(feedback), log_(log), prior_sensors_(ekf.priorSensors()) {
  // The recorder smooths the 21 states; a calibrating filter's RTS pass is a second run without
  // calibration states (docs/ekf.md#calibration-states).
  TANDEM_ASSERT(ekf.calibrationLayout().dim == 0, "RtsRecorder: the filter has calibration states");
  addBoundary(ekf, false);
}

void RtsRecorder::addBoundary(const Ekf& ekf, bool update) {
  Boundary& b = boundaries_.emplace_back();  // filled in place: ~11 kB not copied
  b.update = update;
  b.step_index = steps_;
  b.run = runs_.empty() ? 0 : runs_.size() - 1;
  b.offset = runs_.empty() ? 0 : runs_.back().count;
  b.phi.nav_t = open_nav_t_[open_current_];
  b.phi.lambda = open_lambda_;
  if (update) {
    b.P_prior = P_before_update_;
    b.x_prior = x_before_update_;
  }
  b.P_post = ekf.covariance();
  if (update && feedback_) {
    b.correction = ekf.lastCorrection();
    b.x_post = b.correction;
  } else {
    b.correction.setZero();
    b.x_post = ekf.errorEstimate();
  }
  b.nominal_post = ekf.nominal();
  b.mech = ekf.mechanization();
  open_nav_t_[open_current_].setIdentity();
  open_lambda_.setOnes();
  steps_in_segment_ = 0;
}

void RtsRecorder::addStep(const imu::ImuSample& raw) {
  const bool last_is_log = !runs_.empty() && !runs_.back().piece;
  if (last_is_log && !last_output_seen_) silent_steps_.push_back(steps_ - 1);
  ++steps_;
  last_output_seen_ = false;
  if (log_ != nullptr) {
    while (cursor_ < log_->size() && (*log_)[cursor_].t < raw.t) ++cursor_;
    if (cursor_ < log_->size() && sameSample((*log_)[cursor_], raw)) {
      if (last_is_log && runs_.back().first + runs_.back().count == cursor_) {
        ++runs_.back().count;
      } else {
        runs_.push_back(StepRun{cursor_, 1, false});
      }
      ++cursor_;
      return;
    }
  }
  pieces_.push_back(Piece{raw, false});
  runs_.push_back(StepRun{pieces_.size() - 1, 1, true});
}

void RtsRecorder::onPropagate(const Ekf& ekf, const imu::ImuSample& raw_step) {
  addStep(raw_step);
  // Phi(e, b) <- Phi_j Phi(e, b): [nn ns] <- phi_nn [nn ns] + [0, phi_ns diag(lambda)], transposed.
  const Transition& tr = ekf.lastTransition();
  // The product goes from one buffer to the other (no copy per step).
  const FactorNavRows& before = open_nav_t_[open_current_];
  FactorNavRows& after = open_nav_t_[1 - open_current_];
  timesPhiNnTranspose(tr, before, after);
  after.middleRows<kSensorDim>(kNavDim) += open_lambda_.asDiagonal() * tr.phi_ns.transpose();
  open_lambda_ = tr.lambda.cwiseProduct(open_lambda_);
  open_current_ = 1 - open_current_;
  if (++steps_in_segment_ >= kCheckpointSteps) addBoundary(ekf, false);
}

void RtsRecorder::onBeforeUpdate(const Ekf& ekf) {
  P_before_update_ = ekf.covariance();
  x_before_update_ = ekf.errorEstimate();
}

void RtsRecorder::onUpdate(const Ekf& ekf, const UpdateResult& result) {
  if (result.accepted) addBoundary(ekf, true);
}

void RtsRecorder::onOutput(const Ekf& /*ekf*/) {
  if (runs_.empty()) return;
  if (runs_.back().piece) pieces_[runs_.back().first].output_at_end = true;
  last_output_seen_ = true;
}

// Pass 1: the adjoints at the end of every segment, from the last to the first, by
// the segments' transition products; converted at each update (rts.h).
std::vector<RtsRecorder::SegmentEnd> RtsRecorder::adjointsAtBoundaries(std::size_t* failed_nodes) const {
  const std::size_t n = boundaries_.size();
  std::vector<SegmentEnd> ends;
  ends.reserve(n);
  adviseHugePages(ends);  // ~4.5 kB each, written once
  ends.resize(n);
  Adjoint a;  // zero at the end of the run: the smoothed estimate is the filter's there
  for (std::size_t k = n; k-- > 0;) {
    ends[k].adjoint = a;
    if (k == 0) break;
    if (k + 1 < n) {  // through segment k to its start
      const TransitionProduct& p = boundaries_[k + 1].phi;
      StateMatrix phi = StateMatrix::Zero();
      phi.topRows<kNavDim>() = p.nav_t.topRows<kStateDim>().transpose();
      phi.bottomRightCorner<kSensorDim, kSensorDim>() = p.lambda.asDiagonal();
      a.lambda = phi.transpose() * a.lambda;
      a.Lambda = symmetric(phi.transpose().lazyProduct(StateMatrix(a.Lambda.lazyProduct(phi))));
    }
    const Boundary& b = boundaries_[k];
    if (!b.update) continue;  // a checkpoint: prior and posterior are the same
    // The smoothed estimate at the update (relative to the post-update nominal) ...
    const StateVector x_s = b.x_post - b.correction + b.P_post * a.lambda;
    const StateMatrix P_s = symmetric(b.P_post - b.P_post.lazyProduct(StateMatrix(a.Lambda.lazyProduct(b.P_post))));
    ends[k - 1].at_node = smoothedEpoch(b.nominal_post, x_s, P_s);
    // ... and the adjoints on its prior side: lambda = P^-1 (x_s - x), Lambda = P^-1 (P - P_s) P^-1.
    // LDLT (pivoted) also copes with a semi-definite prior, e.g. states with zero noise.
    const Eigen::LDLT<StateMatrix> ldlt(b.P_prior);
    if (ldlt.info() != Eigen::Success && failed_nodes != nullptr) ++*failed_nodes;
    a.lambda = ldlt.solve(StateVector(x_s + b.correction - b.x_prior));
    const StateMatrix G = ldlt.solve(StateMatrix(b.P_prior - P_s));
    a.Lambda = symmetric(ldlt.solve(StateMatrix(G.transpose())));
  }
  return ends;
}

// The filter's own propagation over m steps from boundary b (Ekf::propagate), bit-identical: the
// transitions, the covariance's navigation block and sensor diagonal, the estimates and nominals.
void RtsRecorder::replaySegment(const Boundary& b, std::size_t m, Scratch& s) const {
  s.transition.resize(m);
  s.P_nav.resize(m);
  s.sensor_var.resize(m);
  s.x.resize(m);
  s.nominal.resize(m);
  s.output.resize(m);
  s.Nt.resize(m);
  ins::Strapdown mech = b.mech;
  FullState nominal = b.nominal_post;
  StateMatrix P = b.P_post;
  StateVector x = b.x_post - b.correction;
  std::size_t run = b.run, offset = b.offset;
  for (std::size_t i = 0; i < m; ++i) {
    if (offset == runs_[run].count) {
      ++run;
      offset = 0;
    }
    const StepRun& r = runs_[run];
    const imu::ImuSample& raw = r.piece ? pieces_[r.first].sample : (*log_)[r.first + offset];
    const std::size_t global = b.step_index + i;
    s.output[i] = r.piece ? pieces_[r.first].output_at_end
                          : !(global + 1 == steps_ && !last_output_seen_) &&
                                !std::binary_search(silent_steps_.begin(), silent_steps_.end(), global);
    ++offset;
    const imu::ImuSample c = compensate(raw, nominal.sensors);
    discreteTransition(nominal.nav, c.dtheta_b / c.dt, c.dv_b / c.dt, c.dt, noise_, s.transition[i]);  // in place
    mech.update(c);
    nominal.nav = mech.state();
    propagateCovariance(s.transition[i], P);
    if (feedback_) {
      const double decay = s.transition[i].lambda[0];
      const auto relax = [decay](Eigen::Vector3d& v, const Eigen::Vector3d& v0) { v = v0 + decay * (v - v0); };
      relax(nominal.sensors.gyro_bias, prior_sensors_.gyro_bias);
      relax(nominal.sensors.accel_bias, prior_sensors_.accel_bias);
      relax(nominal.sensors.gyro_scale, prior_sensors_.gyro_scale);
      relax(nominal.sensors.accel_scale, prior_sensors_.accel_scale);
    } else {
      x = propagateError(s.transition[i], x);
    }
    s.P_nav[i] = P.topLeftCorner<kNavDim, kNavDim>();
    s.sensor_var[i] = P.diagonal().tail<kSensorDim>();
    s.x[i] = x;
    s.nominal[i] = nominal;
  }
}

// Pass 2 for one segment: replay it, the information factor backwards through it, then the
// smoothed epochs forwards from the boundary's covariance, in time order (rts.h).
bool RtsRecorder::smoothSegment(std::size_t k, const SegmentEnd& end, Scratch& s, const Sink& sink) const {
  const Boundary& b = boundaries_[k];
  const bool has_end = k + 1 < boundaries_.size();
  const std::size_t m = (has_end ? boundaries_[k + 1].step_index : steps_) - b.step_index;
  if (m == 0) return true;
  replaySegment(b, m, s);
  TANDEM_ASSERT(hasPhiNnPositionStructure(s.transition[0]),
                "rts: Phi_nn lost the block structure the factor products skip");
  // Backward: the factor of Lambda (and lambda) after every step, N_i = Phi_{i+1}^T N_{i+1}.
  const InformationFactor f = informationFactor(end.adjoint.Lambda, end.adjoint.lambda);
  s.Nt[m - 1] = f.Nt;
  for (std::size_t i = m - 1; i-- > 0;) backpropagateFactor(s.transition[i + 1], s.Nt[i + 1], s.Nt[i]);
  FactorRows Nt_start;
  backpropagateFactor(s.transition[0], s.Nt[0], Nt_start);
  // Forward: M = P N from the boundary's covariance (Mt = Nt P, P symmetric); emit in time order.
  FactorRows Mt[2];
  Mt[1].noalias() = Nt_start.lazyProduct(b.P_post);
  const bool ends_at_update = has_end && boundaries_[k + 1].update;
  for (std::size_t i = 0; i < m; ++i) {
    const FactorRows& Mt_i = Mt[i % 2];
    propagateCovarianceFactor(s.transition[i], Mt[(i + 1) % 2], s.Nt[i], Mt[i % 2]);
    if (!s.output[i]) continue;
    if (i + 1 == m && ends_at_update) {
      if (!sink(end.at_node)) return false;
    } else if (!sink(smoothedFromFactor(s.nominal[i], s.x[i], s.P_nav[i], s.sensor_var[i], Mt_i, f.w))) {
      return false;
    }
  }
  return true;
}

}  // namespace tandem::ekf
