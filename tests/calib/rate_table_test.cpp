// Rate-table calibration on simulated tables with known errors (fixed seeds):
// exact at zero noise, within its stated uncertainty and 100 ppm with
// consumer-grade noise, the cross-axis misalignment of a three-axis sequence,
// and clear errors for bad specifications.
#include "tandem/calib/rate_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/sim/calibration_logs.h"

namespace tandem::calib {
namespace {

namespace u = units;
using u::degToRad;

const std::vector<double> kRatesDeg = {10, -10, 50, -50, 100, -100, 300, -300};

std::string rateList() { return "10,-10,50,-50,100,-100,300,-300"; }

Eigen::Matrix3d misalignment() {
  Eigen::Matrix3d m;
  m << 0, 1.5e-3, -0.8e-3, -1.2e-3, 0, 2.0e-3, 0.6e-3, -1.7e-3, 0;
  return m;
}

// kConsumerWhite: the legacy_consumer preset's white noise and random walks;
// kConsumerFull: also its 200 deg/h Gauss-Markov bias instability (T = 300 s).
enum class Noise { kNone, kConsumerWhite, kConsumerFull };

sim::RateTableLogOptions tableOptions(const std::vector<int>& axes, Noise noise,
                                      std::uint64_t seed) {
  sim::RateTableLogOptions o;
  o.axes = axes;
  for (double r : kRatesDeg) o.rates.push_back(degToRad(r));
  o.common.rate_hz = 200.0;
  o.common.site.lat = degToRad(30.5);
  o.common.errors.seed = seed;
  imu::ImuErrorModel& m = o.common.errors.model;
  if (noise != Noise::kNone) {
    m = imu::errorModelPreset(imu::ImuGrade::kLegacyConsumer);  // ARW 3 deg/sqrt(h), GM 200 deg/h, ...
    if (noise == Noise::kConsumerWhite) {
      m.gyro_gm_std.setZero();
      m.accel_gm_std.setZero();
    }
  }
  m.gyro_bias = Eigen::Vector3d(1500.0, -900.0, 1200.0) * u::kDegPerHourToRadPerSec;
  m.gyro_scale = Eigen::Vector3d(3000.0, -2000.0, 4500.0) * u::kPpm;
  m.gyro_misalignment = misalignment();
  return o;
}

RateTableOptions fitOptions(const std::vector<int>& axes) {
  RateTableOptions o;
  o.axes = axes;
  o.lat = degToRad(30.5);
  return o;
}

TEST(RateTable, NoiseFreeTableGivesTheInjectedScaleAndBias) {
  const sim::CalibrationLog log = sim::rateTableLog(tableOptions({2}, Noise::kNone, 1));
  const RateSpec spec = parseRateSpec(rateList()).value();
  const RateTableResult r = calibrateRateTable(log.measured, spec, fitOptions({2})).value();
  ASSERT_EQ(r.axes.size(), 1u);
  const AxisRateFit& z = r.axes.front();
  EXPECT_EQ(z.segments, 8);
  EXPECT_NEAR(z.scale / u::kPpm, 4500.0, 0.5);
  EXPECT_NEAR(z.bias / u::kDegPerHourToRadPerSec, 1200.0, 0.5);
  // Cross axes: column z of M.
  EXPECT_NEAR(z.cross.x(), misalignment()(0, 2), 2e-6);
  EXPECT_NEAR(z.cross.y(), misalignment()(1, 2), 2e-6);
  for (const RateResidual& res : z.residuals) {
    EXPECT_LT(std::abs(res.residual), 0.5 * u::kDegPerHourToRadPerSec);
  }
}

TEST(RateTable, WithoutLatitudeTheEarthRateStaysInTheBias) {
  const sim::CalibrationLog log = sim::rateTableLog(tableOptions({2}, Noise::kNone, 1));
  RateTableOptions o = fitOptions({2});
  o.lat.reset();
  const RateTableResult r =
      calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), o).value();
  // z points down: the Earth rate along it is -Omega sin L (-7.6 deg/h at 30.5 deg).
  const double earth = -geodesy::kEarthRate / u::kDegPerHourToRadPerSec * std::sin(degToRad(30.5));
  EXPECT_NEAR(r.axes.front().bias / u::kDegPerHourToRadPerSec, 1200.0 + earth, 0.5);
  EXPECT_FALSE(r.earth_rate_removed);
}

// Consumer-grade noise (ARW 3 deg/sqrt(h), RRW 60 deg/h/sqrt(h)), 60 s per rate up to 300 deg/s
// within 100 ppm and within 3 stated sigma.
TEST(RateTable, ConsumerNoiseScaleWithinItsUncertaintyAndHundredPpm) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const sim::CalibrationLog log =
        sim::rateTableLog(tableOptions({2}, Noise::kConsumerWhite, seed));
    const RateTableResult r =
        calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), fitOptions({2}))
            .value();
    const AxisRateFit& z = r.axes.front();
    const double error_ppm = z.scale / u::kPpm - 4500.0;
    const double std_ppm = z.scale_std / u::kPpm;
    const double bias_error = z.bias / u::kDegPerHourToRadPerSec - 1200.0;
    std::printf(
        "[figure] rate table, consumer white noise, seed %d: scale error %.1f ppm, 1-sigma "
        "%.1f ppm (%.2f sigma); bias error %.2f deg/h, 1-sigma %.2f deg/h\n",
        static_cast<int>(seed), error_ppm, std_ppm, std::abs(error_ppm) / std_ppm, bias_error,
        z.bias_std / u::kDegPerHourToRadPerSec);
    EXPECT_LT(std::abs(error_ppm), 100.0);
    EXPECT_LT(std::abs(error_ppm), 3.0 * std_ppm);
    EXPECT_LT(std::abs(bias_error), 3.0 * z.bias_std / u::kDegPerHourToRadPerSec);
  }
}

// The stated 1-sigma is honest: over 40 seeds the normalized scale and bias
// errors have an rms near 1 (chi-square bounds for 40 samples: 0.75-1.22 at
// 99 %). White noise only: a bias random walk moves the bias itself during
// the test (a real change, common to all segments, not an estimation error).
TEST(RateTable, StatedUncertaintyIsHonestOverSeeds) {
  double sum_scale = 0.0, sum_bias = 0.0, worst_ppm = 0.0;
  const int runs = 40;
  for (int seed = 1; seed <= runs; ++seed) {
    sim::RateTableLogOptions o = tableOptions({2}, Noise::kConsumerWhite, 100 + seed);
    o.common.rate_hz = 100.0;
    o.common.errors.model.gyro_rrw.setZero();
    const sim::CalibrationLog log = sim::rateTableLog(o);
    const AxisRateFit z =
        calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), fitOptions({2}))
            .value()
            .axes[0];
    const double e_scale = z.scale / u::kPpm - 4500.0;
    worst_ppm = std::max(worst_ppm, std::abs(e_scale));
    sum_scale += std::pow(e_scale / (z.scale_std / u::kPpm), 2);
    sum_bias += std::pow(
        (z.bias / u::kDegPerHourToRadPerSec - 1200.0) / (z.bias_std / u::kDegPerHourToRadPerSec),
        2);
  }
  const double rms_scale = std::sqrt(sum_scale / runs), rms_bias = std::sqrt(sum_bias / runs);
  std::printf(
      "[figure] rate table over %d seeds: rms normalized error scale %.2f, bias %.2f; "
      "largest scale error %.1f ppm\n",
      runs, rms_scale, rms_bias, worst_ppm);
  EXPECT_GT(rms_scale, 0.75);
  EXPECT_LT(rms_scale, 1.22);
  EXPECT_GT(rms_bias, 0.75);
  EXPECT_LT(rms_bias, 1.22);
  EXPECT_LT(worst_ppm, 100.0);
}

// With the preset's 200 deg/h Gauss-Markov bias the bias drifts by ~100 deg/h
// between segments: 100 ppm is not guaranteed with 60 s segments,
// but the stated uncertainty (scaled by the fit's chi^2) stays honest.
TEST(RateTable, DriftingBiasWidensTheUncertaintyInsteadOfHidingIt) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const sim::CalibrationLog log =
        sim::rateTableLog(tableOptions({2}, Noise::kConsumerFull, seed));
    const RateTableResult r =
        calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), fitOptions({2}))
            .value();
    const AxisRateFit& z = r.axes.front();
    const double error_ppm = z.scale / u::kPpm - 4500.0;
    std::printf(
        "[figure] rate table, consumer with GM drift, seed %d: scale error %.1f ppm, 1-sigma "
        "%.1f ppm (%.2f sigma), chi2/dof %.0f\n",
        static_cast<int>(seed), error_ppm, z.scale_std / u::kPpm,
        std::abs(error_ppm) / (z.scale_std / u::kPpm), z.chi2_per_dof);
    EXPECT_LT(std::abs(error_ppm), 3.0 * z.scale_std / u::kPpm);
    EXPECT_GT(z.chi2_per_dof, 1.5);
  }
}

TEST(RateTable, DetectedAndTimedSegmentsAgree) {
  const sim::RateTableLogOptions o = tableOptions({2}, Noise::kConsumerWhite, 4);
  const sim::CalibrationLog log = sim::rateTableLog(o);
  // Timed: lead 10 s, eight 60 s items, a 2 s ramp to rest and 10 s lead.
  std::string timed = "skip:10";
  for (double r : kRatesDeg) timed += "," + std::to_string(static_cast<int>(r)) + ":60";
  timed += ",skip:12";
  const RateTableResult a =
      calibrateRateTable(log.measured, parseRateSpec(timed).value(), fitOptions({2})).value();
  const RateTableResult b =
      calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), fitOptions({2})).value();
  ASSERT_EQ(a.segments.size(), 8u);
  ASSERT_EQ(b.segments.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(a.segments[i].commanded, b.segments[i].commanded);
  EXPECT_NEAR(a.axes[0].scale, b.axes[0].scale, 2.0 * a.axes[0].scale_std);
}

TEST(RateTable, ThreeAxisSequenceGivesTheMisalignmentMatrix) {
  const sim::CalibrationLog log =
      sim::rateTableLog(tableOptions({0, 1, 2}, Noise::kConsumerWhite, 5));
  const RateTableResult r =
      calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), fitOptions({0, 1, 2}))
          .value();
  ASSERT_TRUE(r.misalignment_complete);
  ASSERT_EQ(r.segments.size(), 24u);
  double worst_sigmas = 0.0, worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      const double e = r.misalignment(i, j) - misalignment()(i, j);
      worst = std::max(worst, std::abs(e));
      worst_sigmas = std::max(worst_sigmas, std::abs(e) / r.misalignment_std(i, j));
    }
  }
  std::printf("[figure] three-axis table: misalignment worst error %.3f mrad (%.2f sigma)\n",
              worst * 1e3, worst_sigmas);
  EXPECT_LT(worst, 0.1e-3);
  EXPECT_LT(worst_sigmas, 3.0);
  for (const AxisRateFit& f : r.axes) {
    const double truth = std::vector<double>{3000.0, -2000.0, 4500.0}[f.axis];
    EXPECT_LT(std::abs(f.scale / u::kPpm - truth), 100.0) << f.axis;
  }
}

TEST(RateTable, BadSpecificationsAreClearErrors) {
  EXPECT_NE(parseRateSpec("10,abc").error().message.find("item 2 \"abc\""), std::string::npos);
  EXPECT_NE(parseRateSpec("10:-5").error().message.find("positive duration"), std::string::npos);
  EXPECT_NE(parseRateSpec("10:60,20").error().message.find("every item has a time"),
            std::string::npos);
  EXPECT_NE(parseRateSpec("q=10").error().message.find("axis x, y or z"), std::string::npos);
  EXPECT_NE(parseRateSpec("10:5:2").error().message.find("START < END"), std::string::npos);
  EXPECT_NE(parseRateSpec("skip,10").error().message.find("'skip' needs a time"),
            std::string::npos);
  EXPECT_FALSE(parseRateSpec("").ok());
  const RateSpec ok = parseRateSpec(" x=-100:0:60 , y=+50:60:120 ").value();
  EXPECT_EQ(ok.items.size(), 2u);
  EXPECT_EQ(*ok.items[0].axis, 0);
  EXPECT_NEAR(ok.items[1].rate, degToRad(50.0), 1e-15);

  const sim::CalibrationLog log = sim::rateTableLog(tableOptions({2}, Noise::kNone, 1));
  // One rate only: no scale factor.
  auto one = calibrateRateTable(log.measured, parseRateSpec("10:0:60").value(), fitOptions({2}));
  ASSERT_FALSE(one.ok());
  EXPECT_NE(one.error().message.find("two different table rates"), std::string::npos);
  // A window past the end of the log.
  auto late = calibrateRateTable(log.measured, parseRateSpec("10:5000:5060,20:0:10").value(),
                                 fitOptions({2}));
  ASSERT_FALSE(late.ok());
  EXPECT_NE(late.error().message.find("holds 0 samples"), std::string::npos);
  // Detected plateaus that match no commanded rate.
  auto wrong = calibrateRateTable(log.measured, parseRateSpec("20,-20").value(), fitOptions({2}));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("matches none of the commanded rates"), std::string::npos);
  // The table turned another axis than the one tested.
  auto axis = calibrateRateTable(log.measured, parseRateSpec(rateList()).value(), fitOptions({0}));
  ASSERT_FALSE(axis.ok());
  EXPECT_NE(axis.error().message.find("the largest rate is on z, not on the tested axis x"),
            std::string::npos);
  // A multi-axis timed sequence without the items' axes.
  auto multi = calibrateRateTable(log.measured, parseRateSpec("10:60,-10:60").value(),
                                  fitOptions({0, 1, 2}));
  ASSERT_FALSE(multi.ok());
  EXPECT_NE(multi.error().message.find("needs the axis of every item"), std::string::npos);
}

}  // namespace
}  // namespace tandem::calib
