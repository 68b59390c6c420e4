// The filter's mounting state (calibration_states.h): a simulated drive whose IMU is mounted
// pitched and yawed in the vehicle (sim mounting:), the NHC holding in the vehicle frame. The
// estimate of ekf.nhc_mounting_rpy_deg recovers pitch and yaw inside 3 sigma; the roll, which the
// NHC at the IMU cannot see, stays at its prior std.
#include <gtest/gtest.h>

#include <cstdio>

#include "filter_test_support.h"
#include "tandem/core/rotation.h"

namespace tandem::ekf {
namespace {

TEST(CalibrationMounting, PitchAndYawRecoveredRollStaysAtThePrior) {
  for (const std::uint64_t seed : {5u, 6u}) {
    sim::Scenario scenario = testing::drive600(imu::ImuGrade::kAutomotive, seed);
    sim::ImuMounting mounting;
    mounting.rpy = Eigen::Vector3d(0.5, 2.0, -3.0) * units::kDegToRad;
    scenario.mounting = mounting;
    auto simulated = sim::simulate(scenario);
    ASSERT_TRUE(simulated.ok());
    const sim::SimOutput& sim = simulated.value();
    EkfOptions o = driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, scenario.gnss.p_b_a_b);
    o.nhc = true;
    o.nhc_std = Eigen::Vector2d::Constant(0.05);
    o.calibrate.mounting = true;
    const FullState start = testing::perturbedStart(sim.truth.front(), Eigen::Vector3d(0.05, -0.05, 0.1),
                                                      Eigen::Vector3d(0.1, -0.1, 0.5) * units::kDegToRad);
    Ekf filter(start, initialCovariance(o.noise), o);
    FilterObserver none;
    ASSERT_FALSE(runFilter(sim.imu_measured, sim.gnss, filter, none).failed);
    const CalibrationLayout& layout = filter.calibrationLayout();
    ASSERT_EQ(layout.mounting, 0);
    // R_b_v,true = Exp(mu) R_b_v: the error of the estimate as mu, against its covariance.
    const Eigen::Matrix3d R_v_b_true = quatFromEuler(mounting.rpy).toRotationMatrix();
    const Eigen::Matrix3d R_v_b = filter.calibration().R_v_b;
    const Eigen::Vector3d mu = rotLog(Eigen::Matrix3d(R_v_b_true.transpose() * R_v_b));  // Exp(mu) = R_b_v,true R_v_b
    const Eigen::Vector3d sigma = filter.calibrationCovariance().diagonal().segment<3>(layout.mounting).cwiseSqrt();
    const Eigen::Vector3d rpy = eulerFromDcm(R_v_b) * units::kRadToDeg;
    std::printf("seed %llu: mounting rpy [%.3f %.3f %.3f] deg (true [0.5 2 -3]); error mu [%+.3f %+.3f %+.3f] deg, "
                "sigma [%.3f %.3f %.3f] deg\n",
                static_cast<unsigned long long>(seed), rpy.x(), rpy.y(), rpy.z(), mu.x() * units::kRadToDeg,
                mu.y() * units::kRadToDeg, mu.z() * units::kRadToDeg, sigma.x() * units::kRadToDeg,
                sigma.y() * units::kRadToDeg, sigma.z() * units::kRadToDeg);
    for (int k = 1; k < 3; ++k) {
      EXPECT_LE(std::abs(mu[k]), 3.0 * sigma[k]) << "seed " << seed << " axis " << k;
      EXPECT_LT(sigma[k], 0.1 * o.calibrate.mounting_std) << "seed " << seed << " axis " << k;  // measured
    }
    EXPECT_GT(sigma.x(), 0.5 * o.calibrate.mounting_std) << "the roll is not seen by the NHC at the IMU";
  }
}

}  // namespace
}  // namespace tandem::ekf
