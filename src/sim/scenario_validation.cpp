// Scenario names and checks (what simulate() refuses, with the reason).
#include <cmath>
#include <sstream>

#include "tandem/core/units.h"
#include "tandem/sim/scenario.h"
#include "tandem/sim/simulator.h"

namespace tandem::sim {
namespace {

using units::kPi;

constexpr SegmentType kAllTypes[] = {SegmentType::kStatic, SegmentType::kAccelerate,
                                     SegmentType::kCruise, SegmentType::kTurn,
                                     SegmentType::kClimb,  SegmentType::kStop};

std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }
bool nonNegative3(const Eigen::Vector3d& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

Status fail(const std::string& what) { return Error{what}; }

Status checkSegments(const Scenario& s, std::optional<std::size_t>* bad_segment) {
  if (s.segments.empty()) return fail("scenario has no segments");
  double speed = s.initial_speed;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& g = s.segments[i];
    const std::string where =
        "segment " + std::to_string(i + 1) + " (" + segmentTypeName(g.type) + "): ";
    *bad_segment = i;
    if (!std::isfinite(g.duration) || g.duration <= 0.0) {
      return fail(where + "duration must be positive, got " + num(g.duration) + " s");
    }
    switch (g.type) {
      case SegmentType::kStatic:
        if (speed != 0.0) {
          return fail(where + "the vehicle is moving at " + num(speed) +
                      " m/s; add a stop segment before it");
        }
        break;
      case SegmentType::kAccelerate:
        if (!std::isfinite(g.target_speed) || g.target_speed < 0.0) {
          return fail(where + "target speed must be >= 0, got " + num(g.target_speed) + " m/s");
        }
        speed = g.target_speed;
        break;
      case SegmentType::kStop:
        speed = 0.0;
        break;
      case SegmentType::kTurn:
        if (!std::isfinite(g.turn_angle)) return fail(where + "turn angle is not finite");
        if (!std::isfinite(g.bank) || std::abs(g.bank) >= 0.5 * kPi) {
          return fail(where + "bank must be within (-90, 90) deg, got " +
                      num(units::radToDeg(g.bank)) + " deg");
        }
        break;
      case SegmentType::kClimb:
        if (!std::isfinite(g.target_pitch) || std::abs(g.target_pitch) >= 0.5 * kPi) {
          return fail(where + "pitch must be within (-90, 90) deg, got " +
                      num(units::radToDeg(g.target_pitch)) + " deg");
        }
        break;
      case SegmentType::kCruise:
        break;
    }
  }
  bad_segment->reset();
  return Ok{};
}

Status checkInitial(const Scenario& s) {
  if (!finite3(s.p0_llh)) return fail("initial position is not finite");
  if (std::abs(s.p0_llh.x()) >= 0.5 * kPi) {
    return fail("initial latitude must be within (-90, 90) deg, got " +
                num(units::radToDeg(s.p0_llh.x())) + " deg (NED is undefined at the poles)");
  }
  if (!std::isfinite(s.initial_yaw)) return fail("initial yaw is not finite");
  if (!std::isfinite(s.initial_speed) || s.initial_speed < 0.0) {
    return fail("initial speed must be >= 0, got " + num(s.initial_speed) + " m/s");
  }
  if (!std::isfinite(s.imu_rate_hz) || s.imu_rate_hz <= 0.0 || s.imu_rate_hz > 1e6) {
    return fail("IMU rate must be in (0, 1e6] Hz, got " + num(s.imu_rate_hz) + " Hz");
  }
  return Ok{};
}

Status checkVibration(const Scenario& s) {
  if (!s.vibration) return Ok{};
  const Vibration& v = *s.vibration;
  if (!nonNegative3(v.angular_amplitude) || !nonNegative3(v.linear_amplitude)) {
    return fail("vibration amplitudes must be finite and >= 0");
  }
  if (!v.angular_amplitude.isZero() &&
      (!std::isfinite(v.angular_frequency_hz) || v.angular_frequency_hz <= 0.0)) {
    return fail("angular vibration frequency must be positive, got " + num(v.angular_frequency_hz) +
                " Hz");
  }
  if (!v.linear_amplitude.isZero() &&
      (!std::isfinite(v.linear_frequency_hz) || v.linear_frequency_hz <= 0.0)) {
    return fail("linear vibration frequency must be positive, got " + num(v.linear_frequency_hz) +
                " Hz");
  }
  if (!std::isfinite(v.speed_ref) || v.speed_ref < 0.0) {
    return fail("vibration reference speed must be >= 0, got " + num(v.speed_ref) + " m/s");
  }
  return Ok{};
}

Status checkMounting(const Scenario& s) {
  if (!s.mounting) return Ok{};
  const ImuMounting& m = *s.mounting;
  if (!finite3(m.rpy)) return fail("IMU mounting angles are not finite");
  if (!std::isfinite(m.yaw_sway_amplitude) || m.yaw_sway_amplitude < 0.0) {
    return fail("IMU mounting yaw sway amplitude must be >= 0, got " +
                num(units::radToDeg(m.yaw_sway_amplitude)) + " deg");
  }
  if (m.yaw_sway_amplitude > 0.0 &&
      (!std::isfinite(m.yaw_sway_period) || m.yaw_sway_period <= 0.0)) {
    return fail("IMU mounting yaw sway period must be positive, got " + num(m.yaw_sway_period) +
                " s");
  }
  if (!std::isfinite(m.sway_speed_ref) || m.sway_speed_ref < 0.0) {
    return fail("IMU mounting sway reference speed must be >= 0, got " + num(m.sway_speed_ref) +
                " m/s");
  }
  return Ok{};
}

Status checkImuErrors(const Scenario& s) {
  if (!s.imu_errors) return Ok{};
  const imu::ImuErrorModel& m = *s.imu_errors;
  const Eigen::Vector3d stds[] = {
      m.arw,          m.vrw,      m.gyro_turn_on_std, m.accel_turn_on_std, m.gyro_gm_std,
      m.accel_gm_std, m.gyro_rrw, m.accel_rrw,        m.gyro_scale_std,    m.accel_scale_std};
  for (const Eigen::Vector3d& v : stds) {
    if (!nonNegative3(v)) return fail("IMU error model: every std must be finite and >= 0");
  }
  if (!(m.gyro_misalignment_std >= 0.0) || !(m.accel_misalignment_std >= 0.0) ||
      !std::isfinite(m.gyro_misalignment_std) || !std::isfinite(m.accel_misalignment_std)) {
    return fail("IMU error model: misalignment std must be finite and >= 0");
  }
  if (!std::isfinite(m.gm_corr_time) || m.gm_corr_time <= 0.0) {
    return fail("IMU error model: bias correlation time must be positive, got " +
                num(m.gm_corr_time) + " s");
  }
  return Ok{};
}

Status checkGnss(const Scenario& s) {
  const GnssSimOptions& g = s.gnss;
  if (!g.enabled) return Ok{};
  if (!std::isfinite(g.rate_hz) || g.rate_hz <= 0.0 || g.rate_hz > 1e6) {
    return fail("GNSS rate must be in (0, 1e6] Hz, got " + num(g.rate_hz) + " Hz");
  }
  if (!finite3(g.p_b_a_b)) return fail("GNSS lever arm is not finite");
  if (!nonNegative3(g.pos_std_n) || !nonNegative3(g.vel_std_n)) {
    return fail("GNSS position/velocity std must be finite and >= 0");
  }
  for (const auto& [begin, end] : g.outages) {
    if (!std::isfinite(begin) || !std::isfinite(end) || begin < 0.0 || end <= begin) {
      return fail("GNSS outage [" + num(begin) + ", " + num(end) +
                  ") s must satisfy 0 <= start < end");
    }
  }
  if (!(g.outlier_probability >= 0.0 && g.outlier_probability <= 1.0)) {
    return fail("GNSS outlier probability must be in [0, 1], got " + num(g.outlier_probability));
  }
  if (!std::isfinite(g.outlier_magnitude) || g.outlier_magnitude < 0.0) {
    return fail("GNSS outlier magnitude must be >= 0, got " + num(g.outlier_magnitude) + " m");
  }
  return Ok{};
}

}  // namespace

const char* segmentTypeName(SegmentType type) {
  switch (type) {
    case SegmentType::kStatic:
      return "static";
    case SegmentType::kAccelerate:
      return "accelerate";
    case SegmentType::kCruise:
      return "cruise";
    case SegmentType::kTurn:
      return "turn";
    case SegmentType::kClimb:
      return "climb";
    case SegmentType::kStop:
      return "stop";
  }
  return "unknown";
}

std::optional<SegmentType> segmentTypeFromString(const std::string& name) {
  for (SegmentType t : kAllTypes) {
    if (name == segmentTypeName(t)) return t;
  }
  return std::nullopt;
}

Status validateScenario(const Scenario& scenario, std::optional<std::size_t>* bad_segment) {
  std::optional<std::size_t> segment;
  std::optional<std::size_t>& where = bad_segment ? *bad_segment : segment;
  where.reset();
  for (Status (*check)(const Scenario&) :
       {checkInitial, checkVibration, checkMounting, checkImuErrors, checkGnss}) {
    Status status = check(scenario);
    if (!status) return status;
  }
  Status status = checkSegments(scenario, &where);
  if (!status) return status;
  double duration = 0.0;
  for (const Segment& g : scenario.segments) duration += g.duration;
  if (duration * scenario.imu_rate_hz < 1.0) {
    return fail("scenario (" + num(duration) + " s) is shorter than one IMU interval");
  }
  return Ok{};
}

}  // namespace tandem::sim
