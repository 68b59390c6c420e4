// Numerical health flags of the filter (issue 15, item 6b/6c): an innovation
// covariance that is not positive definite is counted as what it is (the update
// skipped, singular_innovations), apart from the variance resets after an update
// (health_repairs); the joint zero-velocity/zero-rate update is counted whole.
#include <gtest/gtest.h>

#include "tandem/ekf/ekf.h"

namespace tandem::ekf {
namespace {

FullState start() {
  FullState s;
  s.nav.p_llh = Eigen::Vector3d(0.7, -1.8, 1600.0);  // lat, lon [rad], h [m]
  return s;
}

EkfOptions options() {
  EkfOptions o;
  o.zupt_std = 0.02;
  o.zaru_std = 1e-3;
  return o;
}

GnssEpoch positionFix(const FullState& s, double std_m) {
  GnssEpoch e;
  e.t = s.nav.t;
  e.p_llh = s.nav.p_llh;
  e.pos_std_n.setConstant(std_m);
  e.quality = 1;
  return e;
}

// P = 0 and a zero GNSS std: H P H^T + R = 0 is not positive definite. The update is skipped and
// flagged as a singular innovation covariance, not as a covariance repair.
TEST(EkfHealth, ANonPositiveDefiniteInnovationCovarianceIsFlaggedNotRepaired) {
  Ekf ekf(start(), StateMatrix::Zero(), options());
  const UpdateResult r = ekf.updateGnss(positionFix(start(), 0.0));
  EXPECT_FALSE(r.accepted);
  EXPECT_FALSE(r.gated);
  EXPECT_EQ(ekf.stats().singular_innovations, 1u);
  EXPECT_EQ(ekf.stats().health_repairs, 0u);
  EXPECT_EQ(ekf.stats().updates, 0u);
  EXPECT_EQ(ekf.stats().rejected, 0u);
  EXPECT_TRUE(ekf.covariance().isZero());

  // The same epoch with a positive std and P > 0 is an ordinary update.
  Ekf fine(start(), 0.01 * StateMatrix::Identity(), options());
  EXPECT_TRUE(fine.updateGnss(positionFix(start(), 0.05)).accepted);
  EXPECT_EQ(fine.stats().singular_innovations, 0u);
  EXPECT_EQ(fine.stats().health_repairs, 0u);
  EXPECT_EQ(fine.stats().updates, 1u);
}

// A negative variance the update does not touch (an accelerometer scale factor, position-only
// GNSS): the update is applied, and the reset of that variance afterwards is counted as a repair.
TEST(EkfHealth, ANonPositiveVarianceResetIsCountedAsARepair) {
  StateMatrix P0 = 0.01 * StateMatrix::Identity();
  P0(kSa, kSa) = -1.0;
  Ekf ekf(start(), P0, options());
  EXPECT_TRUE(ekf.updateGnss(positionFix(start(), 0.05)).accepted);
  EXPECT_EQ(ekf.stats().health_repairs, 1u);
  EXPECT_EQ(ekf.stats().singular_innovations, 0u);
  EXPECT_GT(ekf.covariance()(kSa, kSa), 0.0);
}

// ZUPT and ZARU are one 6-row update: its result carries both, and a failure of either part counts
// the static epoch as not applied (never a dropped zero-rate result).
TEST(EkfHealth, TheZeroRateUpdateIsCountedWithTheZeroVelocityUpdate) {
  Ekf ekf(start(), 0.01 * StateMatrix::Identity(), options());
  const UpdateResult r = ekf.updateStatic();
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.dim, 6);
  EXPECT_EQ(ekf.stats().zupt_updates, 1u);
  EXPECT_EQ(ekf.stats().zupt_rejected, 0u);

  // Only the velocity rows singular (P = 0 and zupt_std = 0; the zero-rate rows have a positive
  // std): the joint update is skipped, counted as not applied and as a singular innovation.
  EkfOptions o = options();
  o.zupt_std = 0.0;
  Ekf singular(start(), StateMatrix::Zero(), o);
  EXPECT_FALSE(singular.updateStatic().accepted);
  EXPECT_EQ(singular.stats().zupt_updates, 0u);
  EXPECT_EQ(singular.stats().zupt_rejected, 1u);
  EXPECT_EQ(singular.stats().singular_innovations, 1u);
}

}  // namespace
}  // namespace tandem::ekf
