// Multi-position calibration on simulated six-position (and 12-attitude)
// tests with known errors, fixed seeds: exact at zero noise, accelerometer
// bias within 1 mg and scale within 500 ppm with noise, honest uncertainties,
// Earth rate removed from the gyro biases, clear errors for bad positions.
#include "tandem/calib/multi_position.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/sim/calibration_logs.h"
#include "tandem/sim/random.h"

namespace tandem::calib {
namespace {

namespace u = units;
using u::degToRad;

const Eigen::Vector3d kAccelBias(0.02, -0.035, 0.05);  // m/s^2 (2-5 mg)
const Eigen::Vector3d kAccelScale(2500e-6, -1800e-6, 3200e-6);
const Eigen::Vector3d kGyroBias = Eigen::Vector3d(400.0, -700.0, 250.0) * u::kDegPerHourToRadPerSec;

Eigen::Matrix3d accelMisalignment() {
  Eigen::Matrix3d m;
  m << 0, 1.1e-3, -0.7e-3, 0.9e-3, 0, 1.6e-3, -1.3e-3, 0.4e-3, 0;
  return m;
}

enum class Noise { kNone, kConsumerWhite, kConsumerFull, kAutomotiveFull };

sim::MultiPositionLogOptions positionOptions(Noise noise, std::uint64_t seed) {
  sim::MultiPositionLogOptions o;
  o.common.rate_hz = 100.0;
  o.common.site.lat = degToRad(47.4);
  o.common.site.h = 500.0;
  o.common.errors.seed = seed;
  imu::ImuErrorModel& m = o.common.errors.model;
  if (noise == Noise::kConsumerWhite || noise == Noise::kConsumerFull) {
    m = imu::errorModelPreset(imu::ImuGrade::kLegacyConsumer);
  } else if (noise == Noise::kAutomotiveFull) {
    m = imu::errorModelPreset(imu::ImuGrade::kAutomotive);
  }
  if (noise == Noise::kConsumerWhite) {
    m.gyro_gm_std.setZero();
    m.accel_gm_std.setZero();
  }
  m.accel_bias = kAccelBias;
  m.accel_scale = kAccelScale;
  m.accel_misalignment = accelMisalignment();
  m.gyro_bias = kGyroBias;
  m.gyro_scale = Eigen::Vector3d::Zero();
  m.gyro_misalignment = Eigen::Matrix3d::Zero();
  return o;
}

MultiPositionOptions fitOptions() {
  MultiPositionOptions o;
  o.lat = degToRad(47.4);
  o.h = 500.0;
  return o;
}

const char* kSix = "xup,xdown,yup,ydown,zup,zdown";

struct Errors {
  double bias_mg = 0.0, scale_ppm = 0.0, misalignment_mrad = 0.0;
  double bias_sigmas = 0.0, scale_sigmas = 0.0;
};

Errors errorsOf(const MultiPositionResult& r) {
  Errors e;
  for (int i = 0; i < 3; ++i) {
    const double db = r.accel_bias[i] - kAccelBias[i];
    const double ds = r.accel_scale[i] - kAccelScale[i];
    e.bias_mg = std::max(e.bias_mg, std::abs(db) / u::kMilliGToMPerSec2);
    e.scale_ppm = std::max(e.scale_ppm, std::abs(ds) / u::kPpm);
    e.bias_sigmas = std::max(e.bias_sigmas, std::abs(db) / r.accel_bias_std[i]);
    e.scale_sigmas = std::max(e.scale_sigmas, std::abs(ds) / r.accel_scale_std[i]);
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        e.misalignment_mrad =
            std::max(e.misalignment_mrad,
                     std::abs(r.accel_misalignment(i, j) - accelMisalignment()(i, j)) * 1e3);
      }
    }
  }
  return e;
}

TEST(MultiPosition, NoiseFreeSixPositionsGiveTheInjectedErrors) {
  const sim::CalibrationLog log = sim::multiPositionLog(positionOptions(Noise::kNone, 1));
  const MultiPositionResult r =
      calibrateMultiPosition(log.measured, parsePositionSpec(kSix).value(), fitOptions()).value();
  ASSERT_EQ(r.segments.size(), 6u);
  const Errors e = errorsOf(r);
  // Only the north component of gravity at 500 m (4e-6 m/s^2, on a horizontal
  // axis of unknown heading) is not in the axis-token model.
  EXPECT_LT(e.bias_mg, 1e-3);
  EXPECT_LT(e.scale_ppm, 1.0);  // 4e-6 / g = 0.4 ppm
  EXPECT_LT(e.misalignment_mrad, 1e-3);
  // Each gyro is vertical in two positions: Earth rate removed exactly there.
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r.gyro_earth_removed[i]);
    EXPECT_NEAR(r.gyro_bias[i], kGyroBias[i], 1e-3 * u::kDegPerHourToRadPerSec);
  }
}

// Consumer-grade white noise and random walk (VRW 0.12 m/s/sqrt(h), 20 ug/sqrt(s)),
// and the whole automotive preset: bias within 1 mg, scale within 500 ppm.
TEST(MultiPosition, ConsumerNoiseBiasWithinOneMgAndScaleWithinFiveHundredPpm) {
  for (Noise noise : {Noise::kConsumerWhite, Noise::kAutomotiveFull}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const sim::CalibrationLog log = sim::multiPositionLog(positionOptions(noise, seed));
      const MultiPositionResult r =
          calibrateMultiPosition(log.measured, parsePositionSpec(kSix).value(), fitOptions())
              .value();
      const Errors e = errorsOf(r);
      std::printf(
          "[figure] six-position %s seed %d: accel bias error %.3f mg, scale %.0f ppm, "
          "misalignment %.3f mrad\n",
          noise == Noise::kConsumerWhite ? "consumer white+RW" : "automotive preset",
          static_cast<int>(seed), e.bias_mg, e.scale_ppm, e.misalignment_mrad);
      EXPECT_LT(e.bias_mg, 1.0);
      EXPECT_LT(e.scale_ppm, 500.0);
      EXPECT_LT(e.misalignment_mrad, 0.5);
    }
  }
}

// White noise only: the stated sigmas are honest (rms of the normalized
// errors over 40 seeds x 3 axes within the 99 % chi-square band 0.82-1.16).
TEST(MultiPosition, StatedUncertaintyIsHonestForWhiteNoise) {
  double sum_bias = 0.0, sum_scale = 0.0, sum_gyro = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    sim::MultiPositionLogOptions o = positionOptions(Noise::kConsumerWhite, 200 + seed);
    o.common.errors.model.accel_rrw.setZero();
    o.common.errors.model.gyro_rrw.setZero();
    const sim::CalibrationLog log = sim::multiPositionLog(o);
    const MultiPositionResult r =
        calibrateMultiPosition(log.measured, parsePositionSpec(kSix).value(), fitOptions()).value();
    for (int i = 0; i < 3; ++i, ++n) {
      sum_bias += std::pow((r.accel_bias[i] - kAccelBias[i]) / r.accel_bias_std[i], 2);
      sum_scale += std::pow((r.accel_scale[i] - kAccelScale[i]) / r.accel_scale_std[i], 2);
      sum_gyro += std::pow((r.gyro_bias[i] - kGyroBias[i]) / r.gyro_bias_std[i], 2);
    }
  }
  const double rms_bias = std::sqrt(sum_bias / n), rms_scale = std::sqrt(sum_scale / n);
  const double rms_gyro = std::sqrt(sum_gyro / n);
  std::printf(
      "[figure] six-position over 40 seeds: rms normalized error accel bias %.2f, scale %.2f, "
      "gyro bias %.2f\n",
      rms_bias, rms_scale, rms_gyro);
  for (double rms : {rms_bias, rms_scale, rms_gyro}) {
    EXPECT_GT(rms, 0.82);
    EXPECT_LT(rms, 1.16);
  }
}

// The consumer preset's 2 mg Gauss-Markov accelerometer bias (T = 300 s):
// its current value is part of the true bias during the test (the error
// below is against the turn-on bias alone), and it drifts between positions
// by ~1 mg, so the scale factor is only good to ~1000 ppm (drift / 2 g). The
// white-noise sigmas understate that: with 2 spare equations per axis the fit
// sees little of a drift. Documented (docs/calibration.md), and shown here.
TEST(MultiPosition, DriftingBiasLimitsTheTest) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const sim::CalibrationLog log =
        sim::multiPositionLog(positionOptions(Noise::kConsumerFull, seed));
    const MultiPositionResult r =
        calibrateMultiPosition(log.measured, parsePositionSpec(kSix).value(), fitOptions()).value();
    const Errors e = errorsOf(r);
    std::printf(
        "[figure] six-position consumer with 2 mg GM drift seed %d: accel bias error %.3f mg "
        "(%.1f stated sigma), scale %.0f ppm (%.1f sigma)\n",
        static_cast<int>(seed), e.bias_mg, e.bias_sigmas, e.scale_ppm, e.scale_sigmas);
    EXPECT_LT(e.bias_mg, 2.0 * 2.0);  // within twice the instability
  }
}

TEST(MultiPosition, DetectedAndTimedPositionsAgree) {
  const sim::MultiPositionLogOptions o = positionOptions(Noise::kConsumerWhite, 4);
  const sim::CalibrationLog log = sim::multiPositionLog(o);
  // Timed: first position 30 s, then each 5 s transition + 30 s hold (settle 2 s > transition? no:
  // the DURATION items start with their transition, dropped by skip items here).
  const std::string timed =
      "xup:0:30,xdown:35:65,yup:70:100,ydown:105:135,zup:140:170,zdown:175:205";
  const MultiPositionResult a =
      calibrateMultiPosition(log.measured, parsePositionSpec(timed).value(), fitOptions()).value();
  const MultiPositionResult b =
      calibrateMultiPosition(log.measured, parsePositionSpec(kSix).value(), fitOptions()).value();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.accel_bias[i], b.accel_bias[i], 3.0 * a.accel_bias_std[i]);
    EXPECT_NEAR(a.accel_scale[i], b.accel_scale[i], 3.0 * a.accel_scale_std[i]);
  }
}

// Twelve general attitudes given as R/P/Y: the full attitude is known, so the
// Earth rate comes off every gyro in every position.
TEST(MultiPosition, GeneralAttitudesRemoveTheEarthRateFromEveryGyro) {
  sim::MultiPositionLogOptions o = positionOptions(Noise::kConsumerWhite, 5);
  o.attitudes.clear();
  std::string spec;
  sim::RandomSource random(17, sim::RandomStream::kImu);
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d rpy_deg(360.0 * random.uniform() - 180.0, 160.0 * random.uniform() - 80.0,
                                  360.0 * random.uniform() - 180.0);
    o.attitudes.push_back(dcmFromEuler(rpy_deg * u::kDegToRad));
    char item[96];
    std::snprintf(item, sizeof(item), "%s%.17g/%.17g/%.17g", k == 0 ? "" : ",", rpy_deg.x(),
                  rpy_deg.y(), rpy_deg.z());
    spec += item;
  }
  const sim::CalibrationLog log = sim::multiPositionLog(o);
  const MultiPositionResult r =
      calibrateMultiPosition(log.measured, parsePositionSpec(spec).value(), fitOptions()).value();
  ASSERT_EQ(r.segments.size(), 12u);
  const Errors e = errorsOf(r);
  EXPECT_LT(e.bias_mg, 1.0);
  EXPECT_LT(e.scale_ppm, 500.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r.gyro_earth_removed[i]);
    EXPECT_NEAR(r.gyro_bias[i], kGyroBias[i], 3.5 * r.gyro_bias_std[i]) << i;
  }
}

TEST(MultiPosition, BadPositionsAreClearErrors) {
  EXPECT_NE(parsePositionSpec("xup,sideways").error().message.find("item 2 \"sideways\""),
            std::string::npos);
  EXPECT_NE(parsePositionSpec("10/20").error().message.find("ROLL/PITCH/YAW"), std::string::npos);
  EXPECT_NE(parsePositionSpec("xup:30,ydown").error().message.find("every item has a time"),
            std::string::npos);
  const sim::CalibrationLog log = sim::multiPositionLog(positionOptions(Noise::kNone, 1));
  const MultiPositionOptions o = fitOptions();
  auto count = calibrateMultiPosition(log.measured, parsePositionSpec("xup,xdown,yup").value(), o);
  ASSERT_FALSE(count.ok());
  EXPECT_NE(count.error().message.find("3 positions given but 6 static segments detected"),
            std::string::npos);
  auto wrong = calibrateMultiPosition(
      log.measured, parsePositionSpec("xup,xdown,ydown,yup,zup,zdown").value(), o);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("ydown at"), std::string::npos);
  EXPECT_NE(wrong.error().message.find("the accelerometers say yup"), std::string::npos);
  auto flat = calibrateMultiPosition(log.measured,
                                     parsePositionSpec("zup:140:170,zdown:175:205").value(), o);
  ASSERT_FALSE(flat.ok());
  EXPECT_NE(flat.error().message.find("at least 4"), std::string::npos);
  auto span = calibrateMultiPosition(
      log.measured,
      parsePositionSpec("zup:140:150,zdown:175:185,zup:150:160,zdown:185:195").value(), o);
  ASSERT_FALSE(span.ok());
  EXPECT_NE(span.error().message.find("all three axes"), std::string::npos);
}

}  // namespace
}  // namespace tandem::calib
