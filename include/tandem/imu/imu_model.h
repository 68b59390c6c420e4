#pragma once
// IMU noise and error models, SI units throughout, per axis (x, y, z).
//
// ImuNoise is what the estimators assume (the config's imu.noise keys,
// converted once): white noise densities and first-order Gauss-Markov sensor
// errors with standard deviation sigma and correlation time tau, whose driving
// noise density is sigma * sqrt(2 / tau) (Groves 2013, eq. 14.83).
//
// ImuErrorModel is what the simulator injects: a superset (turn-on bias, bias
// instability as Gauss-Markov, bias random walk, scale factor, misalignment).
#include <Eigen/Core>
#include <optional>
#include <string>

namespace tandem::imu {

struct ImuNoise {
  Eigen::Vector3d arw = Eigen::Vector3d::Constant(1e-4);           // gyro white noise [rad/sqrt(s)]
  Eigen::Vector3d vrw = Eigen::Vector3d::Constant(1e-3);           // accel white noise [m/s/sqrt(s)]
  Eigen::Vector3d gyro_bias_std = Eigen::Vector3d::Constant(1e-4);  // [rad/s]
  Eigen::Vector3d accel_bias_std = Eigen::Vector3d::Constant(1e-2);  // [m/s^2]
  Eigen::Vector3d gyro_scale_std = Eigen::Vector3d::Constant(1e-3);  // [-]
  Eigen::Vector3d accel_scale_std = Eigen::Vector3d::Constant(1e-3);  // [-]
  double corr_time = 3600.0;  // Gauss-Markov correlation time of biases and scale factors [s]
  // The std at the start (the prior P0) where it differs from the Gauss-Markov std: a turn-on bias
  // known to within this at power-up that then drifts by far less than it (unset: the std above).
  std::optional<Eigen::Vector3d> gyro_bias_initial_std;   // [rad/s]
  std::optional<Eigen::Vector3d> accel_bias_initial_std;  // [m/s^2]
  std::optional<Eigen::Vector3d> gyro_scale_initial_std;  // [-]
  std::optional<Eigen::Vector3d> accel_scale_initial_std;  // [-]
};

// The prior std of the sensor errors [b_g, b_a, s_g, s_a]: the initial std where given, else the
// Gauss-Markov std.
Eigen::Matrix<double, 12, 1> initialSensorStd(const ImuNoise& noise);

struct ImuErrorModel {
  // White noise on the rates (densities).
  Eigen::Vector3d arw = Eigen::Vector3d::Zero();  // [rad/sqrt(s)]
  Eigen::Vector3d vrw = Eigen::Vector3d::Zero();  // [m/s/sqrt(s)]
  // Constant turn-on bias, drawn once per run with this std (or given exactly).
  Eigen::Vector3d gyro_turn_on_std = Eigen::Vector3d::Zero();   // [rad/s]
  Eigen::Vector3d accel_turn_on_std = Eigen::Vector3d::Zero();  // [m/s^2]
  // Bias instability as first-order Gauss-Markov (std, correlation time).
  Eigen::Vector3d gyro_gm_std = Eigen::Vector3d::Zero();   // [rad/s]
  Eigen::Vector3d accel_gm_std = Eigen::Vector3d::Zero();  // [m/s^2]
  double gm_corr_time = 3600.0;                            // [s]
  // Bias random walk (rate / acceleration random walk) densities.
  Eigen::Vector3d gyro_rrw = Eigen::Vector3d::Zero();   // [rad/s/sqrt(s)]
  Eigen::Vector3d accel_rrw = Eigen::Vector3d::Zero();  // [m/s^2/sqrt(s)]
  // Scale factor and (non-orthogonality) misalignment, drawn once per run.
  Eigen::Vector3d gyro_scale_std = Eigen::Vector3d::Zero();   // [-]
  Eigen::Vector3d accel_scale_std = Eigen::Vector3d::Zero();  // [-]
  double gyro_misalignment_std = 0.0;                          // [rad], off-diagonal terms
  double accel_misalignment_std = 0.0;                         // [rad]
  // Optional exact values instead of random draws (for calibration tests).
  std::optional<Eigen::Vector3d> gyro_bias;     // [rad/s]
  std::optional<Eigen::Vector3d> accel_bias;    // [m/s^2]
  std::optional<Eigen::Vector3d> gyro_scale;    // [-]
  std::optional<Eigen::Vector3d> accel_scale;   // [-]
  std::optional<Eigen::Matrix3d> gyro_misalignment;   // off-diagonal part, [-]
  std::optional<Eigen::Matrix3d> accel_misalignment;  // [-]
};

enum class ImuGrade { kConsumer, kAutomotive, kTactical, kLegacyConsumer };

// Parses "consumer" | "automotive" | "tactical" | "legacy_consumer" (also "mems", "industrial").
std::optional<ImuGrade> gradeFromString(const std::string& name);
const char* gradeName(ImuGrade grade);

// Grade presets. consumer: a current consumer MEMS (MPU-6000 / ICM-20602 class, the class of the
// IMU in data/drive_0708); automotive: ADIS16465 class; tactical: LN-200 class; legacy_consumer:
// an ADXL202E-era part (a stress case). Figures and sources in docs/imu-grades.md.
ImuErrorModel errorModelPreset(ImuGrade grade);
// The estimator noise model that matches an error model (docs/ekf.md#sensor-error-model): white
// noise as is; the bias's prior std from the turn-on bias and the instability together, its in-run
// drift as one Gauss-Markov state with a long correlation time tau = max(gm_corr_time, 10 h) whose
// driving density equals the instability's plus the random walk's (2 s_gm^2 / tau_gm + q_rw);
// scale factors (constants in the error model): prior std as given, Gauss-Markov std a tenth of it.
ImuNoise noiseFromErrorModel(const ImuErrorModel& model);
// The matched model's drift, shared by noiseFromErrorModel and `tandem calib allan`: the
// estimator's correlation time for an instability of correlation time gm_corr_time [s],
// max(gm_corr_time, 10 h) ...
double driftCorrTime(double gm_corr_time);
// ... and a constant scale factor known to s_s: prior s_s, drift std kScaleDriftFraction s_s.
inline constexpr double kScaleDriftFraction = 0.1;
// ... and, per axis, the std of the Gauss-Markov drift state of correlation time corr_time [s]
// whose driving density 2 sigma^2 / corr_time equals the truth's short-term drift, an instability
// Gauss-Markov (gm_std, gm_corr_time) plus a random walk of density rrw:
// sigma = sqrt((2 gm_std^2 / gm_corr_time + rrw^2) corr_time / 2) (Groves 2013, eq. 14.83).
// Units: gm_std and sigma [rad/s] or [m/s^2], rrw [rad/s/sqrt(s)] or [m/s^2/sqrt(s)].
Eigen::Vector3d driftNoise(const Eigen::Vector3d& gm_std, const Eigen::Vector3d& gm_corr_time,
                           const Eigen::Vector3d& rrw, double corr_time);
// noiseFromErrorModel(errorModelPreset(grade)).
ImuNoise noisePreset(ImuGrade grade);

}  // namespace tandem::imu
