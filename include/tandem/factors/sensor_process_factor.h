#pragma once
// The sensor errors' first-order Gauss-Markov process between nodes i and j,
// the filter's process model (ekf/process_model.h) integrated exactly over the
// interval T:
//   s_j - m = e^{-T/tau} (s_i - m) + w,   w ~ N(0, diag(sigma^2) (1 - e^{-2T/tau}))
//   e       = Q^{-1/2} (s_j - e^{-T/tau} s_i - (1 - e^{-T/tau}) m)
// with m the process mean: the prior (initial) sensor errors, as the filter's (ekf.cpp).
// with sigma the stationary std of each component (imu::ImuNoise) and tau its
// correlation time. The filter's per-step product of Phi and sum of Q over the
// same interval give exactly this mean and variance.
// A component whose sigma is zero is held by a weight of 1 / kMinStd.
#include <ceres/sized_cost_function.h>

#include "tandem/factors/nav_block.h"
#include "tandem/imu/imu_model.h"

namespace tandem::factors {

// The stationary std of the 12 sensor components in the sensor-block order.
preint::SensorVector sensorStationaryStd(const imu::ImuNoise& noise);

class SensorProcessFactor final
    : public ceres::SizedCostFunction<kSensorDim, kSensorDim, kSensorDim> {
 public:
  static constexpr double kMinStd = 1e-9;

  SensorProcessFactor(double dt, const imu::ImuNoise& noise,
                      const preint::SensorVector& mean = preint::SensorVector::Zero());
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  double decay() const { return decay_; }
  const preint::SensorVector& weights() const { return weights_; }

 private:
  double decay_;
  preint::SensorVector weights_;  // 1 / std of the driving noise over the interval
  preint::SensorVector offset_;   // (1 - decay) * mean
};

}  // namespace tandem::factors
