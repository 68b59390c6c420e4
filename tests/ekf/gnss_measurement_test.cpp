// Measurement Jacobians against numerical differences through the same (+).
#include "tandem/ekf/gnss_measurement.h"

#include <gtest/gtest.h>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/ekf/ekf.h"
#include "tandem/geodesy/earth.h"

namespace tandem::ekf {
namespace {

using units::degToRad;

// A GNSS epoch a few metres and m/s away from the state (position and velocity).
GnssEpoch epochNear(const NavState& nav) {
  GnssEpoch epoch;
  epoch.p_llh = geodesy::llhPlusNed(nav.p_llh, Eigen::Vector3d(3.0, -2.0, 1.0));
  epoch.pos_std_n = Eigen::Vector3d(0.1, 0.1, 0.2);
  epoch.has_velocity = true;
  epoch.v_n = Eigen::Vector3d(8.0, 5.5, 0.0);
  epoch.vel_std_n = Eigen::Vector3d(0.05, 0.05, 0.1);
  return epoch;
}

TEST(GnssMeasurement, JacobiansMatchNumericalDifferences) {
  FullState s;
  s.nav.p_llh = Eigen::Vector3d(degToRad(51.1), degToRad(-114.4), 1100.0);
  s.nav.v_eb_n = Eigen::Vector3d(8.5, 5.1, -0.4);
  s.nav.q_n_b = quatFromEuler(Eigen::Vector3d(degToRad(-0.3), degToRad(2.5), degToRad(30.9)));
  const Eigen::Vector3d lever(1.72, 0.30, -1.49);  // the lever arm of data/scenarios/drive_mems.yaml
  const Eigen::Vector3d w_raw(0.05, -0.1, 0.4);     // measured body rate [rad/s]
  const GnssEpoch epoch = epochNear(s.nav);

  // The measurement is a function of the true state: z(x) = meas - h(x), and
  // with w_true = (w_raw - b) / (1 + s) the sensor errors enter through the rate.
  const auto innovation = [&](const FullState& x) {
    const Eigen::Vector3d w = (w_raw - x.sensors.gyro_bias).cwiseQuotient(Eigen::Vector3d::Ones() + x.sensors.gyro_scale);
    return gnssMeasurement(x.nav, w, lever, epoch, true, 1.0).z;
  };
  const Measurement m = gnssMeasurement(s.nav, w_raw, lever, epoch, true, 1.0);
  ASSERT_EQ(m.z.size(), 6);
  for (int i = 0; i < kStateDim; ++i) {
    StateVector dx = StateVector::Zero();
    // Attitude steps large enough that lat/lon round-off (1e-16 rad ~ 1 nm) stays below 1e-6 relative.
    const double eps = (i < 9) ? 1e-3 : 1e-6;
    dx[i] = eps;
    const MeasVector numeric = -(innovation(applyCorrection(s, dx)) - innovation(applyCorrection(s, -dx))) / (2 * eps);
    EXPECT_LT((numeric - m.H.col(i)).norm(), 1e-6 * (1.0 + numeric.norm())) << "column " << i << "\nnumeric "
                                                                            << numeric.transpose() << "\nH       "
                                                                            << m.H.col(i).transpose();
  }
  EXPECT_NEAR(m.R(0, 0), 0.01, 1e-15);
  EXPECT_NEAR(m.R(5, 5), 0.01, 1e-15);
}

// The calibration columns (time offset, lever arm) and, with a non-zero shift of the model, the
// navigation columns against numerical differences of z in the calibration values and the state.
TEST(GnssMeasurement, CalibrationColumnsMatchNumericalDifferences) {
  FullState s;
  s.nav.p_llh = Eigen::Vector3d(degToRad(51.1), degToRad(-114.4), 1100.0);
  s.nav.v_eb_n = Eigen::Vector3d(8.5, 5.1, -0.4);
  s.nav.q_n_b = quatFromEuler(Eigen::Vector3d(degToRad(-0.3), degToRad(2.5), degToRad(30.9)));
  const Eigen::Vector3d lever(1.72, 0.30, -1.49), w(0.05, -0.1, 0.4);
  const GnssEpoch epoch = epochNear(s.nav);
  CalibrationStateOptions options;
  options.time_offset = true;
  options.lever_arm = true;
  GnssCalibrationTerms cal;
  cal.layout = calibrationLayout(options);
  ASSERT_EQ(cal.layout.dim, 4);
  cal.a_n = Eigen::Vector3d(1.5, -0.8, 0.1);
  for (const double delta : {0.0, 0.12}) {
    cal.delta = delta;
    const auto z = [&](const NavState& nav, double d, const Eigen::Vector3d& l) {
      GnssCalibrationTerms c = cal;
      c.delta = d;
      return gnssMeasurement(nav, w, l, epoch, true, 1.0, Eigen::Vector3d::Zero(), &c).z;
    };
    const Measurement m = gnssMeasurement(s.nav, w, lever, epoch, true, 1.0, Eigen::Vector3d::Zero(), &cal);
    ASSERT_EQ(m.Hc.rows(), 6);
    ASSERT_EQ(m.Hc.cols(), 4);
    // Steps large enough that lat/lon round-off (1e-16 rad ~ 1 nm) stays below 1e-6 relative; z is linear in both.
    const double eps = 1e-3;
    const MeasVector numeric_delta = -(z(s.nav, delta + eps, lever) - z(s.nav, delta - eps, lever)) / (2 * eps);
    EXPECT_LT((numeric_delta - m.Hc.col(0)).norm(), 1e-6 * (1.0 + numeric_delta.norm())) << "delta " << delta;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dl = Eigen::Vector3d::Unit(k) * eps;
      const MeasVector numeric = -(z(s.nav, delta, lever + dl) - z(s.nav, delta, lever - dl)) / (2 * eps);
      EXPECT_LT((numeric - m.Hc.col(1 + k)).norm(), 1e-6 * (1.0 + numeric.norm())) << "lever " << k;
    }
    for (int i = 0; i < kNavDim; ++i) {
      StateVector dx = StateVector::Zero();
      const double step = 1e-3;
      dx[i] = step;
      const MeasVector numeric =
          -(z(applyCorrection(s, dx).nav, delta, lever) - z(applyCorrection(s, -dx).nav, delta, lever)) / (2 * step);
      EXPECT_LT((numeric - m.H.col(i)).norm(), 1e-6 * (1.0 + numeric.norm())) << "column " << i << " delta " << delta;
    }
  }
  // No shift: the plain measurement, bit for bit, with the calibration columns beside it.
  cal.delta = 0.0;
  const Measurement plain = gnssMeasurement(s.nav, w, lever, epoch, true, 1.0);
  const Measurement with = gnssMeasurement(s.nav, w, lever, epoch, true, 1.0, Eigen::Vector3d::Zero(), &cal);
  EXPECT_EQ(plain.z, with.z);
  EXPECT_EQ(plain.H, with.H);
  EXPECT_EQ(plain.R, with.R);
  EXPECT_EQ(plain.Hc.size(), 0);
}

TEST(GnssMeasurement, PositionOnlyWithoutVelocity) {
  FullState s;
  s.nav.p_llh = Eigen::Vector3d(0.5, 0.5, 0.0);
  GnssEpoch epoch;
  epoch.p_llh = s.nav.p_llh;
  epoch.pos_std_n = Eigen::Vector3d::Ones();
  epoch.has_velocity = true;
  EXPECT_EQ(gnssMeasurement(s.nav, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), epoch, false, 1.0).z.size(), 3);
  // Quality inflation scales the std.
  EXPECT_NEAR(gnssMeasurement(s.nav, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), epoch, false, 3.0).R(0, 0),
              9.0, 1e-12);
}

TEST(NonHolonomic, JacobianMatchesNumericalDifferences) {
  FullState s;
  s.nav.p_llh = Eigen::Vector3d(degToRad(40.0), degToRad(-105.0), 1600.0);
  s.nav.v_eb_n = Eigen::Vector3d(8.0, -6.0, 0.3);
  s.nav.q_n_b = quatFromEuler(Eigen::Vector3d(degToRad(2.0), degToRad(-3.0), degToRad(-40.0)));
  const Eigen::Vector2d nhc_std(0.1, 0.3);  // lateral, vertical
  // The constraint at a point 1.5 m ahead of and 0.8 m below the IMU, turning at (0.05, -0.1, 0.3) rad/s.
  const Eigen::Vector3d p_b_c_b(1.5, 0.2, 0.8), w_raw(0.05, -0.1, 0.3);
  const auto nhc = [&](const FullState& x) {
    const Eigen::Vector3d w = (w_raw - x.sensors.gyro_bias)
                                  .cwiseQuotient(Eigen::Vector3d::Ones() + x.sensors.gyro_scale);
    return nonHolonomicMeasurement(x.nav, nhc_std, p_b_c_b, w);
  };
  const Measurement m = nhc(s);
  ASSERT_EQ(m.z.size(), 2);
  for (int i = 0; i < kStateDim; ++i) {
    StateVector dx = StateVector::Zero();
    dx[i] = 1e-6;
    const MeasVector numeric = -(nhc(applyCorrection(s, dx)).z - nhc(applyCorrection(s, -dx)).z) / 2e-6;
    EXPECT_LT((numeric - m.H.col(i)).norm(), 1e-6 * (1.0 + numeric.norm())) << "column " << i;
  }
  EXPECT_GT((m.H.block<2, 3>(0, kBg).norm()), 0.1);  // the lever arm makes the gyro errors observable
  // Mounted 1/3/5 deg (roll, pitch, yaw) in the vehicle: the same check.
  const Eigen::Matrix3d R_v_b =
      quatFromEuler(Eigen::Vector3d(degToRad(1.0), degToRad(3.0), degToRad(5.0))).toRotationMatrix().transpose();
  const auto mounted = [&](const FullState& x) {
    const Eigen::Vector3d w = (w_raw - x.sensors.gyro_bias)
                                  .cwiseQuotient(Eigen::Vector3d::Ones() + x.sensors.gyro_scale);
    return nonHolonomicMeasurement(x.nav, nhc_std, p_b_c_b, w, Eigen::Vector3d::Zero(), R_v_b);
  };
  const Measurement mm = mounted(s);
  for (int i = 0; i < kStateDim; ++i) {
    StateVector dx = StateVector::Zero();
    dx[i] = 1e-6;
    const MeasVector numeric = -(mounted(applyCorrection(s, dx)).z - mounted(applyCorrection(s, -dx)).z) / 2e-6;
    EXPECT_LT((numeric - mm.H.col(i)).norm(), 1e-6 * (1.0 + numeric.norm())) << "mounted, column " << i;
  }
  // 5 deg of yaw mounting at ~10 m/s forward: ~0.9 m/s of apparent lateral velocity.
  EXPECT_GT(std::abs(mm.z[0] - m.z[0]), 0.5);
  // The mounting state's columns: h(R_v_b (+) mu) against d h / d mu (calibration_states.h's (+)).
  CalibrationStateOptions o;
  o.mounting = true;
  const CalibrationLayout layout = calibrationLayout(o);
  const Eigen::Matrix<double, 2, 3> J = nonHolonomicMountingJacobian(s.nav, p_b_c_b, w_raw, R_v_b);
  for (int k = 0; k < 3; ++k) {
    CalVector dc = CalVector::Zero(layout.dim);
    dc[layout.mounting + k] = 1e-6;
    CalibrationValues v;
    v.R_v_b = R_v_b;
    const Eigen::Matrix3d plus = applyCalibrationCorrection(v, layout, dc).R_v_b;
    const Eigen::Matrix3d minus = applyCalibrationCorrection(v, layout, -dc).R_v_b;
    const auto h = [&](const Eigen::Matrix3d& M) {
      return Eigen::Vector2d(-nonHolonomicMeasurement(s.nav, nhc_std, p_b_c_b, w_raw, Eigen::Vector3d::Zero(), M).z);
    };
    const Eigen::Vector2d numeric = (h(plus) - h(minus)) / 2e-6;
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-6 * (1.0 + numeric.norm())) << "mounting " << k;
  }
  EXPECT_NEAR(m.R(0, 0), 0.01, 1e-15);  // lateral
  EXPECT_NEAR(m.R(1, 1), 0.09, 1e-15);  // vertical
  // Without a lever arm: the IMU's own velocity.
  const Measurement at_imu = nonHolonomicMeasurement(s.nav, nhc_std);
  EXPECT_EQ((at_imu.H.block<2, 3>(0, kBg).norm() + at_imu.H.block<2, 3>(0, kSg).norm()), 0.0);
  EXPECT_NEAR(at_imu.z.norm(), (s.nav.q_n_b.inverse() * s.nav.v_eb_n).tail<2>().norm(), 1e-12);
}

TEST(StaticUpdates, ZeroRateJacobianMatchesNumericalDifferences) {
  FullState s;
  s.nav.p_llh = Eigen::Vector3d(degToRad(40.0), degToRad(-105.0), 1600.0);
  s.nav.q_n_b = quatFromEuler(Eigen::Vector3d(degToRad(2.0), degToRad(-3.0), degToRad(-40.0)));
  s.sensors.gyro_bias = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  s.sensors.gyro_scale = Eigen::Vector3d(1e-3, 2e-3, -1e-3);
  const Eigen::Vector3d w_raw(0.01, -0.02, 0.03);
  const auto z = [&](const FullState& x) {
    const Eigen::Vector3d w = (w_raw - x.sensors.gyro_bias).cwiseQuotient(Eigen::Vector3d::Ones() + x.sensors.gyro_scale);
    return zeroRateMeasurement(x.nav, w, 1e-4).z;
  };
  const Eigen::Vector3d w_hat = (w_raw - s.sensors.gyro_bias).cwiseQuotient(Eigen::Vector3d::Ones() + s.sensors.gyro_scale);
  const Measurement m = zeroRateMeasurement(s.nav, w_hat, 1e-4);
  for (int i = 0; i < kStateDim; ++i) {
    StateVector dx = StateVector::Zero();
    dx[i] = 1e-6;
    const MeasVector numeric = -(z(applyCorrection(s, dx)) - z(applyCorrection(s, -dx))) / 2e-6;
    // The filter's sensor model is first order in the scale factor: dw = -(db + diag(w) ds),
    // where the exact derivative carries 1 / (1 + s) (s = 1e-3..2e-3 here, as in F).
    EXPECT_LT((numeric - m.H.col(i)).norm(), 3e-3 * numeric.norm() + 1e-9) << "column " << i;
  }
  const Measurement zv = zeroVelocityMeasurement(s.nav, 0.02);
  EXPECT_TRUE((zv.H.block<3, 3>(0, kVel) - Eigen::Matrix3d::Identity()).isZero());
  EXPECT_NEAR(zv.R(2, 2), 4e-4, 1e-15);
}

}  // namespace
}  // namespace tandem::ekf
