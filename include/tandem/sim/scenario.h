#pragma once
// A simulation scenario: a land-vehicle (or static) trajectory described by
// segments, the IMU error model to inject and the GNSS to synthesize.
// SI units inside (the YAML reader in io converts degrees etc. once).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tandem/core/time.h"
#include "tandem/imu/imu_model.h"

namespace tandem::sim {

enum class SegmentType { kStatic, kAccelerate, kCruise, kTurn, kClimb, kStop };

// "static" | "accelerate" | "cruise" | "turn" | "climb" | "stop" (the YAML names).
const char* segmentTypeName(SegmentType type);
std::optional<SegmentType> segmentTypeFromString(const std::string& name);

// Every change (speed, heading, pitch, bank) follows a smooth raised-cosine
// rate profile over the segment, so the motion is C^2 and the IMU signals are
// continuous.
struct Segment {
  SegmentType type = SegmentType::kCruise;
  double duration = 10.0;     // [s]
  double target_speed = 0.0;  // kAccelerate: speed at the end [m/s]; kStop: 0
  double turn_angle = 0.0;  // kTurn: heading change, positive = right (clockwise from above) [rad]
  double bank = 0.0;        // kTurn: peak roll during the turn, back to 0 at its end [rad]
  double target_pitch = 0.0;  // kClimb: pitch at the end of the segment [rad]
};

// Optional vibration superimposed on the motion: angular (roll/pitch/yaw
// oscillation -> coning) and linear (N, E, D position oscillation -> sculling).
struct Vibration {
  Eigen::Vector3d angular_amplitude = Eigen::Vector3d::Zero();  // roll, pitch, yaw [rad]
  double angular_frequency_hz = 0.0;
  Eigen::Vector3d linear_amplitude = Eigen::Vector3d::Zero();  // N, E, D position [m]
  double linear_frequency_hz = 0.0;
  // > 0: the amplitudes above are those at this speed and scale with s(tau) / speed_ref
  // (a gait: no steps while standing); 0: constant amplitudes [m/s].
  double speed_ref = 0.0;
};

// Optional IMU mounting: the IMU body frame b (the frame of the truth attitude,
// of the IMU increments and of the lever arm) relative to the vehicle frame v
// (FRD, x along the path: the b of an unmounted scenario):
//   R_v_b(tau) = Rz(psi_sway(tau)) R_v_b0,  R_v_b0 = Rz(yaw) Ry(pitch) Rx(roll) of `rpy`,
//   psi_sway(tau) = A e(tau) sin(2 pi tau / T),  e = 1, or s(tau) / sway_speed_ref if that is > 0,
// so w_vb_b = R_v_b0^T [0, 0, psi_sway']: a handheld device swaying about the vertical.
struct ImuMounting {
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // ZYX angles of R_v_b0 [rad]
  double yaw_sway_amplitude = 0.0;                // A [rad]
  double yaw_sway_period = 0.0;                   // T [s] (> 0 when A > 0)
  double sway_speed_ref = 0.0;                    // [m/s], 0: A e = A always
};

struct GnssSimOptions {
  bool enabled = true;
  double rate_hz = 1.0;
  Eigen::Vector3d p_b_a_b =
      Eigen::Vector3d::Zero();  // lever arm, antenna rel. to IMU, IMU body axes b [m]
  Eigen::Vector3d pos_std_n = Eigen::Vector3d(0.02, 0.02, 0.05);  // [m]
  bool with_velocity = true;
  Eigen::Vector3d vel_std_n = Eigen::Vector3d(0.01, 0.01, 0.02);  // [m/s]
  std::vector<std::pair<double, double>> outages;  // [start, end) seconds after the scenario start
  double outlier_probability = 0.0;                // per epoch
  double outlier_magnitude = 0.0;                  // added horizontal position error [m]
};

struct Scenario {
  std::string name = "scenario";
  std::uint64_t seed = 1;
  Timestamp start = Timestamp::fromSeconds(0.0);     // time of the initial state (GPS s of week)
  Eigen::Vector3d p0_llh = Eigen::Vector3d::Zero();  // lat rad, lon rad, h m
  double initial_yaw = 0.0;                          // [rad]
  double initial_speed = 0.0;                        // [m/s], along the initial heading
  double imu_rate_hz = 200.0;
  std::vector<Segment> segments;
  std::optional<Vibration> vibration;
  // Absent: the IMU frame is the vehicle frame (bit-identical to a scenario without it).
  std::optional<ImuMounting> mounting;
  // Sensor errors; absent = noise-free, exact increments.
  std::optional<imu::ImuErrorModel> imu_errors;
  std::optional<imu::ImuGrade> imu_grade;  // the preset the errors came from, if any
  GnssSimOptions gnss;
};

}  // namespace tandem::sim
