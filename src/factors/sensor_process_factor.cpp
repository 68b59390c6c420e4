#include "tandem/factors/sensor_process_factor.h"

#include <algorithm>
#include <cmath>

namespace tandem::factors {

preint::SensorVector sensorStationaryStd(const imu::ImuNoise& noise) {
  preint::SensorVector s;
  s << noise.gyro_bias_std, noise.accel_bias_std, noise.gyro_scale_std, noise.accel_scale_std;
  return s;
}

SensorProcessFactor::SensorProcessFactor(double dt, const imu::ImuNoise& noise, const preint::SensorVector& mean) {
  decay_ = std::exp(-dt / noise.corr_time);
  offset_ = (1.0 - decay_) * mean;
  const double gm =
      std::sqrt(std::max(-std::expm1(-2.0 * dt / noise.corr_time), 0.0));  // 1 - e^{-2T/tau}
  const preint::SensorVector sigma = sensorStationaryStd(noise);
  for (int k = 0; k < kSensorDim; ++k) weights_[k] = 1.0 / std::max(sigma[k] * gm, kMinStd);
}

bool SensorProcessFactor::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  const Eigen::Map<const preint::SensorVector> s_i(parameters[0]), s_j(parameters[1]);
  Eigen::Map<preint::SensorVector>{residuals} = weights_.cwiseProduct(s_j - decay_ * s_i - offset_);
  if (jacobians == nullptr) return true;
  using Block = Eigen::Matrix<double, kSensorDim, kSensorDim, Eigen::RowMajor>;
  if (jacobians[0] != nullptr) Eigen::Map<Block>{jacobians[0]} = (-decay_ * weights_).asDiagonal();
  if (jacobians[1] != nullptr) Eigen::Map<Block>{jacobians[1]} = weights_.asDiagonal();
  return true;
}

}  // namespace tandem::factors
