#include "tandem/geodesy/earth.h"

#include <GeographicLib/Geocentric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"

namespace tandem::geodesy {
namespace {

using units::degToRad;

TEST(Radii, PublishedWgs84Values) {
  // Equator: R_M = a (1 - e^2), R_N = a. Pole: both a / sqrt(1 - e^2) (NIMA TR8350.2, Table 3.1 c = 6399593.6258).
  const Radii eq = radiiOfCurvature(0.0);
  EXPECT_NEAR(eq.meridian, 6335439.3272928, 1e-6);
  EXPECT_NEAR(eq.prime_vertical, 6378137.0, 1e-9);
  for (double lat : {degToRad(90.0), degToRad(-90.0)}) {
    const Radii pole = radiiOfCurvature(lat);
    EXPECT_NEAR(pole.meridian, 6399593.6257585, 1e-6);
    EXPECT_NEAR(pole.prime_vertical, 6399593.6257585, 1e-6);
  }
}

TEST(Ecef, MatchesGeographicLibAndClosedForm) {
  const double e2 = kWgs84E2;
  for (double lat_deg : {-89.0, -45.0, 0.0, 30.5, 51.1, 89.0, 89.999}) {
    for (double lon_deg : {-179.9, -114.36, 0.0, 114.3, 180.0}) {
      for (double h : {-100.0, 0.0, 1182.9, 35786e3}) {
        const Eigen::Vector3d llh(degToRad(lat_deg), degToRad(lon_deg), h);
        const Eigen::Vector3d r = llhToEcef(llh);
        const double n = radiiOfCurvature(llh.x()).prime_vertical;
        const Eigen::Vector3d closed((n + h) * std::cos(llh.x()) * std::cos(llh.y()),
                                     (n + h) * std::cos(llh.x()) * std::sin(llh.y()),
                                     (n * (1 - e2) + h) * std::sin(llh.x()));
        EXPECT_LT((r - closed).norm(), 1e-6);
        const Eigen::Vector3d back = ecefToLlh(r);
        EXPECT_NEAR(back.x(), llh.x(), 1e-12);
        EXPECT_NEAR(back.z(), llh.z(), 1e-5);
        if (std::abs(lat_deg) < 89.99) {
          EXPECT_NEAR(std::remainder(back.y() - llh.y(), 2 * units::kPi), 0.0, 1e-12);
        }
      }
    }
  }
  const Eigen::Vector3d pole = llhToEcef(Eigen::Vector3d(degToRad(90.0), 0.0, 0.0));
  EXPECT_NEAR(pole.z(), 6356752.314245, 1e-5);  // semi-minor axis b
}

TEST(EarthRate, IsEcefSpinAxisInNed) {
  for (double lat_deg : {-89.0, -20.0, 0.0, 40.0, 89.0}) {
    const double lat = degToRad(lat_deg);
    const Eigen::Matrix3d R_e_n = rotationEcefFromNed(lat, 0.7);
    const Eigen::Vector3d expected = R_e_n.transpose() * Eigen::Vector3d(0, 0, kEarthRate);
    EXPECT_LT((earthRateNed(lat) - expected).norm(), 1e-18);
  }
}

TEST(NedFrame, MatchesGeographicLibGeocentricRotation) {
  // Geocentric::Forward's M (row-major) maps local ENU -> ECEF.
  const double lat_deg = 51.0964178, lon_deg = -114.3630803;
  std::vector<double> M(9);
  double x, y, z;
  GeographicLib::Geocentric::WGS84().Forward(lat_deg, lon_deg, 0.0, x, y, z, M);
  Eigen::Matrix3d R_e_enu;
  R_e_enu << M[0], M[1], M[2], M[3], M[4], M[5], M[6], M[7], M[8];
  Eigen::Matrix3d enu_from_ned;
  enu_from_ned << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d expected = R_e_enu * enu_from_ned;
  EXPECT_LT((rotationEcefFromNed(degToRad(lat_deg), degToRad(lon_deg)) - expected).norm(), 1e-14);
}

TEST(TransportRate, MatchesRotationOfNedFrameAlongTheVelocity) {
  // dR_e_n/dt = R_e_n [w_en^n x]: differentiate the frame along a moving point.
  for (double lat_deg : {-89.0, -33.9, 0.0, 51.1, 80.0, 89.0}) {
    const Eigen::Vector3d p(degToRad(lat_deg), degToRad(-114.0), 3000.0);
    const Eigen::Vector3d v_n(12.0, -25.0, 1.5);
    const double dt = 1e-3;
    const Eigen::Vector3d llh_rate = llhPerNed(p).cwiseProduct(v_n);
    const Eigen::Vector3d p_plus = p + 0.5 * dt * llh_rate;
    const Eigen::Vector3d p_minus = p - 0.5 * dt * llh_rate;
    const Eigen::Matrix3d R_plus = rotationEcefFromNed(p_plus.x(), p_plus.y());
    const Eigen::Matrix3d R_minus = rotationEcefFromNed(p_minus.x(), p_minus.y());
    const Eigen::Matrix3d Omega = rotationEcefFromNed(p.x(), p.y()).transpose() * (R_plus - R_minus) / dt;
    const Eigen::Vector3d w_en(Omega(2, 1), Omega(0, 2), Omega(1, 0));
    EXPECT_LT((w_en - transportRateNed(p, v_n)).norm(), 1e-9 * transportRateNed(p, v_n).norm() + 1e-12)
        << "lat " << lat_deg;
  }
}

TEST(SmallOffsets, CurvilinearMapIsFirstOrderExactAndInvertible) {
  for (double lat_deg : {-89.0, -45.0, 0.0, 40.1, 89.0}) {
    const Eigen::Vector3d p(degToRad(lat_deg), degToRad(179.9999), 1500.0);
    const Eigen::Vector3d dr(30.0, -40.0, 5.0);
    const Eigen::Vector3d q = llhPlusNed(p, dr);
    EXPECT_LT((nedFromLlhDelta(p, q) - dr).norm(), 1e-9);  // exact inverse pair, across the antimeridian
    // Against the exact ECEF difference: error of second order in |dr|/R.
    const double err = (nedFromLlhExact(p, q) - dr).norm();
    const double bound = 2.0 * dr.squaredNorm() / 6.3e6 * (1.0 + std::abs(std::tan(p.x())));
    EXPECT_LT(err, bound) << "lat " << lat_deg;
  }
}

// The overloads that take sin L, cos L and the radii give exactly the latitude forms' numbers (the
// mechanization's output must not move when it shares them), over latitudes up to +-89.9 deg.
TEST(Earth, SharedLatitudeFunctionsGiveTheSameNumbers) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lat_deg(-89.9, 89.9), h(-400.0, 9000.0), v(-300.0, 300.0);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p(degToRad(lat_deg(rng)), 2.0, h(rng));
    const Eigen::Vector3d vel(v(rng), v(rng), v(rng));
    const LatitudeTrig trig = LatitudeTrig::of(p.x());
    EXPECT_EQ(trig.sin, std::sin(p.x()));
    EXPECT_EQ(trig.cos, std::cos(p.x()));
    const Radii a = radiiOfCurvature(p.x()), b = radiiOfCurvature(trig);
    ASSERT_EQ(a.meridian, b.meridian);
    ASSERT_EQ(a.prime_vertical, b.prime_vertical);
    ASSERT_EQ(earthRateNed(p.x()), earthRateNed(trig));
    ASSERT_EQ(transportRateNed(p, vel), transportRateNed(p, vel, b));
    ASSERT_EQ(llhPerNed(p), llhPerNed(p, trig, b));
  }
}

}  // namespace
}  // namespace tandem::geodesy
