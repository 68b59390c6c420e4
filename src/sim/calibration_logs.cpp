// Calibration-experiment logs with exact increments and known errors (see
// calibration_logs.h for the truth model and the flicker bias bank).
#include "tandem/sim/calibration_logs.h"

#include <cmath>
#include <cstdio>

#include "tandem/core/assert.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"
#include "tandem/sim/imu_errors.h"
#include "tandem/sim/random.h"

namespace tandem::sim {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// One piece of the attitude history: rotation about the body axis `axis` with
// the rate going linearly from rate0 to rate1 over the duration.
struct Motion {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double rate0 = 0.0;
  double rate1 = 0.0;
  double duration = 0.0;
  LogSegmentTruth truth;

  double accel() const { return (rate1 - rate0) / duration; }
  double theta(double u) const { return rate0 * u + 0.5 * accel() * u * u; }
  bool still() const { return rate0 == 0.0 && rate1 == 0.0; }
};

// Gauss-Legendre, 5 points on [-1, 1].
constexpr double kGlNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                0.9061798459386640};
constexpr double kGlWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                  0.4786286704993665, 0.2369268850561891};

// Exp(-a theta) v (Rodrigues), a a unit vector.
Eigen::Vector3d rotateBack(const Eigen::Vector3d& a, double theta, const Eigen::Vector3d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return v * c - a.cross(v) * s + a * a.dot(v) * (1.0 - c);
}

class FlickerBank {
 public:
  FlickerBank(const FlickerBias& f, double dt, std::uint64_t seed)
      : random_(seed, static_cast<RandomStream>(0x464c4b)) {  // "FLK"
    Vector6d b;
    b << f.gyro, f.accel;
    active_ = b.cwiseAbs().maxCoeff() > 0.0;
    if (!active_) return;
    TANDEM_ASSERT(f.tau_lo > 0.0 && f.tau_hi >= f.tau_lo, "FlickerBias: need 0 < tau_lo <= tau_hi");
    sigma_ = b * std::sqrt(std::log(2.0) / units::kPi);
    for (double tau = f.tau_lo; tau <= f.tau_hi * (1.0 + 1e-12); tau *= 2.0) {
      const double phi = std::exp(-dt / tau);
      phi_.push_back(phi);
      drive_.push_back(std::sqrt(1.0 - phi * phi));
      Vector6d x;
      for (int c = 0; c < 6; ++c) x[c] = sigma_[c] * random_.normal();
      state_.push_back(x);
    }
  }

  // Advances one sample; the summed bias of gyro (head) and accel (tail).
  Vector6d step() {
    Vector6d total = Vector6d::Zero();
    if (!active_) return total;
    for (std::size_t k = 0; k < state_.size(); ++k) {
      for (int c = 0; c < 6; ++c) {
        state_[k][c] = phi_[k] * state_[k][c] + drive_[k] * sigma_[c] * random_.normal();
      }
      total += state_[k];
    }
    return total;
  }

 private:
  RandomSource random_;
  bool active_ = false;
  Vector6d sigma_ = Vector6d::Zero();
  std::vector<double> phi_, drive_;
  std::vector<Vector6d> state_;
};

// Adds the exact increments over [ua, ub] (piece-local seconds; length = ub - ua
// from the integer stamps) of `m`, whose start attitude gives w0 = R_b_n0 w_ie_n
// and g0 = R_b_n0 g_n.
void integratePiece(const Motion& m, double ua, double ub, double length, const Eigen::Vector3d& w0,
                    const Eigen::Vector3d& g0, imu::ImuSample& s) {
  s.dtheta_b += m.axis * (m.theta(ub) - m.theta(ua));
  if (m.still()) {
    s.dtheta_b += w0 * length;
    s.dv_b -= g0 * length;
    return;
  }
  const double mid = 0.5 * (ua + ub), half = 0.5 * length;
  for (int j = 0; j < 5; ++j) {
    const double theta = m.theta(mid + half * kGlNodes[j]);
    s.dtheta_b += half * kGlWeights[j] * rotateBack(m.axis, theta, w0);
    s.dv_b -= half * kGlWeights[j] * rotateBack(m.axis, theta, g0);
  }
}

CalibrationLog generate(std::vector<Motion> plan, const Eigen::Matrix3d& R_n_b0,
                        const LogCommon& c) {
  TANDEM_ASSERT(c.rate_hz > 0.0, "calibration log: rate_hz must be positive");
  const std::int64_t dt_ns = std::llround(1e9 / c.rate_hz);
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  const Eigen::Vector3d w_ie_n = geodesy::earthRateNed(c.site.lat);
  const Eigen::Vector3d g_n = geodesy::normalGravityNed(c.site.lat, c.site.h);

  // Piece boundaries (ns from the start) and start attitudes.
  std::vector<std::int64_t> begin_ns, end_ns;
  std::vector<Eigen::Matrix3d> R_start;
  Eigen::Matrix3d R = R_n_b0;
  std::int64_t cursor = 0;
  CalibrationLog out;
  for (Motion& m : plan) {
    TANDEM_ASSERT(m.duration > 0.0, "calibration log: piece durations must be positive");
    begin_ns.push_back(cursor);
    cursor += std::llround(m.duration * 1e9);
    end_ns.push_back(cursor);
    R_start.push_back(R);
    m.truth.t0 = c.start.plusNanoseconds(begin_ns.back());
    m.truth.t1 = c.start.plusNanoseconds(cursor);
    m.truth.R_n_b = R;
    out.segments.push_back(m.truth);
    R = R * rotExp(m.axis * m.theta(m.duration));
  }

  ImuErrorInjector injector(c.errors.model, c.errors.seed);
  FlickerBank flicker(c.errors.flicker, dt, c.errors.seed);
  const std::int64_t samples = cursor / dt_ns;
  out.measured.reserve(static_cast<std::size_t>(samples));
  std::size_t p = 0;
  Vector6d bias_sum = Vector6d::Zero();
  for (std::int64_t k = 1; k <= samples; ++k) {
    const std::int64_t a_ns = (k - 1) * dt_ns, b_ns = k * dt_ns;
    imu::ImuSample exact;
    exact.t = c.start.plusNanoseconds(b_ns);
    exact.dt = dt;
    while (end_ns[p] <= a_ns) ++p;
    for (std::size_t q = p; q < plan.size() && begin_ns[q] < b_ns; ++q) {
      const std::int64_t from = std::max(a_ns, begin_ns[q]), to = std::min(b_ns, end_ns[q]);
      const double ua = static_cast<double>(from - begin_ns[q]) * 1e-9;
      const double ub = static_cast<double>(to - begin_ns[q]) * 1e-9;
      const Eigen::Matrix3d R_b_n = R_start[q].transpose();
      integratePiece(plan[q], ua, ub, static_cast<double>(to - from) * 1e-9, R_b_n * w_ie_n,
                     R_b_n * g_n, exact);
    }
    imu::ImuSample measured = injector.apply(exact);
    const Vector6d bias = flicker.step();
    measured.dtheta_b += bias.head<3>() * dt;
    measured.dv_b += bias.tail<3>() * dt;
    out.measured.push_back(measured);
    bias_sum.head<3>() += injector.gyroBias() + bias.head<3>();
    bias_sum.tail<3>() += injector.accelBias() + bias.tail<3>();
  }
  if (samples > 0) {
    out.gyro_bias_mean = bias_sum.head<3>() / static_cast<double>(samples);
    out.accel_bias_mean = bias_sum.tail<3>() / static_cast<double>(samples);
  }
  out.gyro_scale = injector.gyroScale();
  out.accel_scale = injector.accelScale();
  out.gyro_misalignment = injector.gyroMisalignment();
  out.accel_misalignment = injector.accelMisalignment();
  return out;
}

Motion still(double duration, const std::string& label, bool steady = true) {
  Motion m;
  m.duration = duration;
  m.truth.label = label;
  m.truth.steady = steady;
  return m;
}

// Constant-rate rotation from R_from to R_to (in body axes) over `duration`.
Motion reorient(const Eigen::Matrix3d& R_from, const Eigen::Matrix3d& R_to, double duration,
                const std::string& label) {
  const Eigen::Vector3d phi = rotLog(R_from.transpose() * R_to);
  Motion m = still(duration, label, false);
  if (phi.norm() > 0.0) {
    m.axis = phi.normalized();
    m.rate0 = m.rate1 = phi.norm() / duration;
  }
  return m;
}

std::string positionLabel(const Eigen::Matrix3d& R_n_b, std::size_t index) {
  const Eigen::Vector3d up_b = R_n_b.transpose() * Eigen::Vector3d(0.0, 0.0, -1.0);
  Eigen::Index axis = 0;
  const double largest = up_b.cwiseAbs().maxCoeff(&axis);
  if (largest > 1.0 - 1e-9) return std::string(1, "xyz"[axis]) + (up_b[axis] > 0 ? "up" : "down");
  return "position " + std::to_string(index + 1);
}

}  // namespace

Eigen::Matrix3d attitudeWithAxisVertical(int axis, bool up, double yaw) {
  TANDEM_ASSERT(axis >= 0 && axis < 3, "attitudeWithAxisVertical: axis must be 0, 1 or 2");
  Eigen::Matrix3d R;  // columns: body axes in n
  const int next = (axis + 1) % 3, last = (axis + 2) % 3;
  R.col(axis) = Eigen::Vector3d(0.0, 0.0, up ? -1.0 : 1.0);
  R.col(next) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  R.col(last) = R.col(axis).cross(R.col(next));
  return R;
}

std::vector<Eigen::Matrix3d> sixPositionAttitudes(double yaw) {
  std::vector<Eigen::Matrix3d> attitudes;
  for (int axis = 0; axis < 3; ++axis) {
    attitudes.push_back(attitudeWithAxisVertical(axis, true, yaw));
    attitudes.push_back(attitudeWithAxisVertical(axis, false, yaw));
  }
  return attitudes;
}

CalibrationLog staticLog(const StaticLogOptions& options) {
  return generate({still(options.duration_s, "static")}, dcmFromEuler(options.rpy), options.common);
}

CalibrationLog rateTableLog(const RateTableLogOptions& o) {
  TANDEM_ASSERT(!o.axes.empty() && !o.rates.empty(), "rateTableLog: axes and rates must be given");
  TANDEM_ASSERT(o.segment_s > o.ramp_s && o.ramp_s > 0.0,
                "rateTableLog: need segment_s > ramp_s > 0");
  std::vector<Motion> plan;
  const Eigen::Matrix3d R0 = attitudeWithAxisVertical(o.axes.front(), !o.axis_down, o.yaw);
  Eigen::Matrix3d R = R0;  // attitude at the end of the plan so far
  const auto append = [&](const Motion& m) {
    plan.push_back(m);
    R = R * rotExp(m.axis * m.theta(m.duration));
  };
  for (std::size_t i = 0; i < o.axes.size(); ++i) {
    const int a = o.axes[i];
    const std::string name(1, "xyz"[a]);
    if (i > 0) {
      append(reorient(R, attitudeWithAxisVertical(a, !o.axis_down, o.yaw), o.remount_s,
                      "remount " + name));
    }
    append(still(o.lead_s, "static " + name));
    const auto spin = [&](double from, double to, double duration, bool steady) {
      char label[48];
      std::snprintf(label, sizeof(label), "%s=%+g deg/s", name.c_str(), to * units::kRadToDeg);
      Motion m = still(duration, label, steady);
      m.axis = Eigen::Vector3d::Unit(a);
      m.rate0 = from;
      m.rate1 = to;
      m.truth.axis = a;
      m.truth.rate = to;
      append(m);
    };
    double previous = 0.0;
    for (double rate : o.rates) {
      spin(previous, rate, o.ramp_s, false);
      spin(rate, rate, o.segment_s - o.ramp_s, true);
      previous = rate;
    }
    spin(previous, 0.0, o.ramp_s, false);
    append(still(o.lead_s, "static " + name));
  }
  return generate(plan, R0, o.common);
}

CalibrationLog multiPositionLog(const MultiPositionLogOptions& o) {
  TANDEM_ASSERT(!o.attitudes.empty(), "multiPositionLog: no attitudes");
  std::vector<Motion> plan;
  Eigen::Matrix3d R = o.attitudes.front();
  for (std::size_t i = 0; i < o.attitudes.size(); ++i) {
    if (i > 0) {
      plan.push_back(reorient(R, o.attitudes[i], o.transition_s, "transition"));
      R = R * rotExp(plan.back().axis * plan.back().theta(o.transition_s));
    }
    plan.push_back(still(o.hold_s, positionLabel(o.attitudes[i], i)));
  }
  return generate(plan, o.attitudes.front(), o.common);
}

}  // namespace tandem::sim
