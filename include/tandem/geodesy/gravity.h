#pragma once
// Normal gravity (gravitation + centrifugal) of the WGS-84 ellipsoid, as the
// FULL vector in NED: g_n = [g_north, 0, g_down]. g_north is zero on the
// ellipsoid and grows with height (about -8e-9 h sin 2L m/s^2, Groves eq. 2.140);
// g_down is the magnitude along the ellipsoid normal. Source: GeographicLib
// NormalGravity::WGS84().Gravity (closed form in ellipsoidal coordinates).
#include <Eigen/Core>

namespace tandem::geodesy {

// Exact GeographicLib value (~175 ns per call).
Eigen::Vector3d normalGravityNed(double lat, double h);

// Somigliana's closed form of normal gravity on the WGS-84 ellipsoid (NIMA TR8350.2 eq. 4-1),
//   g = g_e (1 + k sin^2 L) / sqrt(1 - e^2 sin^2 L),
// with its derivative in latitude: the gradients of the filter's F (ekf/process_model.cpp),
// where the closed form's first-order accuracy is plenty. sin_lat = sin L, cos_lat = cos L.
inline constexpr double kSomiglianaGe = 9.7803253359;      // equatorial normal gravity [m/s^2]
inline constexpr double kSomiglianaK = 0.00193185265241;  // Somigliana's constant [-]
struct SomiglianaGravity {
  double g;        // [m/s^2]
  double dg_dlat;  // [m/s^2/rad]
};
SomiglianaGravity somiglianaGravity(double sin_lat, double cos_lat);

// The same field for the mechanization's inner loop: GeographicLib values and
// first derivatives at an anchor, re-anchored when the point moves more than
// kMaxLatStep or kMaxHeightStep away. The first-order Taylor error is below
// 2e-9 m/s^2 (second derivatives: 6 g / R^2 in h, ~0.1 m/s^2 in lat).
class GravityField {
 public:
  static constexpr double kMaxLatStep = 1e-4;     // rad (~640 m)
  static constexpr double kMaxHeightStep = 20.0;  // m

  Eigen::Vector3d gravityNed(double lat, double h);

 private:
  void anchorAt(double lat, double h);

  bool anchored_ = false;
  double lat0_ = 0.0;
  double h0_ = 0.0;
  Eigen::Vector3d g0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dg_dlat_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dg_dh_ = Eigen::Vector3d::Zero();
};

}  // namespace tandem::geodesy
