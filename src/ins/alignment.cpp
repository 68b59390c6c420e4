#include "tandem/ins/alignment.h"

#include "alignment_detail.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "tandem/core/rotation.h"
#include "tandem/geodesy/antenna.h"
#include "tandem/geodesy/earth.h"
#include "tandem/imu/imu_conversion.h"
#include "tandem/ins/strapdown.h"

namespace tandem::ins {

using detail::gnssVelocity;
using detail::MeanImu;
using detail::meanOver;

double gyrocompassYawStd(double gyro_bias_std, double arw, double duration, double lat) {
  const double horizontal_rate = geodesy::kEarthRate * std::cos(lat);
  const double rate_std = std::sqrt(gyro_bias_std * gyro_bias_std + arw * arw / std::max(duration, 1e-9));
  return rate_std / std::max(horizontal_rate, 1e-12);
}

bool canGyrocompass(double gyro_bias_std, double arw, double duration, double lat, double max_yaw_std) {
  return gyrocompassYawStd(gyro_bias_std, arw, duration, lat) < max_yaw_std;
}

Eigen::Vector2d levelFromSpecificForce(const Eigen::Vector3d& f) {
  // f_b = -C_n^b [0, 0, g] = g [sin(pitch), -sin(roll) cos(pitch), -cos(roll) cos(pitch)].
  const double roll = std::atan2(-f.y(), -f.z());
  const double pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  return Eigen::Vector2d(roll, pitch);
}

double gyrocompassYaw(const Eigen::Vector3d& w_ib_b, double roll, double pitch) {
  // Level the rate: w_l = Ry(pitch) Rx(roll) w_b is w_ie in a frame rotated by yaw,
  // w_l = [W cos L cos(yaw), -W cos L sin(yaw), -W sin L].
  const Eigen::Matrix3d R_l_b = dcmFromEuler(Eigen::Vector3d(roll, pitch, 0.0));
  const Eigen::Vector3d w_l = R_l_b * w_ib_b;
  return std::atan2(-w_l.y(), w_l.x());
}

namespace {

Result<AlignmentResult> alignFromLogStart(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                                          const AlignmentOptions& options) {
  if (log.empty()) return Error{"alignment: no IMU data"};
  if (gnss.empty()) return Error{"alignment: needs GNSS epochs (position, and heading in motion)"};
  AlignmentResult result;
  const Timestamp log_start = log.front().t.plusSeconds(-log.front().dt);

  // Static start: GNSS epochs slower than max_static_speed from the beginning.
  std::size_t first_moving = 0;
  while (first_moving < gnss.size()) {
    const auto v = gnssVelocity(gnss, first_moving);
    if (v && v->norm() > options.max_static_speed) break;
    ++first_moving;
  }
  Timestamp static_end = first_moving > 0 ? gnss[first_moving - 1].t : log_start;
  // GNSS that starts before the IMU log (a receiver switched on first): nothing before the log's start.
  if (static_end < log_start) static_end = log_start;
  if (secondsBetween(log_start, static_end) > options.max_static_duration) {
    static_end = log_start.plusSeconds(options.max_static_duration);
  }
  const MeanImu still = meanOver(log, log_start, static_end);
  Eigen::Vector2d level(0.0, 0.0);
  const double lat = gnss.front().p_llh.x();
  if (still.duration >= 1.0) {
    level = levelFromSpecificForce(still.f);
    result.static_duration = still.duration;
    if (options.estimate_gyro_bias && !options.gyrocompass) {
      // Only the vertical Earth rate is known without a heading; the horizontal
      // part (< 15 deg/h) stays in the bias estimate.
      const Eigen::Matrix3d R_b_l = dcmFromEuler(Eigen::Vector3d(level.x(), level.y(), 0.0)).transpose();
      result.gyro_bias = still.w - R_b_l * Eigen::Vector3d(0.0, 0.0, -geodesy::kEarthRate * std::sin(lat));
    }
  } else if (options.method == AlignmentOptions::Method::kStatic) {
    return Error{"alignment: static alignment needs at least 1 s of static data at the start (GNSS speed below " +
                 std::to_string(options.max_static_speed) + " m/s)"};
  }

  if (options.method == AlignmentOptions::Method::kStatic && options.gyrocompass) {
    result.state.t = static_end;
    const double yaw = gyrocompassYaw(still.w, level.x(), level.y());
    result.state.q_n_b = quatFromEuler(Eigen::Vector3d(level.x(), level.y(), yaw));
    const GnssEpoch& e = gnss[first_moving > 0 ? first_moving - 1 : 0];
    result.state.p_llh = geodesy::imuPositionFromAntennaLlh(e.p_llh, result.state.q_n_b.toRotationMatrix(), options.p_b_a_b);
    result.state.v_eb_n.setZero();
    result.method = "static levelling + gyrocompassing over " + std::to_string(still.duration) + " s";
    return result;
  }

  if (options.method != AlignmentOptions::Method::kTrack) {
    Result<AlignmentResult> aligned =
        detail::alignByYawGsf(log, gnss, options, static_end, level, still.duration >= 1.0, result);
    if (aligned && still.duration >= 1.0 && aligned.value().heading_converged) {
      NavState at_rest;
      at_rest.t = log_start;
      at_rest.q_n_b = quatFromEuler(Eigen::Vector3d(level.x(), level.y(), 0.0));
      at_rest.p_llh = geodesy::imuPositionFromAntennaLlh(gnss.front().p_llh, at_rest.q_n_b.toRotationMatrix(),
                                                         options.p_b_a_b);
      at_rest.v_eb_n.setZero();
      aligned.value().levelled_start = at_rest;
    }
    return aligned;
  }

  // Heading from the GNSS track: first epoch after the static start faster than min_speed.
  std::size_t k = first_moving;
  std::optional<Eigen::Vector3d> v_gnss;
  for (; k < gnss.size(); ++k) {
    v_gnss = gnssVelocity(gnss, k);
    if (v_gnss && v_gnss->head<2>().norm() >= options.min_speed && gnss[k].t > static_end) break;
  }
  if (k >= gnss.size()) {
    return Error{"alignment: the GNSS speed never exceeds " + std::to_string(options.min_speed) +
                 " m/s: no heading in motion"};
  }
  const GnssEpoch& epoch = gnss[k];
  // Carry the levelled attitude (yaw 0) to the epoch with the gyros.
  NavState carried;
  carried.t = static_end;
  carried.p_llh = gnss.front().p_llh;
  carried.q_n_b = quatFromEuler(Eigen::Vector3d(level.x(), level.y(), 0.0));
  Strapdown mech(carried);
  for (const imu::ImuSample& raw : log) {
    if (raw.t <= carried.t) continue;
    if (raw.t.plusSeconds(-raw.dt) >= epoch.t) break;
    imu::ImuSample s = raw;
    if (s.t.plusSeconds(-s.dt) < mech.state().t) s = imu::splitSample(raw, mech.state().t).second;
    if (s.t > epoch.t) s = imu::splitSample(s, epoch.t).first;
    s.dtheta_b -= result.gyro_bias * s.dt;
    NavState st = mech.state();
    st.v_eb_n.setZero();  // attitude only: keep the position and velocity still
    st.p_llh = carried.p_llh;
    mech.correctState(st);
    mech.update(s);
  }
  const Eigen::Vector3d rpy_carried = eulerFromQuat(mech.state().q_n_b);
  const double track = std::atan2(v_gnss->y(), v_gnss->x());
  // Body x along the track on a land vehicle: rotate about the vertical by the heading difference.
  const Eigen::Quaterniond q_fix = quatExp(Eigen::Vector3d(0.0, 0.0, wrapPi(track - rpy_carried.z())));
  Eigen::Quaterniond q_n_b = q_fix * mech.state().q_n_b;
  if (still.duration < 1.0) {
    // No static start: roll from the specific force corrected for the centripetal
    // acceleration, pitch along the path.
    const MeanImu around = meanOver(log, epoch.t.plusSeconds(-0.5), epoch.t.plusSeconds(0.5));
    const double speed = v_gnss->head<2>().norm();
    const double roll = std::atan2(speed * around.w.z() - around.f.y(), -around.f.z());
    const double pitch = std::atan2(-v_gnss->z(), speed);
    q_n_b = quatFromEuler(Eigen::Vector3d(roll, pitch, track));
  }
  result.state.t = epoch.t;
  result.state.q_n_b = q_n_b.normalized();
  result.state.p_llh = geodesy::imuPositionFromAntennaLlh(epoch.p_llh, result.state.q_n_b.toRotationMatrix(),
                                                         options.p_b_a_b);
  result.state.v_eb_n = *v_gnss;
  result.method = (still.duration >= 1.0 ? "static levelling over " + std::to_string(still.duration) + " s, " : std::string()) +
                  "heading from GNSS velocity at " + std::to_string(epoch.t.seconds()) + " s";
  return result;
}

}  // namespace

Result<AlignmentResult> align(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                              const AlignmentOptions& options) {
  if (!options.start && options.use_gnss_velocity) return alignFromLogStart(log, gnss, options);
  // A start anywhere: the data from there on (the first IMU interval beginning at or after it).
  const Timestamp start = options.start.value_or(Timestamp::fromNanoseconds(std::numeric_limits<std::int64_t>::min()));
  const auto imu0 =
      std::find_if(log.begin(), log.end(), [&](const imu::ImuSample& s) { return s.t.plusSeconds(-s.dt) >= start; });
  const auto gnss0 = std::find_if(gnss.begin(), gnss.end(), [&](const GnssEpoch& e) { return e.t >= start; });
  if (imu0 == log.end() || gnss0 == gnss.end()) {
    return Error{"alignment: no IMU or GNSS data after the start " + std::to_string(start.seconds()) + " s"};
  }
  std::vector<GnssEpoch> epochs(gnss0, gnss.end());
  // Without the receiver's velocities the alignment differences the positions instead.
  if (!options.use_gnss_velocity) {
    for (GnssEpoch& e : epochs) e.has_velocity = false;
  }
  // The IMU log is copied only when the start cuts it (a conditional expression would copy it always).
  if (imu0 == log.begin()) return alignFromLogStart(log, epochs, options);
  return alignFromLogStart(imu::ImuLog(imu0, log.end()), epochs, options);
}

}  // namespace tandem::ins
