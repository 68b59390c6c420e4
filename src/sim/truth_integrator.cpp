#include "tandem/sim/truth_integrator.h"

#include <algorithm>
#include <cmath>

#include "tandem/core/assert.h"
#include "tandem/core/rotation.h"

namespace tandem::sim {
namespace {

// Boundaries closer than this to a span end are not split at [s].
constexpr double kMinSplit = 1e-9;
constexpr double kNsToS = 1e-9;

}  // namespace

TruthIntegrator::TruthIntegrator(const Trajectory& trajectory, const Eigen::Vector3d& p0_llh,
                                 double max_step)
    : trajectory_(trajectory), max_step_(max_step), p_llh_(p0_llh) {
  TANDEM_ASSERT(max_step > 0.0, "TruthIntegrator: max_step must be positive");
}

void TruthIntegrator::advanceTo(std::int64_t tau_ns) {
  TANDEM_ASSERT(tau_ns > now_ns_, "TruthIntegrator::advanceTo: time must increase");
  const double tau0 = static_cast<double>(now_ns_) * kNsToS;
  const double length = static_cast<double>(tau_ns - now_ns_) * kNsToS;
  // Split at the segment boundaries strictly inside (tau0, tau0 + length).
  const std::vector<double>& b = trajectory_.boundaries();
  double offset = 0.0;
  for (auto it = std::upper_bound(b.begin(), b.end(), tau0 + kMinSplit); it != b.end(); ++it) {
    const double split = *it - tau0;
    if (split > length - kMinSplit) break;
    integrateSpan(tau0 + offset, split - offset);
    offset = split;
  }
  integrateSpan(tau0 + offset, length - offset);
  now_ns_ = tau_ns;
}

void TruthIntegrator::integrateSpan(double tau0, double length) {
  if (trajectory_.isStationary(tau0 + 0.5 * length)) {
    const SensorRates r = Trajectory::sensorRates(trajectory_.motionAt(tau0), p_llh_);
    dtheta_b_ += r.w_ib_b * length;
    dv_b_ += r.f_ib_b * length;
    return;
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(length / max_step_ - 1e-9)));
  const double h = length / steps;
  Motion m0 = trajectory_.motionAt(tau0);
  for (int i = 0; i < steps; ++i) {
    const Motion m_mid = trajectory_.motionAt(tau0 + (i + 0.5) * h);
    const Motion m1 = trajectory_.motionAt(tau0 + (i + 1) * h);
    rk4Step(h, m0, m_mid, m1);
    m0 = m1;
  }
}

void TruthIntegrator::rk4Step(double h, const Motion& m0, const Motion& m_mid, const Motion& m1) {
  const Eigen::Vector3d y0 = p_llh_;
  const Eigen::Vector3d k1 = Trajectory::llhRate(y0, m0.v_eb_n);
  const SensorRates r1 = Trajectory::sensorRates(m0, y0);
  const Eigen::Vector3d y2 = y0 + 0.5 * h * k1;
  const Eigen::Vector3d k2 = Trajectory::llhRate(y2, m_mid.v_eb_n);
  const SensorRates r2 = Trajectory::sensorRates(m_mid, y2);
  const Eigen::Vector3d y3 = y0 + 0.5 * h * k2;
  const Eigen::Vector3d k3 = Trajectory::llhRate(y3, m_mid.v_eb_n);
  const SensorRates r3 = Trajectory::sensorRates(m_mid, y3);
  const Eigen::Vector3d y4 = y0 + h * k3;
  const Eigen::Vector3d k4 = Trajectory::llhRate(y4, m1.v_eb_n);
  const SensorRates r4 = Trajectory::sensorRates(m1, y4);
  const double w = h / 6.0;
  addToPosition(w * (k1 + 2.0 * (k2 + k3) + k4));
  dtheta_b_ += w * (r1.w_ib_b + 2.0 * (r2.w_ib_b + r3.w_ib_b) + r4.w_ib_b);
  dv_b_ += w * (r1.f_ib_b + 2.0 * (r2.f_ib_b + r3.f_ib_b) + r4.f_ib_b);
}

void TruthIntegrator::addToPosition(const Eigen::Vector3d& dp_llh) {
  const Eigen::Vector3d corrected = dp_llh - p_llh_compensation_;
  const Eigen::Vector3d sum = p_llh_ + corrected;
  p_llh_compensation_ = (sum - p_llh_) - corrected;
  p_llh_ = sum;
}

void TruthIntegrator::takeIncrements(Eigen::Vector3d* dtheta_b, Eigen::Vector3d* dv_b) {
  *dtheta_b = dtheta_b_;
  *dv_b = dv_b_;
  dtheta_b_.setZero();
  dv_b_.setZero();
}

TruthSample TruthIntegrator::sample(Timestamp start) const {
  const Motion m = trajectory_.motionAt(static_cast<double>(now_ns_) * kNsToS);
  const SensorRates r = Trajectory::sensorRates(m, p_llh_);
  TruthSample s;
  s.state.t = start.plusNanoseconds(now_ns_);
  s.state.p_llh = Eigen::Vector3d(p_llh_.x(), wrapPi(p_llh_.y()), p_llh_.z());
  s.state.v_eb_n = m.v_eb_n;
  s.state.q_n_b = Trajectory::attitude(m);
  s.w_ib_b = r.w_ib_b;
  s.f_ib_b = r.f_ib_b;
  return s;
}

double defaultMaxStep(const Scenario& scenario, const Trajectory& trajectory) {
  constexpr int kSubStepsPerImu = 8;
  constexpr int kSubStepsPerPeriod = 512;
  double step = 1.0 / (scenario.imu_rate_hz * kSubStepsPerImu);
  double shortest = trajectory.duration();
  for (const Segment& s : scenario.segments) shortest = std::min(shortest, s.duration);
  step = std::min(step, shortest / kSubStepsPerPeriod);
  const double f_max = trajectory.maxVibrationHz();
  if (f_max > 0.0) step = std::min(step, 1.0 / (f_max * kSubStepsPerPeriod));
  return step;
}

}  // namespace tandem::sim
