// Correction modes, measurement choices, GNSS rates and robustness on simulated drives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "filter_test_support.h"

namespace tandem::ekf {
namespace {

using testing::drive120;
using testing::drive600;

const Eigen::Vector3d kLever(1.72, 0.30, -1.49);

sim::SimOutput simulateOrDie(const sim::Scenario& s) {
  auto r = sim::simulate(s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return std::move(r).value();
}

double maxHorizontalDifference(const std::vector<FullState>& a, const std::vector<FullState>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    worst = std::max(worst, geodesy::nedFromLlhDelta(a[k].nav.p_llh, b[k].nav.p_llh).head<2>().norm());
  }
  return worst;
}

double horizontalRms(const std::vector<FullState>& est, const std::vector<NavState>& truth) {
  return eval::summarize(eval::compareToReference(navOf(est), truth).errors).horizontal_rms;
}

double outageRms(const std::vector<FullState>& est, const sim::SimOutput& o) {
  const auto err = eval::compareToReference(navOf(est), o.truth).errors;
  const double a = maxHorizontalIn(err, o.truth.front().t, 200, 260);
  const double b = maxHorizontalIn(err, o.truth.front().t, 420, 480);
  return std::sqrt(0.5 * (a * a + b * b));
}

TEST(Modes, FeedbackAndFeedforwardAgreeOnAShortDrive) {
  const sim::SimOutput o = simulateOrDie(drive120(imu::ImuGrade::kTactical, 21));
  const RunResult fb = runDrive(o, driveOptions(imu::ImuGrade::kTactical, EkfOptions::Mode::kFeedback, true, kLever), true);
  const RunResult ff =
      runDrive(o, driveOptions(imu::ImuGrade::kTactical, EkfOptions::Mode::kFeedforward, true, kLever), true);
  ASSERT_EQ(fb.ekf_states.size(), ff.ekf_states.size());
  const double d_ekf = maxHorizontalDifference(fb.ekf_states, ff.ekf_states);
  const double d_rts = maxHorizontalDifference(fb.rts_states, ff.rts_states);
  const double err_fb = horizontalRms(fb.ekf_states, o.truth);
  std::printf("short tactical drive: feedback vs feed-forward max horizontal difference ekf %.4f m, rts %.4f m; "
              "feedback horizontal RMS %.4f m, feed-forward %.4f m\n",
              d_ekf, d_rts, err_fb, horizontalRms(ff.ekf_states, o.truth));
  EXPECT_LT(d_ekf, 0.01);  // both are the same linear estimate while the errors stay small
  EXPECT_LT(d_rts, 0.01);
  EXPECT_LT(fb.ekf_P.back().head<3>().cwiseSqrt().maxCoeff(), 0.05);
}

TEST(Modes, FeedforwardBreaksDownWhenTheErrorsGrow) {
  // A legacy_consumer IMU for 600 s: the unaided mechanization drifts by kilometres and
  // the linearization about it fails; the feedback filter stays linear.
  const sim::SimOutput o = simulateOrDie(drive600(imu::ImuGrade::kLegacyConsumer, 22, false));
  const RunResult fb =
      runDrive(o, driveOptions(imu::ImuGrade::kLegacyConsumer, EkfOptions::Mode::kFeedback, true, kLever), false);
  const RunResult ff =
      runDrive(o, driveOptions(imu::ImuGrade::kLegacyConsumer, EkfOptions::Mode::kFeedforward, true, kLever), false);
  const double rms_fb = horizontalRms(fb.ekf_states, o.truth);
  const double rms_ff = horizontalRms(ff.ekf_states, o.truth);
  std::printf("600 s legacy_consumer drive: horizontal RMS feedback %.3f m, feed-forward %.3f m; rejected epochs %zu / %zu\n",
              rms_fb, rms_ff, fb.summary.stats.rejected, ff.summary.stats.rejected);
  EXPECT_GT(rms_ff, 3.0 * rms_fb);
}

TEST(Measurements, VelocityUpdatesImproveBridging) {
  const sim::SimOutput o = simulateOrDie(drive600(imu::ImuGrade::kAutomotive, 23));
  const RunResult pos = runDrive(o, driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, false, kLever), true);
  const RunResult pv = runDrive(o, driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever), true);
  const double ekf_p = outageRms(pos.ekf_states, o), ekf_pv = outageRms(pv.ekf_states, o);
  const double rts_p = outageRms(pos.rts_states, o), rts_pv = outageRms(pv.rts_states, o);
  std::printf("automotive, RMS over two 60 s outages of the max horizontal error: position only ekf %.3f rts %.3f m; "
              "position+velocity ekf %.3f rts %.3f m\n",
              ekf_p, rts_p, ekf_pv, rts_pv);
  EXPECT_LT(rts_pv, rts_p);
  EXPECT_LT(ekf_pv, ekf_p);
}

TEST(Measurements, LeverArmMustBeModelled) {
  const sim::SimOutput o = simulateOrDie(drive600(imu::ImuGrade::kAutomotive, 24));
  const RunResult on = runDrive(o, driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever), true);
  const RunResult off = runDrive(
      o, driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, Eigen::Vector3d::Zero()), true);
  const double rms_on = horizontalRms(on.rts_states, o.truth), rms_off = horizontalRms(off.rts_states, o.truth);
  std::printf("lever arm (1.72, 0.30, -1.49) m modelled: rts horizontal RMS %.3f m, %zu rejected; ignored: %.3f m, "
              "%zu rejected\n",
              rms_on, on.summary.stats.rejected, rms_off, off.summary.stats.rejected);
  EXPECT_LT(rms_on, 0.5 * rms_off);
  EXPECT_EQ(on.summary.stats.rejected, 0u);
}

TEST(Measurements, NonHolonomicConstraintBridgesOutages) {
  // The simulated vehicle moves along its body x axis: the constraint holds exactly.
  const sim::SimOutput o = simulateOrDie(drive600(imu::ImuGrade::kAutomotive, 28));
  EkfOptions opt = driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever);
  const RunResult off = runDrive(o, opt, true);
  opt.nhc = true;
  const RunResult on = runDrive(o, opt, true);
  const double ekf_off = outageRms(off.ekf_states, o), ekf_on = outageRms(on.ekf_states, o);
  const double rts_off = outageRms(off.rts_states, o), rts_on = outageRms(on.rts_states, o);
  std::printf("automotive, RMS over outages of the max horizontal error: without NHC ekf %.3f rts %.3f m; with NHC "
              "ekf %.3f rts %.3f m (%zu NHC updates, %zu rejected)\n",
              ekf_off, rts_off, ekf_on, rts_on, on.summary.stats.nhc_updates, on.summary.stats.nhc_rejected);
  EXPECT_LT(ekf_on, 0.5 * ekf_off);
  EXPECT_LT(rts_on, rts_off);
  EXPECT_GT(fractionInside3Sigma(on.ekf_states, on.ekf_P, o.truth), 0.99);
}

TEST(Measurements, ZeroRateUpdatesMakeTheVerticalGyroBiasObservableAtStandstill) {
  const sim::SimOutput o = simulateOrDie(drive120(imu::ImuGrade::kAutomotive, 29));  // static for the first 10 s
  struct BiasAt : FilterObserver {
    Timestamp at;
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    bool was_static = false;
    void onOutput(const Ekf& e) override {
      if (e.time() == at) {
        bias = e.nominal().sensors.gyro_bias;
        was_static = e.isStatic();
      }
    }
  };
  const auto run = [&](bool zupt) {
    EkfOptions opt = driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever);
    opt.zupt = zupt;
    Ekf filter(testing::perturbedStart(o.truth.front(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               initialCovariance(opt.noise), opt);
    BiasAt probe;
    probe.at = o.truth.front().t.plusSeconds(9.0);
    const FilterRunSummary summary = runFilter(o.imu_measured, o.gnss, filter, probe);
    return std::make_tuple(probe.bias, probe.was_static, summary.stats.zupt_updates);
  };
  const auto [bias_off, static_off, n_off] = run(false);
  const auto [bias_on, static_on, n_on] = run(true);
  const std::size_t k = static_cast<std::size_t>(std::llround(9.0 * 200.0));  // IMU epoch at 9 s
  const double true_z = o.errors.gyro_bias[k - 1].z();
  const double err_off = std::abs(bias_off.z() - true_z), err_on = std::abs(bias_on.z() - true_z);
  std::printf("vertical gyro bias error after 9 s at standstill: %.2f deg/h without, %.2f deg/h with zero-rate "
              "updates (%zu applied)\n",
              err_off / units::kDegPerHourToRadPerSec, err_on / units::kDegPerHourToRadPerSec, n_on);
  EXPECT_TRUE(static_on);
  EXPECT_EQ(n_off, 0u);
  EXPECT_GT(n_on, 5u);
  EXPECT_LT(err_on, 0.3 * err_off);
}

TEST(GnssRates, ThreeHertzAndIrregularEpochsBetweenImuSamples) {
  sim::Scenario s = drive120(imu::ImuGrade::kAutomotive, 25);
  s.gnss.rate_hz = 3.0;  // epochs at 1/3 s: most fall between 200 Hz IMU samples
  sim::SimOutput o = simulateOrDie(s);
  // Drop 40 % of the epochs at random: irregular spacing, epochs between IMU samples.
  std::mt19937_64 rng(3);
  std::bernoulli_distribution drop(0.4);
  std::vector<GnssEpoch> kept;
  for (const GnssEpoch& e : o.gnss) {
    if (!drop(rng)) kept.push_back(e);
  }
  o.gnss = kept;
  const RunResult r = runDrive(o, driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever), false);
  const double rms = horizontalRms(r.ekf_states, o.truth);
  std::printf("3 Hz GNSS with 40 %% dropped: %zu epochs used, %zu propagation steps for %zu outputs, horizontal RMS %.4f m\n",
              r.summary.stats.updates, r.summary.imu_steps, r.summary.outputs, rms);
  EXPECT_EQ(r.summary.stats.updates, kept.size());
  EXPECT_EQ(r.summary.outputs, o.imu_measured.size());
  EXPECT_GT(r.summary.imu_steps, r.summary.outputs + kept.size() / 2);  // the steps were split at the epochs
  EXPECT_LT(rms, 0.05);
}

TEST(Robustness, OutliersAreRejectedAndCounted) {
  sim::Scenario s = drive120(imu::ImuGrade::kAutomotive, 26);
  s.gnss.outlier_probability = 0.05;
  s.gnss.outlier_magnitude = 20.0;
  const sim::SimOutput o = simulateOrDie(s);
  std::size_t outliers = 0;
  for (std::size_t k = 0; k < o.gnss.size(); ++k) {
    const Eigen::Vector3d antenna_truth = geodesy::llhPlusNed(o.gnss_truth[k].p_llh, o.gnss_truth[k].q_n_b * kLever);
    if (geodesy::nedFromLlhExact(antenna_truth, o.gnss[k].p_llh).head<2>().norm() > 5.0) ++outliers;
  }
  ASSERT_GT(outliers, 0u);
  const RunResult r = runDrive(o, driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever), false);
  std::printf("%zu outliers of 20 m injected: %zu rejected; horizontal RMS %.4f m\n", outliers,
              r.summary.stats.rejected, horizontalRms(r.ekf_states, o.truth));
  EXPECT_EQ(r.summary.stats.rejected, outliers);
  EXPECT_LT(horizontalRms(r.ekf_states, o.truth), 0.05);
}

TEST(Robustness, ALongRunOfRejectionsReopensTheGate) {
  sim::SimOutput o = simulateOrDie(drive120(imu::ImuGrade::kAutomotive, 27));
  // From 60 s on the receiver reports a position 30 m north (a datum jump).
  for (GnssEpoch& e : o.gnss) {
    if (secondsBetween(o.truth.front().t, e.t) >= 60.0) e.p_llh = geodesy::llhPlusNed(e.p_llh, Eigen::Vector3d(30, 0, 0));
  }
  EkfOptions opt = driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, false, kLever);
  opt.gate_reopen_after = 5;
  const RunResult r = runDrive(o, opt, false);
  std::printf("30 m jump at 60 s: %zu rejected, %zu accepted by the re-opened gate\n", r.summary.stats.rejected,
              r.summary.stats.reopened);
  EXPECT_GE(r.summary.stats.rejected, 5u);
  EXPECT_GE(r.summary.stats.reopened, 1u);
  // The filter follows the jumped GNSS in the end (GNSS is not locked out forever).
  const NavState& truth_end = o.truth.back();
  const double north = geodesy::nedFromLlhDelta(truth_end.p_llh, r.ekf_states.back().nav.p_llh).x();
  EXPECT_NEAR(north, 30.0, 1.0);
}

}  // namespace
}  // namespace tandem::ekf

namespace tandem::ekf {
namespace {

// The health guard: a corrupt IMU sample stops the run where the state broke, before any observer
// sees a non-finite state (was: NaN in every later row, and NaN innovations counted as accepted).
TEST(Health, ANonFiniteStateStopsTheRunBeforeAnyObserverSeesIt) {
  sim::SimOutput o = simulateOrDie(testing::drive120(imu::ImuGrade::kTactical, 31));
  const std::size_t k = o.imu_measured.size() / 3;
  o.imu_measured[k].dtheta_b.y() = std::numeric_limits<double>::quiet_NaN();
  struct AllFinite : FilterObserver {
    std::size_t outputs = 0, broken = 0, gnss = 0;
    void onOutput(const Ekf& e) override {
      ++outputs;
      broken += isFinite(e.estimate()) && e.covariance().allFinite() ? 0 : 1;
    }
    void onGnss(const Ekf&, const GnssEpoch&, const UpdateResult& r) override {
      ++gnss;
      broken += std::isfinite(r.nis) ? 0 : 1;
    }
  } probe;
  const EkfOptions opt = driveOptions(imu::ImuGrade::kTactical, EkfOptions::Mode::kFeedback, true, kLever);
  Ekf filter(testing::perturbedStart(o.truth.front(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
             initialCovariance(opt.noise), opt);
  const FilterRunSummary summary = runFilter(o.imu_measured, o.gnss, filter, probe);
  EXPECT_TRUE(summary.failed);
  EXPECT_EQ(summary.failed_sample, k);
  EXPECT_EQ(summary.failure, "propagation");
  EXPECT_EQ(summary.failed_at, o.imu_measured[k].t);
  EXPECT_EQ(probe.broken, 0u);
  EXPECT_GT(probe.outputs, 0u);
  EXPECT_LT(probe.outputs, o.imu_measured.size());
}

}  // namespace
}  // namespace tandem::ekf

namespace tandem::ekf {
namespace {

// RTS with ZUPT/ZARU: the static pair is one update (one correction the recorder can replay). With the two
// sequential updates the recorder replayed only the second correction (and none when only the zero-rate half
// was accepted): the smoothed track jumped at every static epoch. Checked: a smoothed variance never exceeds
// the filter's, and the smoothed velocity at standstill is zero within its 3 sigma.
TEST(Health, RtsWithZuptIsAtLeastAsGoodAsTheFilterAtEveryEpoch) {
  const sim::SimOutput o = simulateOrDie(testing::drive120(imu::ImuGrade::kAutomotive, 29));  // static 10 s
  EkfOptions opt = driveOptions(imu::ImuGrade::kAutomotive, EkfOptions::Mode::kFeedback, true, kLever);
  opt.zupt = true;
  const RunResult r = runDrive(o, opt, true);
  ASSERT_GT(r.summary.stats.zupt_updates, 10u);
  ASSERT_EQ(r.rts_states.size(), r.ekf_states.size());
  std::size_t worse = 0, static_outside = 0, static_epochs = 0;
  for (std::size_t k = 0; k < r.rts_states.size(); ++k) {
    for (int i = 0; i < kNavDim; ++i) worse += r.rts_P[k][i] > r.ekf_P[k][i] * (1.0 + 1e-6) + 1e-15 ? 1 : 0;
    const double t = secondsBetween(o.truth.front().t, r.rts_states[k].nav.t);
    if (t > 1.0 && t < 9.0) {
      ++static_epochs;
      for (int i = 0; i < 3; ++i) {
        static_outside += std::abs(r.rts_states[k].nav.v_eb_n[i]) > 3.0 * std::sqrt(r.rts_P[k][kVel + i]) ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(worse, 0u);
  EXPECT_GT(static_epochs, 1000u);
  EXPECT_LE(static_outside, static_epochs * 3 / 100) << "of " << 3 * static_epochs << " components";
}

}  // namespace
}  // namespace tandem::ekf
