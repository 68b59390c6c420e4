// The calibration-log generators: exact increments (noise-free logs against
// closed forms) and the flicker bank's design (its Allan deviation is flat at
// 0.664 B, from the exact Gauss-Markov Allan variance).
#include "tandem/sim/calibration_logs.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tandem/calib/allan_fit.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::sim {
namespace {

using units::degToRad;

TEST(CalibrationLogs, StaticLogIsEarthRateAndGravityExactly) {
  StaticLogOptions o;
  o.duration_s = 10.0;
  o.common.site.lat = degToRad(30.5);
  o.common.site.h = 120.0;
  o.rpy = Eigen::Vector3d(0.2, -0.4, 2.0);
  const CalibrationLog log = staticLog(o);
  ASSERT_EQ(log.measured.size(), 2000u);
  const Eigen::Matrix3d R_b_n = dcmFromEuler(o.rpy).transpose();
  const Eigen::Vector3d w = R_b_n * geodesy::earthRateNed(o.common.site.lat);
  const Eigen::Vector3d f = -R_b_n * geodesy::normalGravityNed(o.common.site.lat, o.common.site.h);
  for (const imu::ImuSample& s : log.measured) {
    EXPECT_LT((s.dtheta_b / s.dt - w).norm(), 1e-13 * w.norm());  // rounding
    EXPECT_LT((s.dv_b / s.dt - f).norm(), 1e-13 * f.norm());
  }
  EXPECT_EQ(log.measured.front().t, o.common.start.plusNanoseconds(5000000));
}

// A table turning about the vertical sensor z axis: the z gyro integrates the
// commanded angle plus the vertical Earth rate; x and y see the horizontal
// Earth rate turned by the table; the accelerometers see gravity on z only.
TEST(CalibrationLogs, RateTableIntegratesTheTableAngleExactly) {
  RateTableLogOptions o;
  o.axes = {2};
  o.rates = {degToRad(100.0), degToRad(-30.0)};
  o.common.site.lat = degToRad(45.0);
  const CalibrationLog log = rateTableLog(o);
  double theta_z = 0.0;
  double t_total = 0.0;
  Eigen::Vector3d horizontal = Eigen::Vector3d::Zero();
  for (const imu::ImuSample& s : log.measured) {
    theta_z += s.dtheta_b.z();
    t_total += s.dt;
    horizontal += s.dtheta_b;
    EXPECT_NEAR(s.dv_b.z() / s.dt, -geodesy::normalGravityNed(o.common.site.lat, 0.0).z(), 1e-9);
    EXPECT_LT(std::hypot(s.dv_b.x(), s.dv_b.y()), 1e-12);
  }
  // Table: lead 10, ramp 2 to 100 deg/s, 58 at 100, ramp 2 to -30, 58 at -30, ramp 2 to 0, lead 10.
  const double table =
      degToRad(0.5 * 100 * 2 + 100 * 58 + 0.5 * (100 - 30) * 2 - 30 * 58 + 0.5 * -30 * 2);
  const double earth_down = -geodesy::kEarthRate * std::sin(o.common.site.lat) * t_total;
  EXPECT_NEAR(theta_z, table + earth_down, 1e-9);
  EXPECT_EQ(log.segments.size(), 7u);
  EXPECT_TRUE(log.segments[2].steady);
  EXPECT_EQ(log.segments[2].rate, degToRad(100.0));
}

TEST(CalibrationLogs, SixPositionsPutEachAxisUpAndDown) {
  const std::vector<Eigen::Matrix3d> six = sixPositionAttitudes(0.3);
  ASSERT_EQ(six.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR((six[k] * six[k].transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(six[k].determinant(), 1.0, 1e-15);
    const Eigen::Vector3d up_b = six[k].transpose() * Eigen::Vector3d(0, 0, -1);
    EXPECT_NEAR(up_b[k / 2], k % 2 == 0 ? 1.0 : -1.0, 1e-15);
  }
  MultiPositionLogOptions o;
  o.attitudes = six;
  const CalibrationLog log = multiPositionLog(o);
  ASSERT_EQ(log.segments.size(), 11u);  // 6 holds, 5 transitions
  EXPECT_EQ(log.segments[0].label, "xup");
  EXPECT_EQ(log.segments[10].label, "zdown");
  // The last hold's specific force is gravity along -z (z down): exact after
  // the five constant-rate transitions.
  const imu::ImuSample& s = log.measured.back();
  EXPECT_NEAR(s.dv_b.z() / s.dt, -geodesy::normalGravityNed(o.common.site.lat, 0.0).z(), 1e-9);
}

// The flicker bank's Allan deviation, from the exact Gauss-Markov Allan
// variance q^2 T^2/tau^2 (2 tau/T - 3 + 4 e^{-tau/T} - e^{-2 tau/T}) summed
// over the components: within 5 % of 0.664 B for tau in [10 tau_lo, tau_hi/10].
TEST(CalibrationLogs, FlickerBankIsFlatAtTheBiasInstabilityFloor) {
  const double tau_lo = 1.0, tau_hi = 1e5;
  const double q2 = std::log(2.0) / units::kPi;  // B = 1
  for (double tau = 10 * tau_lo; tau <= tau_hi / 10; tau *= 1.5) {
    double var = 0.0;
    for (double T = tau_lo; T <= tau_hi * (1 + 1e-12); T *= 2.0) {
      const double x = tau / T;
      var += q2 / (x * x) * (2 * x - 3 + 4 * std::exp(-x) - std::exp(-2 * x));
    }
    EXPECT_NEAR(std::sqrt(var) / calib::kBiasInstabilityFactor, 1.0, 0.05) << tau;
  }
}

TEST(CalibrationLogs, SameSeedSameLogOtherSeedOtherLog) {
  StaticLogOptions o;
  o.duration_s = 5.0;
  o.common.errors.model = imu::errorModelPreset(imu::ImuGrade::kLegacyConsumer);
  o.common.errors.flicker.gyro.setConstant(1e-4);
  const CalibrationLog a = staticLog(o), b = staticLog(o);
  o.common.errors.seed = 2;
  const CalibrationLog c = staticLog(o);
  for (std::size_t k = 0; k < a.measured.size(); ++k) {
    ASSERT_EQ(a.measured[k].dtheta_b, b.measured[k].dtheta_b);
    ASSERT_EQ(a.measured[k].dv_b, b.measured[k].dv_b);
  }
  EXPECT_NE(a.measured[10].dtheta_b, c.measured[10].dtheta_b);
}

// The recorded mean bias: the given turn-on bias (to rounding) without in-run terms;
// with them, the mean of the measured-minus-exact increments (noise-free
// otherwise) over the log.
TEST(CalibrationLogs, MeanBiasIsTheInjectedBiasAveragedOverTheLog) {
  StaticLogOptions o;
  o.duration_s = 20.0;
  o.common.errors.model.gyro_bias = Eigen::Vector3d(1e-4, -2e-4, 3e-4);
  o.common.errors.model.accel_bias = Eigen::Vector3d(0.01, -0.02, 0.03);
  const CalibrationLog constant = staticLog(o);
  EXPECT_LT((constant.gyro_bias_mean - *o.common.errors.model.gyro_bias).norm(), 1e-15);  // sums
  EXPECT_LT((constant.accel_bias_mean - *o.common.errors.model.accel_bias).norm(), 1e-13);
  o.common.errors.model.gyro_gm_std.setConstant(1e-4);
  o.common.errors.model.gm_corr_time = 5.0;
  o.common.errors.flicker.accel.setConstant(1e-3);
  const CalibrationLog drifting = staticLog(o);
  StaticLogOptions exact_options = o;
  exact_options.common.errors = CalibrationErrors{};
  const CalibrationLog exact = staticLog(exact_options);
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < exact.measured.size(); ++k) {
    const imu::ImuSample& m = drifting.measured[k];
    gyro += (m.dtheta_b - exact.measured[k].dtheta_b) / m.dt;
    accel += (m.dv_b - exact.measured[k].dv_b) / m.dt;
  }
  const double n = static_cast<double>(exact.measured.size());
  EXPECT_LT((gyro / n - drifting.gyro_bias_mean).norm(), 1e-12);
  EXPECT_LT((accel / n - drifting.accel_bias_mean).norm(), 1e-10);
  EXPECT_GT((drifting.gyro_bias_mean - *o.common.errors.model.gyro_bias).norm(), 1e-6);
}

}  // namespace
}  // namespace tandem::sim
