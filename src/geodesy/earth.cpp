#include "tandem/geodesy/earth.h"

#include <GeographicLib/Geocentric.hpp>
#include <cmath>

#include "tandem/core/units.h"

namespace tandem::geodesy {

LatitudeTrig LatitudeTrig::of(double lat) {
  return LatitudeTrig{std::sin(lat), std::cos(lat)};  // one sincos: the same values as sin and cos
}

namespace {

// The radii need sin L only.
Radii radiiFromSin(double s) {
  const double w_sq = 1.0 - kWgs84E2 * s * s;
  const double w = std::sqrt(w_sq);
  return Radii{kWgs84A * (1.0 - kWgs84E2) / (w_sq * w), kWgs84A / w};
}

}  // namespace

Radii radiiOfCurvature(const LatitudeTrig& trig) { return radiiFromSin(trig.sin); }

Radii radiiOfCurvature(double lat) { return radiiFromSin(std::sin(lat)); }

Eigen::Vector3d earthRateNed(const LatitudeTrig& trig) {
  return Eigen::Vector3d(kEarthRate * trig.cos, 0.0, -kEarthRate * trig.sin);
}

Eigen::Vector3d earthRateNed(double lat) { return earthRateNed(LatitudeTrig::of(lat)); }

Eigen::Vector3d transportRateNed(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_eb_n, const Radii& r) {
  const double rn_h = r.prime_vertical + p_llh.z();
  const double rm_h = r.meridian + p_llh.z();
  // std::tan, not sin/cos: they differ in the last bit (a third of all latitudes).
  return Eigen::Vector3d(v_eb_n.y() / rn_h, -v_eb_n.x() / rm_h,
                         -v_eb_n.y() * std::tan(p_llh.x()) / rn_h);
}

Eigen::Vector3d transportRateNed(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_eb_n) {
  return transportRateNed(p_llh, v_eb_n, radiiOfCurvature(p_llh.x()));
}

Eigen::Vector3d llhToEcef(const Eigen::Vector3d& p_llh) {
  Eigen::Vector3d r_e;
  GeographicLib::Geocentric::WGS84().Forward(units::radToDeg(p_llh.x()), units::radToDeg(p_llh.y()),
                                             p_llh.z(), r_e.x(), r_e.y(), r_e.z());
  return r_e;
}

Eigen::Vector3d ecefToLlh(const Eigen::Vector3d& r_e) {
  double lat_deg = 0.0, lon_deg = 0.0, h = 0.0;
  GeographicLib::Geocentric::WGS84().Reverse(r_e.x(), r_e.y(), r_e.z(), lat_deg, lon_deg, h);
  return Eigen::Vector3d(units::degToRad(lat_deg), units::degToRad(lon_deg), h);
}

Eigen::Matrix3d rotationEcefFromNed(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat);
  const double so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d R_e_n;
  R_e_n << -sl * co, -so, -cl * co,  //
      -sl * so, co, -cl * so,        //
      cl, 0.0, -sl;
  return R_e_n;
}

Eigen::Vector3d llhPerNed(const Eigen::Vector3d& p_llh, const LatitudeTrig& trig, const Radii& r) {
  return Eigen::Vector3d(1.0 / (r.meridian + p_llh.z()), 1.0 / ((r.prime_vertical + p_llh.z()) * trig.cos), -1.0);
}

Eigen::Vector3d llhPerNed(const Eigen::Vector3d& p_llh) {
  const LatitudeTrig trig = LatitudeTrig::of(p_llh.x());
  return llhPerNed(p_llh, trig, radiiOfCurvature(trig));
}

Eigen::Vector3d llhPlusNed(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& dr_n) {
  return p_llh + llhPerNed(p_llh).cwiseProduct(dr_n);
}

Eigen::Vector3d nedFromLlhDelta(const Eigen::Vector3d& p_llh_ref, const Eigen::Vector3d& p_llh) {
  Eigen::Vector3d d = p_llh - p_llh_ref;
  d.y() = std::remainder(d.y(), 2.0 * units::kPi);  // across the antimeridian
  return d.cwiseQuotient(llhPerNed(p_llh_ref));
}

Eigen::Vector3d nedFromLlhExact(const Eigen::Vector3d& p_llh_ref, const Eigen::Vector3d& p_llh) {
  const Eigen::Matrix3d R_e_n = rotationEcefFromNed(p_llh_ref.x(), p_llh_ref.y());
  return R_e_n.transpose() * (llhToEcef(p_llh) - llhToEcef(p_llh_ref));
}

}  // namespace tandem::geodesy
