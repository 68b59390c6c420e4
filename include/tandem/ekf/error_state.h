#pragma once
// The 21-element error state of the loosely coupled filter, true = estimate (+) dx
// (the convention of tandem/core/perturbation.h):
//   [0,3)   dr_n   position error, NED [m]
//   [3,6)   dv_n   velocity error, NED [m/s]
//   [6,9)   phi_n  attitude error, q_true = Exp(phi) q_est [rad]
//   [9,12)  dbg    gyro bias error [rad/s]
//   [12,15) dba    accelerometer bias error [m/s^2]
//   [15,18) dsg    gyro scale-factor error [-]
//   [18,21) dsa    accelerometer scale-factor error [-]
#include <Eigen/Core>

#include "tandem/core/nav_state.h"
#include "tandem/imu/imu_model.h"
#include "tandem/imu/sensor_errors.h"

namespace tandem::ekf {

inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kAtt = 6;
inline constexpr int kBg = 9;
inline constexpr int kBa = 12;
inline constexpr int kSg = 15;
inline constexpr int kSa = 18;
inline constexpr int kStateDim = 21;
inline constexpr int kNavDim = 9;     // position, velocity, attitude
inline constexpr int kSensorDim = 12;  // biases and scale factors

using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;

// IMU sensor errors and their compensation: the shared model of imu/sensor_errors.h.
using imu::SensorErrors;
using imu::compensate;

// The diagonal prior P0 of the filter (and of the smoother's first node): the initial state's std
// (NED position, velocity, attitude error phi) and the sensors' prior std (imu::initialSensorStd).
inline StateMatrix initialCovariance(const Eigen::Vector3d& pos_std_n, const Eigen::Vector3d& vel_std_n,
                                     const Eigen::Vector3d& att_std, const imu::ImuNoise& noise) {
  StateVector var;
  var << pos_std_n.cwiseAbs2(), vel_std_n.cwiseAbs2(), att_std.cwiseAbs2(), imu::initialSensorStd(noise).cwiseAbs2();
  return var.asDiagonal();
}

// The full nominal state the filter carries.
struct FilterState {
  NavState nav;
  SensorErrors sensors;
};

// Every number of the state is finite (the estimators' health guard).
bool isFinite(const FilterState& s);

// nominal (+) dx: position through the curvilinear map, attitude on the left.
FilterState applyCorrection(const FilterState& nominal, const StateVector& dx);
// a (-) b, the inverse of applyCorrection to first order (used by tests and RTS).
StateVector stateDifference(const FilterState& a, const FilterState& b);

}  // namespace tandem::ekf
