#pragma once
// The analytic truth motion of a scenario, as a function of the time tau since
// the scenario start [s]. Frames: n = local-level NED at the vehicle, v = vehicle
// FRD (x along the path), b = IMU body frame (= v without Scenario::mounting).
//
// Controls: speed s, heading psi, path pitch theta and roll phi. A segment of
// length T changes one of them over u = (tau - tau0) / T in [0, 1]:
//   x(u)  = x0 + dx (u - sin(2 pi u) / (2 pi)),   x' = dx / T (1 - cos(2 pi u))
// (raised-cosine rate: rates C^1, angles C^2), and a turn banks by
//   phi(u) = bank sin^2(pi u)   (back to 0 at its end; phi' continuous).
// Land vehicle: v_eb_n = s [cos(theta) cos(psi), cos(theta) sin(psi), -sin(theta)],
// R_n_b = Rz(psi) Ry(theta) Rx(phi) (Groves 2013, eq. 2.22), plus the optional
// vibration: A_i sin(2 pi f tau + phase_i) added to roll, pitch, yaw and to the
// N, E, D position (phases 0, pi/2, pi/4 so the angular one cones), its amplitudes
// optionally scaled by e = s / speed_ref (then also differentiated through e).
// With a mounting (scenario.h), R_n_b = R_n_v R_v_b(tau) and
//   w_nb^b = R_b_v w_nv^v + R_v_b0^T [0, 0, psi_sway'],
// the Euler-rate formula below giving w_nv^v.
//
// The sensed rates at a position use the project Earth model (geodesy):
//   w_nb^b = [phi' - psi' s_theta,
//             theta' c_phi + psi' s_phi c_theta,
//            -theta' s_phi + psi' c_phi c_theta]      (ZYX Euler-rate kinematics)
//   w_ib^b = w_nb^b + R_b_n (w_ie^n + w_en^n)
//   f_ib^b = R_b_n (dv_eb_n/dt - g^n + (2 w_ie^n + w_en^n) x v_eb_n)   (Groves 2013, Sect. 5.4)
//   d(lat, lon, h)/dt = [vN / (R_M + h), vE / ((R_N + h) cos lat), -vD]   (Groves eq. 2.111)
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "tandem/sim/scenario.h"

namespace tandem::sim {

// The position-independent part of the motion at one instant.
struct Motion {
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       // roll, pitch, yaw of the vehicle v [rad]
  Eigen::Vector3d rpy_rate = Eigen::Vector3d::Zero();  // their time derivatives [rad/s]
  // The IMU in the vehicle (scenario.h, ImuMounting); nullopt without a mounting (b = v).
  std::optional<Eigen::Quaterniond> q_v_b;
  // Of the IMU frame b: R_n_b = R_n_v R_v_b.
  Eigen::Matrix3d R_n_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_nb_b = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d v_eb_n = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d a_eb_n = Eigen::Vector3d::Zero();  // d(v_eb_n)/dt of the NED components [m/s^2]
};

// What an ideal IMU at the body origin senses.
struct SensorRates {
  Eigen::Vector3d w_ib_b = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d f_ib_b = Eigen::Vector3d::Zero();  // [m/s^2]
};

class Trajectory {
 public:
  // The scenario must be valid (validateScenario); asserted loosely.
  explicit Trajectory(const Scenario& scenario);

  double duration() const { return duration_; }  // sum of the segment durations [s]
  Motion motionAt(double tau) const;
  // q_n_b of a motion: quatFromEuler(rpy) (times q_v_b with a mounting).
  static Eigen::Quaterniond attitude(const Motion& motion);
  // Segment start times after 0 (the points where the controls' second
  // derivatives may jump), increasing.
  const std::vector<double>& boundaries() const { return boundaries_; }
  // True when the motion is constant over the whole segment containing tau
  // (a static vehicle without vibration or sway, or with speed-scaled ones only).
  bool isStationary(double tau) const;
  // Largest vibration (and mounting sway) frequency, 0 without either [Hz].
  double maxVibrationHz() const;

  static SensorRates sensorRates(const Motion& motion, const Eigen::Vector3d& p_llh);
  static Eigen::Vector3d llhRate(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_eb_n);

 private:
  struct Piece {
    double tau0 = 0.0;
    double length = 0.0;
    double speed0 = 0.0, d_speed = 0.0;
    double yaw0 = 0.0, d_yaw = 0.0;
    double pitch0 = 0.0, d_pitch = 0.0;
    double bank = 0.0;
    bool constant = false;
  };
  std::size_t pieceIndex(double tau) const;

  std::vector<Piece> pieces_;
  std::vector<double> boundaries_;
  double duration_ = 0.0;
  std::optional<Vibration> vibration_;
  std::optional<ImuMounting> mounting_;
  Eigen::Quaterniond q_v_b0_ = Eigen::Quaterniond::Identity();  // the mounting's constant part
};

}  // namespace tandem::sim
