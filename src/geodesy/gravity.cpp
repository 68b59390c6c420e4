#include "tandem/geodesy/gravity.h"

#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"

namespace tandem::geodesy {

Eigen::Vector3d normalGravityNed(double lat, double h) {
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(units::radToDeg(lat), h, gamma_north, gamma_up);
  return Eigen::Vector3d(gamma_north, 0.0, -gamma_up);
}

SomiglianaGravity somiglianaGravity(double sin_lat, double cos_lat) {
  const double sin_sq = sin_lat * sin_lat;
  const double sin_2lat = 2.0 * sin_lat * cos_lat;
  const double w_sq = 1.0 - kWgs84E2 * sin_sq;
  SomiglianaGravity out;
  out.g = kSomiglianaGe * (1.0 + kSomiglianaK * sin_sq) / std::sqrt(w_sq);
  out.dg_dlat = out.g * sin_2lat * (kSomiglianaK / (1.0 + kSomiglianaK * sin_sq) + 0.5 * kWgs84E2 / w_sq);
  return out;
}

void GravityField::anchorAt(double lat, double h) {
  constexpr double kDLat = 1e-5;  // rad, central differences
  constexpr double kDh = 1.0;     // m
  lat0_ = lat;
  h0_ = h;
  g0_ = normalGravityNed(lat, h);
  dg_dlat_ = (normalGravityNed(lat + kDLat, h) - normalGravityNed(lat - kDLat, h)) / (2.0 * kDLat);
  dg_dh_ = (normalGravityNed(lat, h + kDh) - normalGravityNed(lat, h - kDh)) / (2.0 * kDh);
  anchored_ = true;
}

Eigen::Vector3d GravityField::gravityNed(double lat, double h) {
  if (!anchored_ || std::abs(lat - lat0_) > kMaxLatStep || std::abs(h - h0_) > kMaxHeightStep) {
    anchorAt(lat, h);
  }
  return g0_ + (lat - lat0_) * dg_dlat_ + (h - h0_) * dg_dh_;
}

}  // namespace tandem::geodesy
