#pragma once
// The IMU sensor-error model every estimator uses (the filter's error state and
// the smoother's preintegration share it):
//   w_meas = (I + diag(s_g)) w_true + b_g,   f_meas = (I + diag(s_a)) f_true + b_a
// inverted on increments per axis (compensate):
//   dtheta = (dtheta_meas - b_g dt) / (1 + s_g),   dv = (dv_meas - b_a dt) / (1 + s_a),
// so to first order a bias/scale error enters as dw = -(db_g + diag(w) ds_g).
#include <Eigen/Core>

#include "tandem/imu/imu_sample.h"

namespace tandem::imu {

struct SensorErrors {
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();    // [rad/s]
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   // [m/s^2]
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();   // [-]
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();  // [-]
};

// The same four as one 12-vector, the layout of the error state's sensor tail (ins/error_state.h),
// the smoother's sensor block (preint/sensor_model.h) and the sensor prior std (initialSensorStd):
//   [0,3) b_g   [3,6) b_a   [6,9) s_g   [9,12) s_a
inline constexpr int kGyroBias = 0;
inline constexpr int kAccelBias = 3;
inline constexpr int kGyroScale = 6;
inline constexpr int kAccelScale = 9;
inline constexpr int kSensorDim = 12;
using SensorVector = Eigen::Matrix<double, kSensorDim, 1>;

inline SensorVector toVector(const SensorErrors& s) {
  SensorVector v;
  v << s.gyro_bias, s.accel_bias, s.gyro_scale, s.accel_scale;
  return v;
}

template <typename Derived>
SensorErrors sensorErrorsFromVector(const Eigen::MatrixBase<Derived>& v) {
  static_assert(Derived::RowsAtCompileTime == kSensorDim && Derived::ColsAtCompileTime == 1);
  SensorErrors s;
  s.gyro_bias = v.template segment<3>(kGyroBias);
  s.accel_bias = v.template segment<3>(kAccelBias);
  s.gyro_scale = v.template segment<3>(kGyroScale);
  s.accel_scale = v.template segment<3>(kAccelScale);
  return s;
}

inline ImuSample compensate(const ImuSample& raw, const SensorErrors& s) {
  ImuSample out = raw;
  out.dtheta_b = (raw.dtheta_b - s.gyro_bias * raw.dt).cwiseQuotient(Eigen::Vector3d::Ones() + s.gyro_scale);
  out.dv_b = (raw.dv_b - s.accel_bias * raw.dt).cwiseQuotient(Eigen::Vector3d::Ones() + s.accel_scale);
  return out;
}

}  // namespace tandem::imu
