#include "tandem/imu/imu_model.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tandem/core/units.h"

namespace tandem::imu {
namespace {

TEST(Presets, GradesAreOrderedAndInSi) {
  const ImuErrorModel consumer = errorModelPreset(ImuGrade::kConsumer);
  const ImuErrorModel automotive = errorModelPreset(ImuGrade::kAutomotive);
  const ImuErrorModel tactical = errorModelPreset(ImuGrade::kTactical);
  EXPECT_GT(consumer.arw.x(), automotive.arw.x());
  EXPECT_GT(automotive.arw.x(), tactical.arw.x());
  EXPECT_GT(consumer.gyro_turn_on_std.x(), automotive.gyro_turn_on_std.x());
  EXPECT_GT(automotive.gyro_turn_on_std.x(), tactical.gyro_turn_on_std.x());
  // LN-200 class: 1 deg/h turn-on bias, 0.07 deg/sqrt(h) ARW, in SI.
  EXPECT_NEAR(tactical.gyro_turn_on_std.x(), 1.0 * units::kDegPerHourToRadPerSec, 1e-15);
  EXPECT_NEAR(tactical.arw.x(), 0.07 * units::kDegToRad / 60.0, 1e-15);
}

TEST(Presets, NoiseModelPriorFromTurnOnDriftFromInstabilityAndRandomWalk) {
  for (ImuGrade g : {ImuGrade::kConsumer, ImuGrade::kAutomotive, ImuGrade::kTactical}) {
    const ImuErrorModel m = errorModelPreset(g);
    const ImuNoise n = noisePreset(g);
    // Prior: turn-on bias and instability together.
    ASSERT_TRUE(n.gyro_bias_initial_std && n.accel_bias_initial_std);
    EXPECT_NEAR(initialSensorStd(n)[0], std::hypot(m.gyro_turn_on_std.x(), m.gyro_gm_std.x()), 1e-18);
    EXPECT_NEAR(initialSensorStd(n)[5], std::hypot(m.accel_turn_on_std.z(), m.accel_gm_std.z()), 1e-15);
    EXPECT_DOUBLE_EQ(initialSensorStd(n)[6], m.gyro_scale_std.x());  // scale factors: constants, small drift
    EXPECT_DOUBLE_EQ(n.gyro_scale_std.x(), 0.1 * m.gyro_scale_std.x());
    // Drift: the Gauss-Markov driving density 2 s^2 / tau equals the truth's short-term drift density.
    EXPECT_DOUBLE_EQ(n.corr_time, std::max(m.gm_corr_time, 36000.0));
    const double q_model = 2.0 * n.gyro_bias_std.y() * n.gyro_bias_std.y() / n.corr_time;
    const double q_truth = 2.0 * m.gyro_gm_std.y() * m.gyro_gm_std.y() / m.gm_corr_time + m.gyro_rrw.y() * m.gyro_rrw.y();
    EXPECT_NEAR(q_model / q_truth, 1.0, 1e-12);
  }
  // Without an explicit initial std the prior is the Gauss-Markov std.
  ImuNoise plain;
  EXPECT_EQ(initialSensorStd(plain).segment<3>(3), plain.accel_bias_std);
}

TEST(Presets, NamesRoundTrip) {
  for (ImuGrade g : {ImuGrade::kConsumer, ImuGrade::kAutomotive, ImuGrade::kTactical}) {
    EXPECT_EQ(gradeFromString(gradeName(g)), g);
  }
  EXPECT_FALSE(gradeFromString("navigation").has_value());
}

}  // namespace
}  // namespace tandem::imu
