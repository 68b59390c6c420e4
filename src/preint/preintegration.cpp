#include "tandem/preint/preintegration.h"

#include <cmath>
#include <cstdlib>

#include "tandem/core/assert.h"
#include "tandem/core/rotation.h"

namespace tandem::preint {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Jr(phi) by its series below 0.01 rad (error < 5e-8), the closed form above.
Mat3 rightJacobianStep(const Vec3& phi) {
  if (phi.squaredNorm() > 1e-4) return rightJacobianSO3(phi);
  const Mat3 P = skew(phi);
  return Mat3::Identity() - 0.5 * P + P * P / 6.0;
}

}  // namespace

Preintegration::Preintegration(Timestamp t_start, const SensorVector& sensors,
                               const imu::ImuNoise& noise, const imu::ImuSample* previous)
    : t_start_(t_start), t_end_(t_start), sensors_(sensors), noise_(noise) {
  if (previous != nullptr) {
    has_previous_ = true;
    previous_raw_ = *previous;
  }
  resetSums();
}

void Preintegration::resetSums() {
  duration_ = 0.0;
  has_prev_step_ = false;
  if (has_previous_) {
    const imu::ImuSample c = compensate(previous_raw_, sensors_);
    prev_dtheta_ = c.dtheta_b;
    prev_dv_ = c.dv_b;
    has_prev_step_ = true;
  }
  delta_q_.setIdentity();
  delta_v_.setZero();
  delta_p_.setZero();
  delta_v_tau_.setZero();
  delta_p_tau_.setZero();
  delta_p_int_.setZero();
  covariance_.setZero();
  jacobian_.setZero();
}

void Preintegration::integrate(const imu::ImuSample& raw) {
  TANDEM_ASSERT(raw.dt > 0.0, "Preintegration::integrate: dt must be positive");
  TANDEM_ASSERT(
      std::llabs(raw.t.ns() - t_end_.plusSeconds(raw.dt).ns()) < 1000,
      "Preintegration::integrate: sample does not start at the end of the preintegration");
  if (!released_) samples_.push_back(raw);
  ++count_;
  step(raw);
  t_end_ = raw.t;
}

void Preintegration::reintegrate(const SensorVector& sensors) {
  TANDEM_ASSERT(!released_, "Preintegration::reintegrate: the samples were released");
  reintegrate(sensors, samples_);
}

void Preintegration::reintegrate(const SensorVector& sensors, const std::vector<imu::ImuSample>& samples) {
  TANDEM_ASSERT(samples.size() == count_ && (samples.empty() || samples.back().t == t_end_),
                "Preintegration::reintegrate: not the samples integrated");
  sensors_ = sensors;
  resetSums();
  for (const imu::ImuSample& s : samples) step(s);
}

void Preintegration::releaseSamples() {
  released_ = true;
  std::vector<imu::ImuSample>().swap(samples_);
}

bool Preintegration::needsReintegration(const SensorVector& sensors,
                                        const ReintegrationThresholds& limits) const {
  const SensorVector d = (sensors - sensors_).cwiseAbs();
  const double widen = limits.reference_duration_s > duration_ && duration_ > 0.0
                           ? limits.reference_duration_s / duration_
                           : 1.0;
  return d.segment<3>(kGyroBias).maxCoeff() > widen * limits.gyro_bias ||
         d.segment<3>(kAccelBias).maxCoeff() > widen * limits.accel_bias ||
         d.segment<3>(kGyroScale).maxCoeff() > widen * limits.gyro_scale ||
         d.segment<3>(kAccelScale).maxCoeff() > widen * limits.accel_scale;
}

void Preintegration::step(const imu::ImuSample& raw) {
  const imu::ImuSample c = compensate(raw, sensors_);
  const double dt = c.dt;
  const Vec3& dtheta = c.dtheta_b;
  const Vec3& dv = c.dv_b;

  // Coning and sculling exactly as in ins::Strapdown.
  Vec3 phi = dtheta;
  Vec3 dv_f = dv + 0.5 * dtheta.cross(dv);
  if (has_prev_step_) {
    phi += prev_dtheta_.cross(dtheta) / 12.0;
    dv_f += (prev_dtheta_.cross(dv) + prev_dv_.cross(dtheta)) / 12.0;
  }
  const Mat3 dR = delta_q_.toRotationMatrix();
  const Vec3 dv_n = dR * dv_f;  // this step's velocity increment in bi

  // Error-state transition (order p, v, phi) and noise input, see the header.
  const Mat3 A_vr = -dR * skew(dv_f);
  const Mat3 A_pr = 0.5 * dt * A_vr;
  const Eigen::Quaterniond q_step = quatExp(phi);
  const Mat3 A_rr = q_step.toRotationMatrix().transpose();
  const Mat3 B_r_theta = rightJacobianStep(phi);
  const Mat3 B_v_theta = -0.5 * dR * skew(dv);
  const Mat3 B_v_v = dR * (Mat3::Identity() + 0.5 * skew(dtheta));

  // Covariance: Sigma <- A Sigma A^T + B Q B^T, by block rows then block columns.
  PreintCovariance& S = covariance_;
  S.middleRows<3>(kP) += dt * S.middleRows<3>(kV) + A_pr * S.middleRows<3>(kR);
  S.middleRows<3>(kV) += A_vr * S.middleRows<3>(kR);
  S.middleRows<3>(kR) = (A_rr * S.middleRows<3>(kR)).eval();
  S.middleCols<3>(kP) += dt * S.middleCols<3>(kV) + S.middleCols<3>(kR) * A_pr.transpose();
  S.middleCols<3>(kV) += S.middleCols<3>(kR) * A_vr.transpose();
  S.middleCols<3>(kR) = (S.middleCols<3>(kR) * A_rr.transpose()).eval();
  const Vec3 q_theta = noise_.arw.cwiseAbs2() * dt;
  const Vec3 q_v = noise_.vrw.cwiseAbs2() * dt;
  const Mat3 N_rr = B_r_theta * q_theta.asDiagonal() * B_r_theta.transpose();
  const Mat3 N_vr = B_v_theta * q_theta.asDiagonal() * B_r_theta.transpose();
  const Mat3 N_vv = B_v_theta * q_theta.asDiagonal() * B_v_theta.transpose() +
                    B_v_v * q_v.asDiagonal() * B_v_v.transpose();
  S.block<3, 3>(kR, kR) += N_rr;
  S.block<3, 3>(kV, kR) += N_vr;
  S.block<3, 3>(kR, kV) += N_vr.transpose();
  S.block<3, 3>(kV, kV) += N_vv;
  S.block<3, 3>(kP, kR) += 0.5 * dt * N_vr;
  S.block<3, 3>(kR, kP) += 0.5 * dt * N_vr.transpose();
  S.block<3, 3>(kP, kV) += 0.5 * dt * N_vv;
  S.block<3, 3>(kV, kP) += 0.5 * dt * N_vv;
  S.block<3, 3>(kP, kP) += 0.25 * dt * dt * N_vv;

  // Sensor Jacobian: J <- A J + B G, G the increments' sensitivity to the sensor errors.
  SensorJacobian& J = jacobian_;
  J.middleRows<3>(kP) += dt * J.middleRows<3>(kV) + A_pr * J.middleRows<3>(kR);
  J.middleRows<3>(kV) += A_vr * J.middleRows<3>(kR);
  J.middleRows<3>(kR) = (A_rr * J.middleRows<3>(kR)).eval();
  const Vec3 inv_g = (Vec3::Ones() + sensors_.segment<3>(kGyroScale)).cwiseInverse();
  const Vec3 inv_a = (Vec3::Ones() + sensors_.segment<3>(kAccelScale)).cwiseInverse();
  // G's blocks are diagonal: B G is B with its columns scaled (the same numbers as the dense product).
  const Vec3 g_bg = -(dt * inv_g), g_sg = -(dtheta.cwiseProduct(inv_g));
  const Vec3 g_ba = -(dt * inv_a), g_sa = -(dv.cwiseProduct(inv_a));
  const Mat3 v_bg = B_v_theta * g_bg.asDiagonal(), v_sg = B_v_theta * g_sg.asDiagonal(),
             v_ba = B_v_v * g_ba.asDiagonal(), v_sa = B_v_v * g_sa.asDiagonal();
  J.block<3, 3>(kR, kGyroBias) += B_r_theta * g_bg.asDiagonal();
  J.block<3, 3>(kR, kGyroScale) += B_r_theta * g_sg.asDiagonal();
  J.block<3, 3>(kV, kGyroBias) += v_bg;
  J.block<3, 3>(kV, kGyroScale) += v_sg;
  J.block<3, 3>(kV, kAccelBias) += v_ba;
  J.block<3, 3>(kV, kAccelScale) += v_sa;
  J.block<3, 3>(kP, kGyroBias) += 0.5 * dt * v_bg;
  J.block<3, 3>(kP, kGyroScale) += 0.5 * dt * v_sg;
  J.block<3, 3>(kP, kAccelBias) += 0.5 * dt * v_ba;
  J.block<3, 3>(kP, kAccelScale) += 0.5 * dt * v_sa;

  // The sums (trapezoid in time for the position-like ones).
  const double tau_mid = duration_ + 0.5 * dt;
  const Eigen::Vector3d delta_p_old = delta_p_;
  delta_p_ += delta_v_ * dt + 0.5 * dv_n * dt;
  delta_p_int_ += 0.5 * (delta_p_old + delta_p_) * dt;
  delta_p_tau_ += delta_v_tau_ * dt + 0.5 * tau_mid * dv_n * dt;
  delta_v_ += dv_n;
  delta_v_tau_ += tau_mid * dv_n;
  delta_q_ = (delta_q_ * q_step).normalized();
  duration_ += dt;

  prev_dtheta_ = dtheta;
  prev_dv_ = dv;
  has_prev_step_ = true;
}

}  // namespace tandem::preint
