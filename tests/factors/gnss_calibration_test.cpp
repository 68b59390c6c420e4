// The calibration's GNSS factors (factors/gnss_calibration_factors.h) and their
// model (core/antenna_model.h): ceres::GradientChecker, the model's Jacobians
// against central differences through the attitude (+), the factors without a
// time offset against the uncalibrated ones, and the first-order time shift
// against the simulated truth.
#include <gtest/gtest.h>

#include "../preint/preint_support.h"
#include "factor_test_support.h"
#include "tandem/core/antenna_model.h"
#include "tandem/core/perturbation.h"
#include "tandem/factors/gnss_calibration_factors.h"
#include "tandem/factors/gnss_factors.h"
#include "tandem/factors/manifolds.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::factors {
namespace {

using testing::agileDrive;
using testing::checkGradients;
using testing::Node;
using testing::nodeFrom;
using testing::perturbed;
using testing::someSensors;

const NavStateManifold kNav;
const Eigen::Vector3d kLever(1.72, 0.30, -1.49);
const Eigen::Vector3d kRate(0.02, -0.05, 0.6);  // raw body rate at the epoch [rad/s]

TEST(GnssCalibrationFactors, GradientCheckerWithOffsetAndLever) {
  const sim::SimOutput& sim = agileDrive();
  const NavState x = perturbed(sim.truth[1800], 0.7);
  Node n = nodeFrom(x, someSensors());
  const Eigen::Vector3d p_gnss =
      geodesy::llhPlusNed(sim.truth[1800].p_llh, Eigen::Vector3d(0.5, 0.2, -0.1));
  for (const double tau : {0.05, 0.3, -0.28}) {
    double lever[3] = {kLever.x() + 0.4, kLever.y() - 0.3, kLever.z() + 0.2};
    double offset[1] = {tau};
    const GnssPositionCalibFactor pos(p_gnss, Eigen::Vector3d(0.02, 0.02, 0.05), kRate, 0.05);
    checkGradients(pos, {&kNav, nullptr, nullptr}, {n.nav, lever, offset}, 1e-6,
                   "GnssPositionCalibFactor tau " + std::to_string(tau));
    const GnssVelocityCalibFactor vel(Eigen::Vector3d(10.0, 15.0, -0.3),
                                      Eigen::Vector3d(0.01, 0.01, 0.02), kRate,
                                      Eigen::Vector3d::Constant(1e-6), kLever, x.q_n_b,
                                      Eigen::Vector3d(1.5, -2.0, 0.3), 0.05);
    checkGradients(vel, {&kNav, nullptr, nullptr, nullptr}, {n.nav, n.s.data(), lever, offset},
                   1e-6, "GnssVelocityCalibFactor tau " + std::to_string(tau));
  }
  const EuclideanPrior prior(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(1.0, 2.0, 0.5));
  double lever[3] = {0.4, 0.1, -0.7};
  checkGradients(prior, {nullptr}, {lever}, 1e-8, "EuclideanPrior");
}

// The model's Jacobians against central differences (attitude through attitudePlus, the (+) of
// the filter and the manifold).
TEST(AntennaModel, JacobiansMatchCentralDifferences) {
  const NavState x = perturbed(agileDrive().truth[1800], 0.3);
  const Eigen::Matrix3d C = x.q_n_b.toRotationMatrix();
  const Eigen::Vector3d v = x.v_eb_n;
  const double delta = 0.27;
  const antenna::PositionOffsetJacobians J =
      antenna::positionOffsetJacobians(C, v, kRate, kLever, delta);
  const double h = 1e-6;
  Eigen::Matrix3d J_phi, J_v, J_l, J_vel_l;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
    const Eigen::Matrix3d Cp = attitudePlus(x.q_n_b, e).toRotationMatrix();
    const Eigen::Matrix3d Cm = attitudePlus(x.q_n_b, Eigen::Vector3d(-e)).toRotationMatrix();
    J_phi.col(k) = (antenna::positionOffsetN(Cp, v, kRate, kLever, delta) -
                    antenna::positionOffsetN(Cm, v, kRate, kLever, delta)) / (2 * h);
    J_v.col(k) = (antenna::positionOffsetN(C, v + e, kRate, kLever, delta) -
                  antenna::positionOffsetN(C, v - e, kRate, kLever, delta)) / (2 * h);
    J_l.col(k) = (antenna::positionOffsetN(C, v, kRate, kLever + e, delta) -
                  antenna::positionOffsetN(C, v, kRate, kLever - e, delta)) / (2 * h);
  }
  const Eigen::Vector3d J_delta = (antenna::positionOffsetN(C, v, kRate, kLever, delta + h) -
                                   antenna::positionOffsetN(C, v, kRate, kLever, delta - h)) / (2 * h);
  EXPECT_LT((J_phi - J.J_phi).norm(), 1e-7 * J.J_phi.norm());
  EXPECT_LT((J_v - J.J_v).norm(), 1e-7);
  EXPECT_LT((J_l - J.J_l).norm(), 1e-7);
  EXPECT_LT((J_delta - J.J_delta).norm(), 1e-7 * J.J_delta.norm());

  const Eigen::Vector3d w_ie = geodesy::earthRateNed(x.p_llh.x());
  const Eigen::Vector3d a(1.5, -2.0, 0.3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
    J_vel_l.col(k) = (antenna::antennaVelocityN(C, v, kRate, w_ie, kLever + e, a, delta) -
                      antenna::antennaVelocityN(C, v, kRate, w_ie, kLever - e, a, delta)) / (2 * h);
  }
  EXPECT_LT((J_vel_l - antenna::antennaVelocityJacobianLever(C, kRate, w_ie)).norm(), 1e-7);
  const Eigen::Vector3d J_vel_delta =
      (antenna::antennaVelocityN(C, v, kRate, w_ie, kLever, a, delta + h) -
       antenna::antennaVelocityN(C, v, kRate, w_ie, kLever, a, delta - h)) / (2 * h);
  EXPECT_LT((J_vel_delta + a).norm(), 1e-7);
}

// With tau = tau0 the calibrated factors are the plain ones (residual and nav/sensor Jacobians).
TEST(GnssCalibrationFactors, WithoutOffsetEqualThePlainFactors) {
  const sim::SimOutput& sim = agileDrive();
  const NavState x = perturbed(sim.truth[1800], 0.5);
  Node n = nodeFrom(x, someSensors());
  const Eigen::Vector3d p_gnss = geodesy::llhPlusNed(x.p_llh, Eigen::Vector3d(1.0, -0.4, 0.2));
  double lever[3] = {kLever.x(), kLever.y(), kLever.z()};
  double offset[1] = {-0.125};
  const GnssPositionFactor plain_pos(p_gnss, Eigen::Vector3d(0.02, 0.02, 0.05), kLever);
  const GnssPositionCalibFactor cal_pos(p_gnss, Eigen::Vector3d(0.02, 0.02, 0.05), kRate, -0.125);
  Eigen::Vector3d e_plain, e_cal;
  Eigen::Matrix<double, 3, kNavAmbient, Eigen::RowMajor> J_plain, J_cal;
  {
    const double* p[1] = {n.nav};
    double* j[1] = {J_plain.data()};
    ASSERT_TRUE(plain_pos.Evaluate(p, e_plain.data(), j));
    const double* q[3] = {n.nav, lever, offset};
    double* k[3] = {J_cal.data(), nullptr, nullptr};
    ASSERT_TRUE(cal_pos.Evaluate(q, e_cal.data(), k));
  }
  EXPECT_LT((e_plain - e_cal).norm(), 1e-9 * e_plain.norm());
  EXPECT_LT((J_plain - J_cal).norm(), 1e-9 * J_plain.norm());

  const Eigen::Vector3d w_var = Eigen::Vector3d::Constant(1e-6);
  const GnssVelocityFactor plain_vel(Eigen::Vector3d(10.0, 15.0, -0.3), Eigen::Vector3d(0.01, 0.01, 0.02),
                                     kRate, w_var, kLever, x.q_n_b);
  const GnssVelocityCalibFactor cal_vel(Eigen::Vector3d(10.0, 15.0, -0.3), Eigen::Vector3d(0.01, 0.01, 0.02),
                                        kRate, w_var, kLever, x.q_n_b, Eigen::Vector3d(1, 2, 3), -0.125);
  Eigen::Matrix<double, 3, kSensorDim, Eigen::RowMajor> S_plain, S_cal;
  {
    const double* p[2] = {n.nav, n.s.data()};
    double* j[2] = {J_plain.data(), S_plain.data()};
    ASSERT_TRUE(plain_vel.Evaluate(p, e_plain.data(), j));
    const double* q[4] = {n.nav, n.s.data(), lever, offset};
    double* k[4] = {J_cal.data(), S_cal.data(), nullptr, nullptr};
    ASSERT_TRUE(cal_vel.Evaluate(q, e_cal.data(), k));
  }
  EXPECT_LT((e_plain - e_cal).norm(), 1e-9 * e_plain.norm());
  EXPECT_LT((J_plain - J_cal).norm(), 1e-9 * J_plain.norm());
  EXPECT_LT((S_plain - S_cal).norm(), 1e-9 * S_plain.norm());
}

// The first-order shift against the truth: the antenna of the simulated drive at t - delta (the
// true state there) against the model's prediction from the state at t. Position (with the lever
// arm): the neglected term is second order (a_a delta^2 / 2), so the error grows 4x when delta
// doubles. Velocity: without a lever arm the neglected term is second order too (jerk); with one,
// C (dw/dt x l) delta is first order (docs/smoother.md: why the batch re-shifts the IMU stamps).
struct ShiftErrors {
  double position = 0.0, velocity = 0.0;
};

ShiftErrors worstShiftErrors(int shift_samples, const Eigen::Vector3d& lever_v) {
  const sim::SimOutput& sim = agileDrive();
  const double delta = shift_samples / 200.0;
  ShiftErrors worst;
  for (std::size_t k = 1000; k + 1 < sim.truth.size(); k += 25) {
    const NavState& now = sim.truth[k];
    const NavState& then = sim.truth[k - shift_samples];
    const imu::ImuSample& s = sim.imu_true[k - 1];
    const Eigen::Vector3d w = s.dtheta_b / s.dt;
    const Eigen::Matrix3d C = now.q_n_b.toRotationMatrix();
    const Eigen::Vector3d w_ie = geodesy::earthRateNed(now.p_llh.x());
    const Eigen::Vector3d p_pred =
        geodesy::llhPlusNed(now.p_llh, antenna::positionOffsetN(C, now.v_eb_n, w, kLever, delta));
    const Eigen::Vector3d p_then = geodesy::llhPlusNed(then.p_llh, then.q_n_b * kLever);
    worst.position = std::max(worst.position, geodesy::nedFromLlhDelta(p_then, p_pred).norm());
    const Eigen::Vector3d a = antenna::accelerationN(
        C, s.dv_b / s.dt, geodesy::normalGravityNed(now.p_llh.x(), now.p_llh.z()), w_ie,
        geodesy::transportRateNed(now.p_llh, now.v_eb_n), now.v_eb_n);
    const Eigen::Vector3d v_pred = antenna::antennaVelocityN(C, now.v_eb_n, w, w_ie, lever_v, a, delta);
    const imu::ImuSample& s_then = sim.imu_true[k - shift_samples - 1];
    const Eigen::Vector3d v_then = antenna::antennaVelocityN(
        then.q_n_b.toRotationMatrix(), then.v_eb_n, s_then.dtheta_b / s_then.dt, w_ie, lever_v, a, 0.0);
    worst.velocity = std::max(worst.velocity, (v_pred - v_then).norm());
  }
  return worst;
}

TEST(AntennaModel, FirstOrderShiftAgainstTheTruth) {
  // The agile drive: 20 m/s through a 12-degree-banked 120-degree turn in 2.5 s (~17 m/s^2).
  const ShiftErrors e10 = worstShiftErrors(2, Eigen::Vector3d::Zero());
  const ShiftErrors e20 = worstShiftErrors(4, Eigen::Vector3d::Zero());
  const ShiftErrors l10 = worstShiftErrors(2, kLever);
  const ShiftErrors l20 = worstShiftErrors(4, kLever);
  std::printf("first-order shift, worst over the agile drive: delta 10 ms: position %.2e m, velocity %.2e m/s "
              "(lever arm: %.2e m/s); 20 ms: %.2e m, %.2e m/s (%.2e m/s)\n",
              e10.position, e10.velocity, l10.velocity, e20.position, e20.velocity, l20.velocity);
  EXPECT_LT(e10.position, 2e-3);
  EXPECT_NEAR(e20.position / e10.position, 4.0, 1.0);  // second order
  EXPECT_NEAR(e20.velocity / e10.velocity, 4.0, 1.0);  // second order without a lever arm
  EXPECT_NEAR(l20.velocity / l10.velocity, 2.0, 0.7);  // first order: the lever arm's dw/dt term
}

}  // namespace
}  // namespace tandem::factors
