#include "tandem/sim/trajectory.h"

#include <algorithm>
#include <cmath>

#include "tandem/core/assert.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::sim {
namespace {

using units::kPi;

// Phases of the vibration on the three axes (roll, pitch, yaw / N, E, D).
const Eigen::Array3d kVibrationPhase(0.0, 0.5 * kPi, 0.25 * kPi);

// The raised-cosine transition x(u) = u - sin(2 pi u) / (2 pi) and dx/du.
struct Transition {
  double value;
  double rate;  // per unit u
};

Transition raisedCosine(double u) {
  const double two_pi_u = 2.0 * kPi * u;
  return {u - std::sin(two_pi_u) / (2.0 * kPi), 1.0 - std::cos(two_pi_u)};
}

// A_i sin(w tau + phase_i) and its first two time derivatives.
struct Oscillation {
  Eigen::Vector3d value;
  Eigen::Vector3d rate;
  Eigen::Vector3d accel;
};

Oscillation oscillation(const Eigen::Vector3d& amplitude, double frequency_hz, double tau) {
  const double w = 2.0 * kPi * frequency_hz;
  const Eigen::Array3d arg = w * tau + kVibrationPhase;
  const Eigen::Array3d s = arg.sin();
  const Eigen::Array3d c = arg.cos();
  const Eigen::Array3d a = amplitude.array();
  return {(a * s).matrix(), (w * a * c).matrix(), (-w * w * a * s).matrix()};
}

// A speed envelope e = s / speed_ref and its first two time derivatives.
struct Envelope {
  double value;
  double rate;
  double accel;
};

// e(tau) x(tau) for an oscillation x: the product rule to the second derivative.
Oscillation scaled(const Oscillation& x, const Envelope& e) {
  return {e.value * x.value, e.rate * x.value + e.value * x.rate,
          e.accel * x.value + 2.0 * e.rate * x.rate + e.value * x.accel};
}

bool swaying(const std::optional<ImuMounting>& m) {
  return m && m->yaw_sway_amplitude != 0.0;
}

}  // namespace

Trajectory::Trajectory(const Scenario& scenario)
    : vibration_(scenario.vibration), mounting_(scenario.mounting) {
  if (mounting_) q_v_b0_ = quatFromEuler(mounting_->rpy);
  // Vibration or sway that does not stop with the vehicle.
  const bool always_moving = (vibration_ && vibration_->speed_ref <= 0.0) ||
                             (swaying(mounting_) && mounting_->sway_speed_ref <= 0.0);
  TANDEM_ASSERT(!scenario.segments.empty(), "Trajectory: no segments (validate first)");
  double tau = 0.0;
  double speed = scenario.initial_speed;
  double yaw = scenario.initial_yaw;
  double pitch = 0.0;
  for (const Segment& segment : scenario.segments) {
    TANDEM_ASSERT(segment.duration > 0.0, "Trajectory: non-positive duration (validate first)");
    Piece p;
    p.tau0 = tau;
    p.length = segment.duration;
    p.speed0 = speed;
    p.yaw0 = yaw;
    p.pitch0 = pitch;
    switch (segment.type) {
      case SegmentType::kStatic:
      case SegmentType::kCruise:
        break;
      case SegmentType::kAccelerate:
        p.d_speed = segment.target_speed - speed;
        break;
      case SegmentType::kStop:
        p.d_speed = -speed;
        break;
      case SegmentType::kTurn:
        p.d_yaw = segment.turn_angle;
        p.bank = segment.bank;
        break;
      case SegmentType::kClimb:
        p.d_pitch = segment.target_pitch - pitch;
        break;
    }
    p.constant = !always_moving && p.speed0 == 0.0 && p.d_speed == 0.0 && p.d_yaw == 0.0 &&
                 p.d_pitch == 0.0 && p.bank == 0.0;
    speed += p.d_speed;
    yaw += p.d_yaw;
    pitch += p.d_pitch;
    tau += segment.duration;
    if (!pieces_.empty()) boundaries_.push_back(p.tau0);
    pieces_.push_back(p);
  }
  duration_ = tau;
}

std::size_t Trajectory::pieceIndex(double tau) const {
  // The last piece whose start is <= tau (the first one before the start).
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), tau,
                                   [](double t, const Piece& p) { return t < p.tau0; });
  return it == pieces_.begin() ? 0 : static_cast<std::size_t>(it - pieces_.begin()) - 1;
}

bool Trajectory::isStationary(double tau) const { return pieces_[pieceIndex(tau)].constant; }

double Trajectory::maxVibrationHz() const {
  double f = 0.0;
  if (vibration_) f = std::max(vibration_->angular_frequency_hz, vibration_->linear_frequency_hz);
  if (swaying(mounting_)) f = std::max(f, 1.0 / mounting_->yaw_sway_period);
  return f;
}

Motion Trajectory::motionAt(double tau) const {
  const Piece& p = pieces_[pieceIndex(tau)];
  const double u = std::clamp((tau - p.tau0) / p.length, 0.0, 1.0);
  const Transition tr = raisedCosine(u);
  const double rate_scale = tr.rate / p.length;  // d(transition)/d(tau)
  const double speed = p.speed0 + p.d_speed * tr.value;
  const double speed_rate = p.d_speed * rate_scale;
  const double path_yaw = p.yaw0 + p.d_yaw * tr.value;
  const double path_yaw_rate = p.d_yaw * rate_scale;
  const double path_pitch = p.pitch0 + p.d_pitch * tr.value;
  const double path_pitch_rate = p.d_pitch * rate_scale;
  const double sin_pi_u = std::sin(kPi * u);
  const double bank = p.bank * sin_pi_u * sin_pi_u;
  const double bank_rate = p.bank * kPi / p.length * std::sin(2.0 * kPi * u);

  Motion m;
  // Velocity along the path direction (body x without vibration) and its derivative.
  const double cp = std::cos(path_pitch), sp = std::sin(path_pitch);
  const double cy = std::cos(path_yaw), sy = std::sin(path_yaw);
  const Eigen::Vector3d dir(cp * cy, cp * sy, -sp);
  const Eigen::Vector3d dir_rate(-sp * path_pitch_rate * cy - cp * sy * path_yaw_rate,
                                 -sp * path_pitch_rate * sy + cp * cy * path_yaw_rate,
                                 -cp * path_pitch_rate);
  m.v_eb_n = speed * dir;
  m.a_eb_n = speed_rate * dir + speed * dir_rate;
  m.rpy = Eigen::Vector3d(bank, path_pitch, path_yaw);
  m.rpy_rate = Eigen::Vector3d(bank_rate, path_pitch_rate, path_yaw_rate);
  // s / s_ref and its derivatives (d^2 s / dtau^2 from the raised-cosine rate).
  const double speed_accel = p.d_speed * 2.0 * kPi * std::sin(2.0 * kPi * u) / (p.length * p.length);
  const auto envelope = [&](double speed_ref) {
    return Envelope{speed / speed_ref, speed_rate / speed_ref, speed_accel / speed_ref};
  };
  if (vibration_) {
    Oscillation angular =
        oscillation(vibration_->angular_amplitude, vibration_->angular_frequency_hz, tau);
    Oscillation linear =
        oscillation(vibration_->linear_amplitude, vibration_->linear_frequency_hz, tau);
    if (vibration_->speed_ref > 0.0) {
      const Envelope e = envelope(vibration_->speed_ref);
      angular = scaled(angular, e);
      linear = scaled(linear, e);
    }
    m.rpy += angular.value;
    m.rpy_rate += angular.rate;
    m.v_eb_n += linear.rate;
    m.a_eb_n += linear.accel;
  }
  m.R_n_b = dcmFromEuler(m.rpy);
  const double sr = std::sin(m.rpy.x()), cr = std::cos(m.rpy.x());
  const double st = std::sin(m.rpy.y()), ct = std::cos(m.rpy.y());
  const Eigen::Vector3d& d = m.rpy_rate;
  m.w_nb_b = Eigen::Vector3d(d.x() - d.z() * st, d.y() * cr + d.z() * sr * ct,
                             -d.y() * sr + d.z() * cr * ct);
  if (!mounting_) return m;
  // The IMU frame: R_n_b = R_n_v R_v_b, w_nb_b = R_b_v w_nv_v + R_v_b0^T [0, 0, psi_sway'].
  double sway = 0.0, sway_rate = 0.0;
  if (swaying(mounting_)) {
    const double w = 2.0 * kPi / mounting_->yaw_sway_period;
    const double a = mounting_->yaw_sway_amplitude;
    Envelope e{1.0, 0.0, 0.0};
    if (mounting_->sway_speed_ref > 0.0) e = envelope(mounting_->sway_speed_ref);
    sway = a * e.value * std::sin(w * tau);
    sway_rate = a * (e.rate * std::sin(w * tau) + e.value * w * std::cos(w * tau));
  }
  m.q_v_b = Eigen::Quaterniond(Eigen::AngleAxisd(sway, Eigen::Vector3d::UnitZ())) * q_v_b0_;
  const Eigen::Matrix3d R_v_b = m.q_v_b->toRotationMatrix();
  m.R_n_b = m.R_n_b * R_v_b;
  m.w_nb_b = R_v_b.transpose() * m.w_nb_b +
             q_v_b0_.conjugate() * Eigen::Vector3d(0.0, 0.0, sway_rate);
  return m;
}

Eigen::Quaterniond Trajectory::attitude(const Motion& m) {
  if (!m.q_v_b) return quatFromEuler(m.rpy);
  return (quatFromEuler(m.rpy) * *m.q_v_b).normalized();
}

SensorRates Trajectory::sensorRates(const Motion& m, const Eigen::Vector3d& p_llh) {
  const Eigen::Vector3d w_ie_n = geodesy::earthRateNed(p_llh.x());
  const Eigen::Vector3d w_en_n = geodesy::transportRateNed(p_llh, m.v_eb_n);
  const Eigen::Vector3d g_n = geodesy::normalGravityNed(p_llh.x(), p_llh.z());
  const Eigen::Matrix3d R_b_n = m.R_n_b.transpose();
  SensorRates r;
  r.w_ib_b = m.w_nb_b + R_b_n * (w_ie_n + w_en_n);
  r.f_ib_b = R_b_n * (m.a_eb_n - g_n + (2.0 * w_ie_n + w_en_n).cross(m.v_eb_n));
  return r;
}

Eigen::Vector3d Trajectory::llhRate(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_eb_n) {
  return geodesy::llhPerNed(p_llh).cwiseProduct(v_eb_n);
}

}  // namespace tandem::sim
