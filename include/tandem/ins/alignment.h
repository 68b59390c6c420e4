#pragma once
// Initial alignment of a land vehicle's INS.
//  - Levelling (Groves 2013, eqs. 5.101-5.102): roll and pitch from the mean
//    specific force of a static interval, f_b = -C_n^b g_n.
//  - Gyrocompassing (Groves 2013, eq. 5.104): yaw from the mean body rate of
//    the static interval once levelled — only meaningful when the gyro bias is
//    well below the horizontal Earth rate (tactical grade).
//  - In motion: yaw (and path pitch) from the GNSS velocity once the speed
//    exceeds a threshold; the attitude from the static levelling is carried to
//    that instant by the gyros and rotated about the vertical to the GNSS
//    heading. Roll during motion is corrected for the centripetal acceleration.
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/core/nav_state.h"
#include "tandem/core/result.h"
#include "tandem/imu/imu_sample.h"

namespace tandem::ins {

// [roll, pitch] from a mean specific force in body axes (static).
Eigen::Vector2d levelFromSpecificForce(const Eigen::Vector3d& f_ib_b);
// Yaw from the mean static body rate and the levelled roll/pitch.
double gyrocompassYaw(const Eigen::Vector3d& w_ib_b, double roll, double pitch);

// Predicted 1-sigma yaw error of gyrocompassing over `duration` s (Groves 2013,
// eq. 5.105 with white noise added): sqrt(b^2 + ARW^2 / T) / (Omega cos L), with b and
// ARW the horizontal gyro bias std [rad/s] and ARW [rad/sqrt(s)].
double gyrocompassYawStd(double gyro_bias_std, double arw, double duration, double lat);
// Gyrocompassing is worth it when that std is below max_yaw_std (default 5 deg).
bool canGyrocompass(double gyro_bias_std, double arw, double duration, double lat,
                    double max_yaw_std = 0.0872664626);

struct AlignmentOptions {
  // kStatic: levelling (and gyrocompassing, when asked) on the static start;
  // kStatic without gyrocompassing and kMotion: heading by the Gaussian-sum yaw
  // estimator (yaw_gsf.h), levelled on the static start when there is one;
  // kTrack: body x along the GNSS track at the first epoch above min_speed.
  enum class Method { kStatic, kMotion, kTrack };
  Method method = Method::kMotion;
  double min_speed = 3.0;            // [m/s] kTrack: GNSS speed for the heading
  int gsf_models = 8;                // yaw hypotheses of the Gaussian-sum estimator
  double gsf_yaw_std = 0.08726646259971647;  // [rad] (5 deg) heading std at which the estimators start
  int gsf_min_updates = 5;           // GNSS velocity updates before a converged heading is trusted
  // [rad/s] the gyros' prior bias std (imu.noise; 0 = 0.01): without a static start to estimate
  // the bias, the heading estimator's vertical-rate bias state starts with it.
  double gyro_bias_std = 0.0;
  double max_static_speed = 0.2;     // [m/s] GNSS speed below which the vehicle counts as static
  double max_static_duration = 60.0;  // [s] of the static start used for levelling
  bool gyrocompass = false;          // static: yaw by gyrocompassing (else from motion)
  bool estimate_gyro_bias = true;    // static mean gyro (minus the vertical Earth rate) as initial bias
  Eigen::Vector3d p_b_a_b = Eigen::Vector3d::Zero();
  // Align on the data from this time on (a start anywhere in the log); unset: the log's start.
  std::optional<Timestamp> start;
  // false: the receiver's velocities are not used (the alignment differences the positions).
  bool use_gnss_velocity = true;
  // A land vehicle (ekf.nhc): the heading estimator also applies the non-holonomic constraint in
  // the vehicle frame R_v_b, lateral std sqrt(nhc_lateral_std^2 + (nhc_misalignment |v|)^2).
  bool nhc = false;
  double nhc_lateral_std = 0.1;     // [m/s]
  double nhc_misalignment = 0.035;  // [rad] allowance for the mounting and the models' tilt (2 deg)
  Eigen::Matrix3d nhc_R_v_b = Eigen::Matrix3d::Identity();
};

struct AlignmentResult {
  NavState state;                       // at `state.t`, the filter's start
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  // [rad/s], when estimated
  double static_duration = 0.0;         // [s] used for levelling (0 = none)
  std::string method;                   // what was done, for the summary
  // 1-sigma of the heading when the method estimated it (Gaussian-sum estimator);
  // heading_converged false: the log never showed it (the std is then wide).
  std::optional<double> yaw_std;
  bool heading_converged = true;
  // A static start with the heading found later in motion (Gaussian-sum estimator): the levelled
  // attitude with yaw 0 (the heading not known yet) at the log's (or `start`'s) first instant, at
  // rest at the first GNSS position (the lever arm turned with yaw 0). Where an estimator that can
  // hold its yaw open (the window, docs/smoother.md#starting-before-the-heading) begins.
  std::optional<NavState> levelled_start;
};

// Aligns from the IMU log (body axes) and the GNSS epochs (at the antenna).
Result<AlignmentResult> align(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                              const AlignmentOptions& options);

}  // namespace tandem::ins
