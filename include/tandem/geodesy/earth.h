#pragma once
// WGS-84 Earth model for local-level (NED) navigation.
// Frames: e = ECEF, n = local-level NED at the point. Position p_llh =
// [lat rad, lon rad, ellipsoidal height m]. All functions are pure.
//
// References: Groves (2013) "Principles of GNSS, Inertial, and Multisensor
// Integrated Navigation Systems", 2nd ed., eqs. 2.105-2.106 (radii), 2.123
// (Earth rate in n), 5.44 (transport rate); Shin (2005) eqs. 2.6-2.8.
// Gravity is GeographicLib's NormalGravity::WGS84 (see gravity.h).
#include <Eigen/Core>

namespace tandem::geodesy {

inline constexpr double kWgs84A = 6378137.0;                  // semi-major axis [m]
inline constexpr double kWgs84F = 1.0 / 298.257223563;        // flattening
inline constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);  // first eccentricity^2
inline constexpr double kEarthRate = 7.292115e-5;             // omega_ie [rad/s]

struct Radii {
  double meridian;        // R_M (north-south curvature) [m]
  double prime_vertical;  // R_N (east-west curvature) [m]
};

// sin L and cos L, for the functions below that take them: a caller needing several of them at one
// latitude (the mechanization: three latitudes, five functions per IMU step) computes them once. Each
// overload gives the same numbers as its latitude form.
struct LatitudeTrig {
  double sin;
  double cos;
  static LatitudeTrig of(double lat);
};

// Groves eq. 2.105 (R_N meridian) and 2.106 (R_E transverse).
Radii radiiOfCurvature(double lat);
Radii radiiOfCurvature(const LatitudeTrig& trig);

// omega_ie^n = omega_ie [cos L, 0, -sin L] (Groves eq. 2.123).
Eigen::Vector3d earthRateNed(double lat);
Eigen::Vector3d earthRateNed(const LatitudeTrig& trig);

// Transport rate omega_en^n = [vE/(R_N+h), -vN/(R_M+h), -vE tan L/(R_N+h)]
// (Groves eq. 5.44). Singular at the poles (|lat| = 90 deg).
Eigen::Vector3d transportRateNed(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_eb_n);
// The same with the radii at p_llh's latitude given.
Eigen::Vector3d transportRateNed(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_eb_n, const Radii& r);

// Geodetic <-> ECEF (GeographicLib::Geocentric, exact).
Eigen::Vector3d llhToEcef(const Eigen::Vector3d& p_llh);
Eigen::Vector3d ecefToLlh(const Eigen::Vector3d& r_e);

// R_e_n: NED axes at (lat, lon) expressed in ECEF (Groves eq. 2.150, transposed).
Eigen::Matrix3d rotationEcefFromNed(double lat, double lon);

// Small offsets: the curvilinear linear map d(lat, lon, h) <-> d(N, E, D)
// about p_llh (Groves eq. 2.119), exact to first order in |dr|/R.
Eigen::Vector3d llhPlusNed(const Eigen::Vector3d& p_llh, const Eigen::Vector3d& dr_n);
Eigen::Vector3d nedFromLlhDelta(const Eigen::Vector3d& p_llh_ref, const Eigen::Vector3d& p_llh);
// The exact NED vector from p_llh_ref to p_llh (through ECEF), in the ref's n frame.
Eigen::Vector3d nedFromLlhExact(const Eigen::Vector3d& p_llh_ref, const Eigen::Vector3d& p_llh);

// Diagonal of the map dr_n -> d(lat, lon, h): [1/(R_M+h), 1/((R_N+h) cos L), -1].
Eigen::Vector3d llhPerNed(const Eigen::Vector3d& p_llh);
// The same with p_llh's latitude functions and radii given.
Eigen::Vector3d llhPerNed(const Eigen::Vector3d& p_llh, const LatitudeTrig& trig, const Radii& r);

}  // namespace tandem::geodesy
