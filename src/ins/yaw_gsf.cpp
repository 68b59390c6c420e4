#include "tandem/ins/yaw_gsf.h"

#include <algorithm>
#include <cmath>

#include "tandem/core/antenna_model.h"
#include "tandem/core/rotation.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::ins {
namespace {

constexpr double kPi = 3.14159265358979323846;
// updateNonHolonomic: the speed above which reversing is unlikely [m/s], and its log-likelihood per update.
constexpr double kMinForwardSpeed = 5.0;
constexpr double kReversingLogPenalty = -0.5;

double yawOf(const Eigen::Quaterniond& q) { return eulerFromQuat(q).z(); }

}  // namespace

// A model's state correction dx = [dv_N, dv_E, dyaw (on the left), db].
void YawGsf::applyCorrection(Model& m, const Eigen::Vector4d& dx) {
  m.v_ne += dx.head<2>();
  m.q_n_b = (quatExp(Eigen::Vector3d(0.0, 0.0, dx[2])) * m.q_n_b).normalized();
  m.yaw_bias += dx[3];
}

YawGsf::YawGsf(const YawGsfOptions& options, const Eigen::Quaterniond& q_level, const Eigen::Vector2d& v_ne0)
    : options_(options), g_n_(geodesy::normalGravityNed(options.lat, 0.0)), q_start_(q_level), q_carried_(q_level) {
  const int n = std::max(options_.models, 2);
  const double spacing = 2.0 * kPi / n;
  models_.resize(static_cast<std::size_t>(n));
  weights_.assign(models_.size(), 1.0 / n);
  for (int k = 0; k < n; ++k) {
    Model& m = models_[static_cast<std::size_t>(k)];
    const double yaw = -kPi + (k + 0.5) * spacing;
    m.q_n_b = (quatExp(Eigen::Vector3d(0.0, 0.0, yaw)) * q_level).normalized();
    m.v_ne = v_ne0;
    m.P.setZero();
    m.P(0, 0) = m.P(1, 1) = 0.5 * 0.5;
    m.P(2, 2) = 0.25 * spacing * spacing;
    m.P(3, 3) = options_.yaw_bias_std * options_.yaw_bias_std;
  }
}

void YawGsf::predict(const imu::ImuSample& s) {
  if (!(s.dt > 0.0)) return;
  const double dt = s.dt;
  elapsed_ += dt;
  const double tilt_gain = elapsed_ < options_.settle_s ? options_.settle_tilt_gain : options_.tilt_gain;
  const Eigen::Vector3d dtheta = s.dtheta_b - options_.gyro_bias * dt;
  // Low-passed rate (time constant 0.05 s) for the lever-arm velocity.
  const double alpha = std::min(1.0, dt / 0.05);
  w_ib_b_ += alpha * (dtheta / dt - w_ib_b_);
  const Eigen::Quaterniond q_earth = quatExp(Eigen::Vector3d(-geodesy::earthRateNed(options_.lat) * dt));
  const Eigen::Quaterniond q_body = quatExp(dtheta);
  const Eigen::Vector3d f_pred = a_n_ - g_n_;
  const Eigen::Vector3d f_pred_unit = f_pred.normalized();
  const Eigen::Matrix4d Q =
      Eigen::Vector4d(options_.accel_psd * dt, options_.accel_psd * dt, options_.yaw_psd * dt, options_.yaw_bias_psd * dt)
          .asDiagonal();
  q_carried_ = (q_earth * q_carried_ * q_body).normalized();
  const double tilt_integral_gain = 0.25 * options_.tilt_gain * options_.tilt_gain;
  for (Model& m : models_) {
    const Eigen::Vector3d dv_n = m.q_n_b * s.dv_b;
    // Covariance first (F at the prior yaw), then the state.
    Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
    F(0, 2) = -dv_n.y();
    F(1, 2) = dv_n.x();
    F(2, 3) = -dt;
    m.P = F * m.P * F.transpose() + Q;
    m.v_ne += dv_n.head<2>();
    // Tilt correction: rotate the measured specific force (nav axes) towards the
    // one the GNSS acceleration predicts, about a horizontal axis only.
    Eigen::Vector3d tilt_error = Eigen::Vector3d::Zero();
    const double f_norm = dv_n.norm() / dt;
    if (f_norm > 1e-6) {
      tilt_error = (dv_n / (f_norm * dt)).cross(f_pred_unit);
      tilt_error.z() = 0.0;
    }
    m.tilt_rate_bias -= tilt_integral_gain * (m.q_n_b.conjugate() * tilt_error) * dt;
    Eigen::Vector3d correction = tilt_error * (tilt_gain * dt);
    correction.z() = -m.yaw_bias * dt;  // the estimated vertical rate bias
    const Eigen::Quaterniond q_body_k = quatExp(Eigen::Vector3d(dtheta - m.tilt_rate_bias * dt));
    m.q_n_b = (quatExp(correction) * q_earth * m.q_n_b * q_body_k).normalized();
  }
}

void YawGsf::update(const Eigen::Vector2d& v_ne, double vel_std) {
  const double sigma = std::max(vel_std, options_.min_vel_std);
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma * sigma;
  const Eigen::Vector3d w_ie_n = geodesy::earthRateNed(options_.lat);
  double max_log = -1e300;
  for (Model& m : models_) {
    // The antenna's horizontal velocity (with the Earth-rate term, as the filter's measurement).
    const Eigen::Vector2d h = antenna::antennaVelocityN(m.q_n_b.toRotationMatrix(),
                                                        Eigen::Vector3d(m.v_ne.x(), m.v_ne.y(), 0.0),
                                                        w_ib_b_, w_ie_n, options_.p_b_a_b)
                                  .head<2>();
    const Eigen::Vector2d y = v_ne - h;
    const Eigen::Matrix2d S = m.P.topLeftCorner<2, 2>() + R;
    const Eigen::Matrix2d S_inv = S.inverse();
    const Eigen::Matrix<double, 4, 2> K = m.P.leftCols<2>() * S_inv;
    const Eigen::Vector4d dx = K * y;
    applyCorrection(m, dx);
    Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
    IKH.leftCols<2>() -= K;
    m.P = IKH * m.P * IKH.transpose() + K * R * K.transpose();  // Joseph form
    if (elapsed_ >= options_.settle_s) m.log_weight += -0.5 * y.dot(S_inv * y) - 0.5 * std::log(S.determinant());
    max_log = std::max(max_log, m.log_weight);
  }
  normalizeWeights(max_log);
  ++updates_;
}

void YawGsf::normalizeWeights(double max_log) {
  // Normalize in the log domain; a floor keeps every model alive (a weight of
  // 1e-12 adds at most 1e-12 pi^2 rad^2 to the composite variance).
  double sum = 0.0;
  for (Model& m : models_) {
    m.log_weight = std::max(m.log_weight - max_log, -27.6);
    sum += std::exp(m.log_weight);
  }
  const double log_sum = std::log(sum);
  for (std::size_t k = 0; k < models_.size(); ++k) {
    models_[k].log_weight -= log_sum;
    weights_[k] = std::exp(models_[k].log_weight);
  }
}

void YawGsf::updateNonHolonomic(double lateral_std, const Eigen::Matrix3d& R_v_b) {
  const double R = lateral_std * lateral_std;
  double max_log = -1e300;
  for (Model& m : models_) {
    const Eigen::Vector3d v_n(m.v_ne.x(), m.v_ne.y(), 0.0);
    const Eigen::RowVector3d row = R_v_b.row(1) * m.q_n_b.toRotationMatrix().transpose();  // e_y^T R_v_b C_b_n
    Eigen::Vector4d H = Eigen::Vector4d::Zero();
    H.head<2>() = row.head<2>().transpose();
    H[2] = -row.dot(Eigen::Vector3d::UnitZ().cross(v_n));
    const double y = -row.dot(v_n);
    const double S = H.dot(m.P * H) + R;
    const Eigen::Vector4d K = m.P * H / S;
    const Eigen::Vector4d dx = K * y;
    applyCorrection(m, dx);
    const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H.transpose();
    m.P = IKH * m.P * IKH.transpose() + R * K * K.transpose();  // Joseph form
    if (elapsed_ >= options_.settle_s) {
      m.log_weight += -0.5 * y * y / S - 0.5 * std::log(S);
      // A land vehicle drives forward: above kMinForwardSpeed a hypothesis that has it reversing
      // (vehicle-frame forward velocity < 0) is unlikely. The lateral constraint alone cannot tell
      // a heading from its opposite, and the accelerations that can are small on a highway (and
      // look alike to the two under an accelerometer bias).
      const double forward = R_v_b.row(0).dot(m.q_n_b.conjugate() * Eigen::Vector3d(m.v_ne.x(), m.v_ne.y(), 0.0));
      if (forward < 0.0 && m.v_ne.norm() > kMinForwardSpeed) m.log_weight += kReversingLogPenalty;
    }
    max_log = std::max(max_log, m.log_weight);
  }
  normalizeWeights(max_log);
}

double YawGsf::yawChangeSinceStart() const { return wrapPi(yawOf(q_carried_) - yawOf(q_start_)); }

double YawGsf::yawRateBias() const {
  return models_[static_cast<std::size_t>(std::max_element(weights_.begin(), weights_.end()) - weights_.begin())].yaw_bias;
}

double YawGsf::yawRateBiasStd() const {
  const auto best = std::max_element(weights_.begin(), weights_.end()) - weights_.begin();
  return std::sqrt(models_[static_cast<std::size_t>(best)].P(3, 3));
}

double YawGsf::yaw() const {
  double s = 0.0, c = 0.0;
  for (std::size_t k = 0; k < models_.size(); ++k) {
    const double yaw = yawOf(models_[k].q_n_b);
    s += weights_[k] * std::sin(yaw);
    c += weights_[k] * std::cos(yaw);
  }
  return std::atan2(s, c);
}

double YawGsf::yawVariance() const {
  const double mean = yaw();
  double var = 0.0;
  for (std::size_t k = 0; k < models_.size(); ++k) {
    const double d = wrapPi(yawOf(models_[k].q_n_b) - mean);
    var += weights_[k] * (models_[k].P(2, 2) + d * d);
  }
  return var;
}

Eigen::Quaterniond YawGsf::attitude() const {
  const auto best = std::max_element(weights_.begin(), weights_.end()) - weights_.begin();
  const Eigen::Quaterniond& q = models_[static_cast<std::size_t>(best)].q_n_b;
  const double d = wrapPi(yaw() - yawOf(q));
  return (quatExp(Eigen::Vector3d(0.0, 0.0, d)) * q).normalized();
}

}  // namespace tandem::ins
