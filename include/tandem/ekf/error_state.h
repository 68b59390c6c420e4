#pragma once
// The filter's names for the shared state and error state of tandem/ins/error_state.h
// (the layout, (+)/(-), P0), and for the shared IMU sensor model of imu/sensor_errors.h.
#include "tandem/ins/error_state.h"

namespace tandem::ekf {

using ins::kAtt;
using ins::kBa;
using ins::kBg;
using ins::kNavDim;
using ins::kPos;
using ins::kSa;
using ins::kSensorDim;
using ins::kSg;
using ins::kStateDim;
using ins::kVel;

using ins::StateMatrix;
using ins::StateVector;

using ins::applyCorrection;
using ins::FullState;
using ins::initialCovariance;
using ins::isFinite;
using ins::stateDifference;

using imu::compensate;
using imu::SensorErrors;

}  // namespace tandem::ekf
