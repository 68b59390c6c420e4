#pragma once
// The `ekf:` section of a Tandem run config (all keys optional):
//   ekf:
//     mode: feedback              # feedback (closed loop) | feedforward (open loop)
//     gate_probability: 0.9999    # NIS gate: chi-square probability; 0 disables
//     gate_reopen_after: 5        # consecutive rejected epochs before the gate re-opens
//     float_std_factor: 3.0       # RTKLIB Q=2 std multiplier
//     single_std_factor: 10.0     # RTKLIB Q=3..6 std multiplier
//     lever_rate_window_s: 0.02   # body-rate averaging for the lever-arm velocity [s]
//     align_min_speed_m_s: 3.0    # initial.align: track — GNSS speed for the heading
//     align_static_speed_m_s: 0.2 # GNSS speed below which the start counts as static
//     align_max_static_s: 60      # longest static start used for levelling
//     gyrocompass: false          # initial.align: static — heading by gyrocompassing
//     gsf_models: 8               # initial.align: motion — yaw hypotheses of the Gaussian-sum estimator
//     gsf_yaw_std_deg: 5          #   its heading std at which the estimators start
//     gsf_nhc: false              #   it also applies the NHC (a car: the heading at constant speed; needs nhc)
//     nhc: false                  # non-holonomic constraint (no lateral/vertical body velocity)
//     nhc_std_m_s: 0.1            # its 1-sigma: one for both, or [lateral, vertical]
//     nhc_rate_hz: 10             # how often it is applied
//     nhc_lever_arm_m: [0, 0, 0]  # where it holds (e.g. rear axle at the ground), from the IMU, body FRD
//     nhc_mounting_rpy_deg: [0, 0, 0]  # the IMU's attitude in the vehicle frame it holds in (ZYX of R_v_b)
//     zupt: false                 # zero-velocity + zero-rate updates while the IMU is static
//     zupt_rate_hz: 1
//     zupt_std_m_s: 0.02
//     zaru_std_deg_s: 0           # 0 = ARW / sqrt(window)
//     static_window_s: 1.0        # static detector: window and thresholds on the
//     static_gyro_std_deg_s: 0.5  #   per-axis std of the rate and specific force
//     static_accel_std_m_s2: 0.05 #   over the window, and the mean rate
//     static_max_rate_deg_s: 1.0
// Every key but mode, align_*, gyrocompass and gsf_* is the measurement model of the
// smoothers too (window, window_rt, batch): ins::MeasurementOptions, read once.
// Read and checked by loadRunConfig (RunConfig::ekf, io/config.h); errors name
// the config file and line. The KF-GINS dialect has no such section (defaults).
#include <Eigen/Core>
#include <string>

namespace tandem::config {

struct EkfConfig {
  std::string mode = "feedback";
  double gate_probability = 0.9999;
  int gate_reopen_after = 5;
  double float_std_factor = 3.0;
  double single_std_factor = 10.0;
  double lever_rate_window = 0.02;      // [s]
  double align_min_speed = 3.0;         // [m/s]
  double align_static_speed = 0.2;      // [m/s]
  double align_max_static = 60.0;       // [s]
  bool gyrocompass = false;
  int gsf_models = 8;
  double gsf_yaw_std = 5.0 * 0.017453292519943295;  // [rad]
  bool gsf_nhc = false;  // the heading estimator also applies the NHC (needs nhc)
  bool nhc = false;
  Eigen::Vector2d nhc_std = Eigen::Vector2d::Constant(0.1);  // lateral, vertical [m/s]
  Eigen::Vector3d nhc_p_b_c_b = Eigen::Vector3d::Zero();      // constraint point from the IMU, body [m]
  // The IMU's attitude in the vehicle frame the constraint holds in: ZYX angles of R_v_b [rad]
  // (as the simulator's mounting.rpy_deg).
  Eigen::Vector3d nhc_mounting_rpy = Eigen::Vector3d::Zero();
  double nhc_rate_hz = 10.0;  // [Hz]
  bool zupt = false;
  double zupt_rate_hz = 1.0;     // [Hz]
  double zupt_std = 0.02;        // [m/s]
  double zaru_std = 0.0;         // [rad/s], 0 = from ARW
  double static_window = 1.0;    // [s]
  double static_gyro_std = 0.5 * 0.017453292519943295;  // [rad/s]
  double static_accel_std = 0.05;                        // [m/s^2]
  double static_max_rate = 1.0 * 0.017453292519943295;  // [rad/s]
};

}  // namespace tandem::config
