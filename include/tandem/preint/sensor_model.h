#pragma once
// The IMU sensor errors a preintegration is linearized about, as one vector: imu::SensorVector,
// the layout of the shared error state's tail (ins/error_state.h, kBg..kSa):
//   [0,3) b_g gyro bias [rad/s]      [3,6)  b_a accelerometer bias [m/s^2]
//   [6,9) s_g gyro scale factor [-]  [9,12) s_a accelerometer scale factor [-]
// Sensor model (the filter's): w_meas = (I + diag(s_g)) w + b_g, f likewise,
// inverted on increments per axis:
//   dtheta = (dtheta_meas - b_g dt) / (1 + s_g),   dv = (dv_meas - b_a dt) / (1 + s_a)
// which is imu::compensate of imu/sensor_errors.h, the model the filter uses
// (tested equal in tests/preint), on the vector layout the Jacobians need.
#include <Eigen/Core>

#include "tandem/imu/imu_sample.h"
#include "tandem/imu/sensor_errors.h"

namespace tandem::preint {

using imu::kAccelBias;
using imu::kAccelScale;
using imu::kGyroBias;
using imu::kGyroScale;
using imu::kSensorDim;
using imu::SensorVector;

// The shared model of imu/sensor_errors.h, on the vector layout above.
inline imu::ImuSample compensate(const imu::ImuSample& raw, const SensorVector& s) {
  return imu::compensate(raw, imu::sensorErrorsFromVector(s));
}

// A raw body rate through the same model, w = (w_raw - b_g) / (1 + s_g), with inv_scale = 1 / (1 + s_g):
// dw/db_g = -diag(inv_scale), dw/ds_g = -diag(w * inv_scale) (for the lever-arm factors).
struct CompensatedRate {
  Eigen::Vector3d w;
  Eigen::Vector3d inv_scale;
};
inline CompensatedRate compensateRate(const Eigen::Vector3d& w_raw, const SensorVector& s) {
  CompensatedRate r;
  r.inv_scale = (Eigen::Vector3d::Ones() + s.segment<3>(kGyroScale)).cwiseInverse();
  r.w = (w_raw - s.segment<3>(kGyroBias)).cwiseProduct(r.inv_scale);
  return r;
}

}  // namespace tandem::preint
