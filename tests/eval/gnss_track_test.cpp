// The GNSS-only chord track: exact at the epochs, on the straight chord between them, velocities
// interpolated, and the count of gaps.
#include "tandem/eval/gnss_track.h"

#include <gtest/gtest.h>

#include "tandem/geodesy/earth.h"

namespace tandem::eval {
namespace {

GnssEpoch epochAt(double t_s, const Eigen::Vector3d& p_llh, const Eigen::Vector3d& v_n) {
  GnssEpoch e;
  e.t = Timestamp::fromSeconds(t_s);
  e.p_llh = p_llh;
  e.v_n = v_n;
  e.has_velocity = true;
  return e;
}

TEST(GnssChordTrack, StraightChordsBetweenTheEpochs) {
  const Eigen::Vector3d p0(0.52, 1.99, 40.0);
  const Eigen::Vector3d p1 = geodesy::llhPlusNed(p0, Eigen::Vector3d(10.0, -4.0, 2.0));
  const Eigen::Vector3d p2 = geodesy::llhPlusNed(p1, Eigen::Vector3d(0.0, 30.0, 0.0));
  const std::vector<GnssEpoch> gnss = {epochAt(100.0, p0, Eigen::Vector3d(1, 0, 0)),
                                       epochAt(101.0, p1, Eigen::Vector3d(3, 2, 0)),
                                       epochAt(104.0, p2, Eigen::Vector3d(3, 8, 0))};
  GnssChordTrack track(gnss);
  EXPECT_TRUE(track.hasVelocity());
  EXPECT_EQ(track.gapsOver(1.0), 1u);  // 101 -> 104
  EXPECT_EQ(track.gapsOver(5.0), 0u);
  const NavState a = track.at(Timestamp::fromSeconds(100.0));
  EXPECT_LT(geodesy::nedFromLlhDelta(p0, a.p_llh).norm(), 1e-9);
  const NavState m = track.at(Timestamp::fromSeconds(100.25));
  EXPECT_LT((geodesy::nedFromLlhDelta(p0, m.p_llh) - Eigen::Vector3d(2.5, -1.0, 0.5)).norm(), 1e-6);
  EXPECT_LT((m.v_eb_n - Eigen::Vector3d(1.5, 0.5, 0.0)).norm(), 1e-12);
  const NavState later = track.at(Timestamp::fromSeconds(103.0));  // 2/3 along the second chord
  EXPECT_LT((geodesy::nedFromLlhDelta(p1, later.p_llh) - Eigen::Vector3d(0.0, 20.0, 0.0)).norm(), 1e-6);
  const NavState back = track.at(Timestamp::fromSeconds(100.5));  // an earlier time still answers
  EXPECT_LT((back.v_eb_n - Eigen::Vector3d(2.0, 1.0, 0.0)).norm(), 1e-12);
  const NavState end = track.at(Timestamp::fromSeconds(104.0));
  EXPECT_LT(geodesy::nedFromLlhDelta(p2, end.p_llh).norm(), 1e-9);
}

TEST(GnssChordTrack, NoVelocityWhenAnEpochLacksIt) {
  std::vector<GnssEpoch> gnss = {epochAt(0.0, Eigen::Vector3d(0.5, 0.1, 0.0), Eigen::Vector3d::Ones()),
                                 epochAt(1.0, Eigen::Vector3d(0.5, 0.1, 1.0), Eigen::Vector3d::Ones())};
  gnss[1].has_velocity = false;
  GnssChordTrack track(gnss);
  EXPECT_FALSE(track.hasVelocity());
  EXPECT_NEAR(track.at(Timestamp::fromSeconds(0.5)).p_llh.z(), 0.5, 1e-9);
}

}  // namespace
}  // namespace tandem::eval
