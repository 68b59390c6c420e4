#pragma once
// The state every estimator carries and its 21-element error state, shared by the
// filter (ekf), the preintegration (preint), the factors and the smoothers:
// true = estimate (+) dx, the convention of tandem/core/perturbation.h:
//   [0,3)   dr_n   position error, NED [m]
//   [3,6)   dv_n   velocity error, NED [m/s]
//   [6,9)   phi_n  attitude error, q_true = Exp(phi) q_est [rad]
//   [9,12)  dbg    gyro bias error [rad/s]
//   [12,15) dba    accelerometer bias error [m/s^2]
//   [15,18) dsg    gyro scale-factor error [-]
//   [18,21) dsa    accelerometer scale-factor error [-]
// The sensor tail is imu::SensorVector's layout (imu/sensor_errors.h); the
// navigation head is the smoother's nav tangent (factors/nav_block.h).
#include <Eigen/Core>

#include "tandem/core/nav_state.h"
#include "tandem/imu/imu_model.h"
#include "tandem/imu/sensor_errors.h"

namespace tandem::ins {

inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kAtt = 6;
inline constexpr int kNavDim = 9;                   // position, velocity, attitude
inline constexpr int kSensorDim = imu::kSensorDim;  // biases and scale factors
inline constexpr int kBg = kNavDim + imu::kGyroBias;
inline constexpr int kBa = kNavDim + imu::kAccelBias;
inline constexpr int kSg = kNavDim + imu::kGyroScale;
inline constexpr int kSa = kNavDim + imu::kAccelScale;
inline constexpr int kStateDim = kNavDim + kSensorDim;
static_assert(kStateDim == 21 && kBg == 9 && kBa == 12 && kSg == 15 && kSa == 18);

using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;

// The diagonal prior P0 of the filter and of the smoother's first node: the initial state's std
// (NED position, velocity, attitude error phi) and the sensors' prior std (imu::initialSensorStd).
inline StateMatrix initialCovariance(const Eigen::Vector3d& pos_std_n, const Eigen::Vector3d& vel_std_n,
                                     const Eigen::Vector3d& att_std, const imu::ImuNoise& noise) {
  StateVector var;
  var << pos_std_n.cwiseAbs2(), vel_std_n.cwiseAbs2(), att_std.cwiseAbs2(), imu::initialSensorStd(noise).cwiseAbs2();
  return var.asDiagonal();
}

// The full nominal state: navigation and the IMU's sensor errors.
struct FullState {
  NavState nav;
  imu::SensorErrors sensors;
};

// Every number of the state is finite (the estimators' health guard).
bool isFinite(const FullState& s);

// nominal (+) dx: position through the curvilinear map, attitude on the left.
FullState applyCorrection(const FullState& nominal, const StateVector& dx);
// a (-) b, the inverse of applyCorrection to first order (used by tests and RTS).
StateVector stateDifference(const FullState& a, const FullState& b);

}  // namespace tandem::ins
