#include "tandem/ins/strapdown.h"

#include <cmath>

#include "tandem/core/assert.h"
#include "tandem/core/rotation.h"
#include "tandem/geodesy/earth.h"

namespace tandem::ins {

Strapdown::Strapdown(const NavState& initial) { reset(initial); }

void Strapdown::reset(const NavState& state) {
  state_ = state;
  state_.q_n_b.normalize();
  has_prev_ = false;
  v_prev_n_ = state.v_eb_n;
  dt_prev_ = 0.0;
  dtheta_prev_.setZero();
  dv_prev_.setZero();
}

void Strapdown::correctState(const NavState& corrected) {
  // Keep the extrapolation consistent: shift the stored previous velocity by
  // the same correction as the current one.
  v_prev_n_ += corrected.v_eb_n - state_.v_eb_n;
  state_ = corrected;
  state_.q_n_b.normalize();
}

void Strapdown::update(const imu::ImuSample& sample) {
  const double dt = sample.dt;
  TANDEM_ASSERT(dt > 0.0, "Strapdown::update: dt must be positive");
  TANDEM_ASSERT(std::llabs(sample.t.ns() - state_.t.plusSeconds(dt).ns()) < 1000,
                "Strapdown::update: sample does not start at the state time");
  const Eigen::Vector3d& dtheta = sample.dtheta_b;
  const Eigen::Vector3d& dv = sample.dv_b;
  const Eigen::Vector3d p0 = state_.p_llh;
  const Eigen::Vector3d v0 = state_.v_eb_n;

  // 1. Midpoint by linear extrapolation of the last velocity change. The latitude functions at p_mid
  // and lat_mid (below) are computed once each (geodesy::LatitudeTrig: the same numbers).
  Eigen::Vector3d v_mid = v0;
  if (has_prev_ && dt_prev_ > 0.0) v_mid += 0.5 * (dt / dt_prev_) * (v0 - v_prev_n_);
  const Eigen::Vector3d p_mid = geodesy::llhPlusNed(p0, 0.25 * dt * (v0 + v_mid));
  const geodesy::LatitudeTrig trig_mid = geodesy::LatitudeTrig::of(p_mid.x());
  const geodesy::Radii r_mid = geodesy::radiiOfCurvature(trig_mid);
  const Eigen::Vector3d w_ie_n = geodesy::earthRateNed(trig_mid);
  const Eigen::Vector3d w_en_n = geodesy::transportRateNed(p_mid, v_mid, r_mid);
  const Eigen::Vector3d zeta = (w_ie_n + w_en_n) * dt;
  const Eigen::Vector3d g_n = gravity_.gravityNed(p_mid.x(), p_mid.z());

  // 2. Velocity: rotation and sculling compensation, then gravity/Coriolis.
  Eigen::Vector3d dv_f_b = dv + 0.5 * dtheta.cross(dv);
  if (has_prev_) dv_f_b += (dtheta_prev_.cross(dv) + dv_prev_.cross(dtheta)) / 12.0;
  const Eigen::Vector3d dv_f_n = state_.q_n_b * dv_f_b - 0.5 * zeta.cross(state_.q_n_b * dv_f_b);
  const Eigen::Vector3d dv_gcor_n = (g_n - (2.0 * w_ie_n + w_en_n).cross(v_mid)) * dt;
  const Eigen::Vector3d v1 = v0 + dv_f_n + dv_gcor_n;

  // 3. Position: trapezoidal velocity with the radii at the midpoint.
  const double h1 = p0.z() - 0.5 * (v0.z() + v1.z()) * dt;
  const double h_mid = 0.5 * (p0.z() + h1);
  const double lat1 = p0.x() + 0.5 * (v0.x() + v1.x()) * dt / (r_mid.meridian + h_mid);
  const double lat_mid = 0.5 * (p0.x() + lat1);
  const geodesy::LatitudeTrig trig_lat = geodesy::LatitudeTrig::of(lat_mid);
  const geodesy::Radii r_lat = geodesy::radiiOfCurvature(trig_lat);
  const double lon1 = p0.y() + 0.5 * (v0.y() + v1.y()) * dt / ((r_lat.prime_vertical + h_mid) * trig_lat.cos);

  // 4. Attitude: body rotation with two-sample coning, then the n-frame rotation.
  Eigen::Vector3d phi = dtheta;
  if (has_prev_) phi += dtheta_prev_.cross(dtheta) / 12.0;
  const Eigen::Quaterniond q_nk_nk1 = quatExp(Eigen::Vector3d(-zeta));
  const Eigen::Quaterniond q_bk1_bk = quatExp(phi);
  state_.q_n_b = (q_nk_nk1 * state_.q_n_b * q_bk1_bk).normalized();

  state_.p_llh = Eigen::Vector3d(lat1, lon1, h1);
  state_.v_eb_n = v1;
  state_.t = sample.t;

  v_prev_n_ = v0;
  dt_prev_ = dt;
  dtheta_prev_ = dtheta;
  dv_prev_ = dv;
  has_prev_ = true;
}

}  // namespace tandem::ins
