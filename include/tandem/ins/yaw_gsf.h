#pragma once
// Gaussian-sum yaw estimator: heading from the data alone, with no assumption
// on how the IMU points relative to the direction of travel.
//
// A bank of N small EKFs, one per yaw hypothesis spread over the circle
// (model k starts at yaw -pi + (k + 1/2) 2 pi / N with std pi / N). Each model
// carries its own attitude q_n_b (gyro-propagated, with a slow proportional-integral
// tilt correction towards the GNSS-derived specific force, Mahony et al. 2008, critically
// damped: k_i = k_p^2 / 4, so a horizontal gyro bias is learnt) and a 4-state EKF x = [v_N, v_E, yaw, b]
// with b the bias of the rate about the vertical (an uncalibrated gyro's turn-on bias):
//   predict (per IMU sample):  v_NE += (C_n_b dv_b)_NE, yaw -= b dt,
//                              F = [1 0 -dv_E 0; 0 1 dv_N 0; 0 0 1 -dt; 0 0 0 1],
//                              Q = diag(q_v, q_v, q_yaw, q_b) dt
//   update (per GNSS epoch):   z = v_NE at the antenna, H = [I_2 0],
//                              h = v_NE + (C_n_b (w_ib_b x l_b))_NE.
// Each model's weight is multiplied by its innovation likelihood N(y; 0, S);
// the composite yaw is the weighted circular mean and its variance
// sum_k w_k (P_yaw,k + (yaw_k - yaw)^2) (Alspach & Sorenson 1972, the Gaussian
// sum filter; the bank-of-yaw-EKFs layout follows the EKF-GSF yaw estimator of
// PX4/ArduPilot, P. Riseborough 2020). Cost: N x (quaternion update + 3x3
// covariance) per IMU sample, N x (2x2 inverse) per GNSS epoch; docs/ekf.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "tandem/imu/imu_sample.h"

namespace tandem::ins {

struct YawGsfOptions {
  int models = 8;
  double tilt_gain = 0.1;          // [1/s] tilt correction towards the GNSS-derived specific force
  double accel_psd = 0.05;         // [m^2/s^3] each model's velocity process noise (tilt, vibration)
  double yaw_psd = 1e-5;           // [rad^2/s] each model's yaw random walk (rate noise)
  double yaw_bias_std = 0.01;      // [rad/s] prior std of the vertical rate bias
  double yaw_bias_psd = 1e-8;      // [rad^2/s^3] its random walk
  double min_vel_std = 0.1;        // [m/s] floor on the GNSS velocity std
  // A start in motion has its tilt from a mean specific force that holds the acceleration:
  // for settle_s the tilt gain is settle_tilt_gain and the weights are not updated (the
  // velocity states are), so no hypothesis is judged on a tilt error. 0 after a static levelling.
  double settle_s = 5.0;           // [s]
  double settle_tilt_gain = 1.0;   // [1/s]
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  // [rad/s] removed from every increment
  Eigen::Vector3d p_b_a_b = Eigen::Vector3d::Zero();    // lever arm, antenna rel. to IMU, body [m]
  double lat = 0.0;                // [rad] for the Earth rate
};

class YawGsf {
 public:
  // q_level: the start attitude with yaw 0 (levelled); v_ne0: the start horizontal velocity.
  YawGsf(const YawGsfOptions& options, const Eigen::Quaterniond& q_level, const Eigen::Vector2d& v_ne0);

  // One IMU increment (body axes, not yet bias-compensated).
  void predict(const imu::ImuSample& sample);
  // Navigation-frame acceleration of the vehicle used by the tilt correction
  // until the next call (from differenced GNSS velocities; zero = none known).
  void setAcceleration(const Eigen::Vector3d& a_n) { a_n_ = a_n; }
  // GNSS horizontal velocity at the antenna with its 1-sigma [m/s].
  void update(const Eigen::Vector2d& v_ne, double vel_std);
  // A land vehicle's non-holonomic constraint: no lateral velocity in the vehicle frame R_v_b
  // (the IMU's known mounting), lateral_std [m/s]. Per model, z = 0 - e_y^T R_v_b C_b_n v,
  // H = [e_y^T R_v_b C_b_n (N, E columns), -e_y^T R_v_b C_b_n (e_z x v), 0] (yaw on the left, as the
  // models' own update). It tells the heading from the velocity alone (a straight road at constant
  // speed), up to forward/backward: above 5 m/s a hypothesis with the vehicle reversing loses
  // e^-0.5 of its weight per update (land vehicles drive forward; the small accelerations of a
  // highway, under an accelerometer bias, decide it too slowly and sometimes wrongly).
  void updateNonHolonomic(double lateral_std, const Eigen::Matrix3d& R_v_b);

  double yaw() const;          // composite [rad], (-pi, pi]
  double yawVariance() const;  // composite [rad^2]
  // The heaviest model's attitude rotated about the vertical to the composite yaw.
  Eigen::Quaterniond attitude() const;
  // Yaw rotation from the start to now by the gyros alone (no correction):
  // the heading at the start is yaw() minus this (a static start's heading).
  double yawChangeSinceStart() const;
  // The heaviest model's vertical rate bias estimate [rad/s] and its std.
  double yawRateBias() const;
  double yawRateBiasStd() const;
  int updates() const { return updates_; }
  const std::vector<double>& weights() const { return weights_; }

 private:
  struct Model {
    Eigen::Quaterniond q_n_b;
    Eigen::Vector2d v_ne;
    Eigen::Matrix4d P;
    double yaw_bias = 0.0;  // [rad/s]
    Eigen::Vector3d tilt_rate_bias = Eigen::Vector3d::Zero();  // [rad/s] body, the tilt loop's integral
    double log_weight = 0.0;
  };
  // Subtracts max_log from every log weight, floors them and normalizes the weights.
  void normalizeWeights(double max_log);
  static void applyCorrection(Model& m, const Eigen::Vector4d& dx);

  YawGsfOptions options_;
  std::vector<Model> models_;
  std::vector<double> weights_;
  Eigen::Vector3d g_n_;
  Eigen::Quaterniond q_start_, q_carried_;  // the start attitude, and it carried by the gyros
  Eigen::Vector3d a_n_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_ib_b_ = Eigen::Vector3d::Zero();  // low-passed body rate for the lever arm
  int updates_ = 0;
  double elapsed_ = 0.0;  // [s] of IMU data seen
};

}  // namespace tandem::ins
