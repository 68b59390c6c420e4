// Heading from the data alone: the Gaussian-sum yaw estimator (yaw_gsf.h) run
// over the log from the end of the static start (or the log's start) until its
// composite yaw std falls below options.gsf_yaw_std. The estimators then start
// at that GNSS epoch with the composite yaw and its std, so the main filter
// never runs linearized about a large heading error (docs/ekf.md#any-start).
#include <cmath>
#include <deque>
#include <sstream>

#include "alignment_detail.h"
#include "tandem/core/rotation.h"
#include "tandem/geodesy/antenna.h"
#include "tandem/geodesy/earth.h"
#include "tandem/imu/imu_conversion.h"
#include "tandem/ins/yaw_gsf.h"

namespace tandem::ins::detail {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// 1-sigma of the horizontal GNSS velocity of epoch i: its own std, else
// propagated from the position std of the differenced neighbours.
double velocityStd(const std::vector<GnssEpoch>& gnss, std::size_t i) {
  const GnssEpoch& e = gnss[i];
  if (e.has_velocity) {
    const double s = e.vel_std_n.head<2>().maxCoeff();
    return s > 0.0 ? s : 0.3;
  }
  const double dt = secondsBetween(gnss[i - 1].t, gnss[i + 1].t);
  const double pos_std = std::max(gnss[i - 1].pos_std_n.head<2>().maxCoeff(), gnss[i + 1].pos_std_n.head<2>().maxCoeff());
  // Consecutive fixes' errors are strongly correlated (a 10 Hz receiver's track is smooth at the
  // decimetre level while its stated std is metres): independent errors would overstate the differenced
  // velocity's std many times over, so it is capped at 0.5 m/s.
  return pos_std > 0.0 ? std::min(std::sqrt(2.0) * pos_std / dt, 0.5) : 0.3;
}

// Level attitude (yaw 0) at the start: from the static levelling, or from the
// mean specific force of the first second (in motion: tilted by the
// acceleration, which the estimator's tilt correction then removes).
Eigen::Quaterniond startLevel(const imu::ImuLog& log, Timestamp start, const Eigen::Vector2d& level, bool levelled) {
  if (levelled) return quatFromEuler(Eigen::Vector3d(level.x(), level.y(), 0.0));
  const MeanImu first = meanOver(log, start, start.plusSeconds(1.0));
  const Eigen::Vector2d l = first.duration > 0.0 ? levelFromSpecificForce(first.f) : Eigen::Vector2d::Zero();
  return quatFromEuler(Eigen::Vector3d(l.x(), l.y(), 0.0));
}

// Feeds the samples ending in (from, to] to the estimator (split at both ends).
void propagate(YawGsf& gsf, const imu::ImuLog& log, std::size_t& next, Timestamp from, Timestamp to) {
  if (!(from < to)) return;
  while (next < log.size()) {
    const imu::ImuSample& raw = log[next];
    const Timestamp begin = raw.t.plusSeconds(-raw.dt);
    if (begin >= to) break;
    imu::ImuSample s = raw;
    if (begin < from) {
      if (raw.t <= from) {
        ++next;
        continue;
      }
      s = imu::splitSample(raw, from).second;
    }
    if (s.t > to) {
      gsf.predict(imu::splitSample(s, to).first);
      break;
    }
    gsf.predict(s);
    ++next;
  }
}

std::string degrees(double rad) {
  std::ostringstream o;
  o.precision(3);
  o << rad * kRadToDeg;
  return o.str();
}

}  // namespace

Result<AlignmentResult> alignByYawGsf(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                                      const AlignmentOptions& options, Timestamp static_end,
                                      const Eigen::Vector2d& level, bool levelled, AlignmentResult partial) {
  // The first epoch after the static start with a velocity.
  // The fallback start, when the heading never converges: the first epoch inside the IMU log (a static
  // log starts there too, not at the end of its static "start").
  const Timestamp log_start = log.front().t.plusSeconds(-log.front().dt);
  std::size_t k_first = 0;
  while (k_first < gnss.size() && gnss[k_first].t < log_start) ++k_first;
  if (k_first >= gnss.size() || gnss[k_first].t >= log.back().t) {
    return Error{"alignment: no GNSS epoch inside the IMU log"};
  }
  // The first epoch after the static start with a velocity: the estimator starts there.
  std::size_t k0 = k_first;
  while (k0 < gnss.size() && (gnss[k0].t < static_end || !gnssVelocity(gnss, k0))) ++k0;
  const bool have_k0 = k0 < gnss.size() && gnss[k0].t < log.back().t;
  const Eigen::Vector3d v0 = have_k0 ? *gnssVelocity(gnss, k0) : Eigen::Vector3d::Zero();

  YawGsfOptions o;
  o.models = options.gsf_models;
  o.gyro_bias = partial.gyro_bias;
  o.p_b_a_b = options.p_b_a_b;
  o.lat = gnss[k_first].p_llh.x();
  if (levelled) o.settle_s = 0.0;
  // After a static start the mean gyro is the bias estimate (residual ~ ARW / sqrt(T)); else the prior.
  if (!levelled && options.gyro_bias_std > 0.0) o.yaw_bias_std = options.gyro_bias_std;
  if (levelled) o.yaw_bias_std = 0.1 * o.yaw_bias_std;
  // The tilt loop's steady error is the horizontal gyro bias over its gain: keep it below 2 deg.
  if (!levelled) o.tilt_gain = std::max(o.tilt_gain, options.gyro_bias_std / 0.035);
  YawGsf gsf(o, startLevel(log, static_end, level, levelled), v0.head<2>());

  AlignmentResult result = partial;
  auto fill = [&](std::size_t k, const Eigen::Vector3d& v_ant) {
    result.state.t = gnss[k].t;
    result.state.q_n_b = gsf.attitude();
    result.state.p_llh = geodesy::imuPositionFromAntennaLlh(gnss[k].p_llh, result.state.q_n_b.toRotationMatrix(),
                                                           options.p_b_a_b);
    result.state.v_eb_n = v_ant;  // the lever-arm rate term is below the velocity std at the start
    result.yaw_std = std::sqrt(gsf.yawVariance());
  };
  auto notObserved = [&]() {
    result.heading_converged = false;
    result.method = (levelled ? "static levelling over " + std::to_string(partial.static_duration) + " s, " : std::string()) +
                    "heading NOT observed by the end of the log (no horizontal acceleration seen): started at " +
                    std::to_string(result.state.t.seconds()) + " s with yaw std " + degrees(*result.yaw_std) + " deg";
    return result;
  };
  // A static start keeps its levelled attitude back to the first epoch (the flat prior's yaw).
  if (k_first < k0) fill(k_first, gnss[k_first].has_velocity ? gnss[k_first].v_n : Eigen::Vector3d::Zero());
  if (!have_k0) return notObserved();
  const Timestamp t0 = gnss[k0].t;
  std::size_t next = 0;
  propagate(gsf, log, next, static_end, t0);
  if (k_first == k0) fill(k0, v0);

  Timestamp t_prev = t0;
  std::deque<std::pair<Timestamp, Eigen::Vector3d>> history{{t0, v0}};
  for (std::size_t k = k0 + 1; k < gnss.size(); ++k) {
    const auto v = gnssVelocity(gnss, k);
    if (!v || gnss[k].t <= t_prev) continue;
    if (gnss[k].t > log.back().t) break;
    // The mean acceleration over the last >= 1 s drives the tilt correction (at 10 Hz one interval's
    // velocity difference is mostly the fixes' noise divided by 0.1 s).
    history.emplace_back(gnss[k].t, *v);
    while (history.size() > 2 && secondsBetween(history[1].first, gnss[k].t) >= 1.0) history.pop_front();
    const double span = secondsBetween(history.front().first, gnss[k].t);
    gsf.setAcceleration(span > 0.0 && span <= 3.0 ? Eigen::Vector3d((*v - history.front().second) / span)
                                                  : Eigen::Vector3d::Zero());
    propagate(gsf, log, next, t_prev, gnss[k].t);
    gsf.update(v->head<2>(), velocityStd(gnss, k));
    if (options.nhc) {
      const double misaligned = options.nhc_misalignment * v->head<2>().norm();
      gsf.updateNonHolonomic(std::hypot(options.nhc_lateral_std, misaligned), options.nhc_R_v_b);
    }
    t_prev = gnss[k].t;
    if (gsf.updates() >= options.gsf_min_updates && gsf.yawVariance() < options.gsf_yaw_std * options.gsf_yaw_std) {
      fill(k, *v);
      result.heading_converged = true;
      if (levelled && options.estimate_gyro_bias && !options.gyrocompass) {
        // The static mean gyro held the horizontal Earth rate too (levelling knows only the vertical
        // one): with the start's heading now known, remove it (Groves 2013, eq. 5.104's w_ie^b).
        const double yaw_start = wrapPi(gsf.yaw() - gsf.yawChangeSinceStart());
        const Eigen::Matrix3d R_b_n = dcmFromEuler(Eigen::Vector3d(level.x(), level.y(), yaw_start)).transpose();
        result.gyro_bias -= R_b_n * Eigen::Vector3d(geodesy::kEarthRate * std::cos(o.lat), 0.0, 0.0);
      }
      result.method = (levelled ? "static levelling over " + std::to_string(partial.static_duration) + " s, " : std::string()) +
                      "heading by the Gaussian-sum yaw estimator, converged at " + std::to_string(gnss[k].t.seconds()) +
                      " s after " + std::to_string(secondsBetween(t0, gnss[k].t)) + " s (yaw std " +
                      degrees(*result.yaw_std) + " deg)";
      return result;
    }
  }
  return notObserved();
}

}  // namespace tandem::ins::detail
