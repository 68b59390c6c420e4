// Yaw-unknown starts (label: slow). 12 true headings spread over (-180, 180]
// on a MEMS (automotive) and a consumer drive, fixed seeds: the filter starts
// from ins::align (Gaussian-sum heading, no attitude given) and must be as
// consistent after convergence as when started from the truth. Reported per
// run: the time until the yaw error is inside 3 sigma and sigma below 2 deg
// (and stays so), the largest horizontal error after it; over the runs the
// mean NEES at check times inside the two-sided 95 % chi-square bounds.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cstdlib>

#include "filter_test_support.h"
#include "tandem/core/chi2.h"
#include "tandem/core/rotation.h"
#include "tandem/ins/alignment.h"

namespace tandem::ekf {
namespace {

constexpr int kHeadings = 12;
constexpr double kCheckEvery = 5.0;   // [s]
constexpr double kCheckFrom = 100.0;  // [s] after the scenario start: NEES check times from here

struct Track : FilterObserver {
  explicit Track(const sim::SimOutput& sim) : sim_(sim) {}
  void onOutput(const Ekf& ekf) override {
    while (k_ < sim_.truth.size() && sim_.truth[k_].t < ekf.time()) ++k_;
    const NavState& truth = sim_.truth[k_];
    const FullState est = ekf.estimate();
    Eigen::Matrix<double, kNavDim, 1> e;
    e << geodesy::nedFromLlhDelta(est.nav.p_llh, truth.p_llh), truth.v_eb_n - est.nav.v_eb_n,
        attitudeMinus(truth.q_n_b, est.nav.q_n_b);
    const double t = secondsBetween(sim_.truth.front().t, ekf.time());
    const double yaw_std = std::sqrt(ekf.covariance()(kAtt + 2, kAtt + 2));
    if (converged_at < 0.0 && std::abs(e[8]) < 3.0 * yaw_std && yaw_std < 2.0 * units::kDegToRad) converged_at = t;
    if (converged_at >= 0.0) {
      max_error_after = std::max(max_error_after, e.head<2>().norm());
      ++after;
      yaw_inside += std::abs(e[8]) < 3.0 * yaw_std ? 1 : 0;
    }
    if (t >= kCheckFrom && std::fmod(t + 1e-9, kCheckEvery) < 1e-6) {
      const Eigen::Matrix<double, kNavDim, kNavDim> P = ekf.covariance().topLeftCorner<kNavDim, kNavDim>();
      nees.push_back(e.dot(P.ldlt().solve(e)));
    }
  }
  double converged_at = -1.0;  // [s] from the scenario start, -1 = never
  double max_error_after = 0.0;
  std::size_t after = 0, yaw_inside = 0;  // outputs after convergence, and with the yaw error inside 3 sigma
  double yawInside() const { return after == 0 ? 0.0 : static_cast<double>(yaw_inside) / after; }
  std::vector<double> nees;

 private:
  const sim::SimOutput& sim_;
  std::size_t k_ = 0;
};

// drive600 with the sensor model the filter assumes (as the Monte Carlo test).
sim::Scenario matchedDrive(imu::ImuGrade grade, std::uint64_t seed, double yaw_deg, bool static_start) {
  sim::Scenario s = testing::drive600(grade, seed);
  if (!static_start) s.segments.erase(s.segments.begin());  // drive off at once: no static levelling
  s.initial_yaw = yaw_deg * units::kDegToRad;
  const imu::ImuNoise n = imu::noisePreset(grade);
  imu::ImuErrorModel m = *s.imu_errors;
  m.gyro_turn_on_std.setZero();
  m.accel_turn_on_std.setZero();
  m.gyro_gm_std = n.gyro_bias_std;
  m.accel_gm_std = n.accel_bias_std;
  m.gm_corr_time = n.corr_time;
  m.gyro_rrw.setZero();
  m.accel_rrw.setZero();
  s.imu_errors = m;
  return s;
}

void runFrom(const sim::SimOutput& o, imu::ImuGrade grade, bool true_start, Track& track, double* align_at) {
  EkfOptions opt = driveOptions(grade, EkfOptions::Mode::kFeedback, true, Eigen::Vector3d(1.72, 0.30, -1.49));
  opt.gate_probability = 0.0;
  opt.noise.gyro_bias_initial_std.reset();
  opt.noise.accel_bias_initial_std.reset();
  FullState start;
  StateMatrix P0;
  if (true_start) {
    start = testing::perturbedStart(o.truth.front(), Eigen::Vector3d(0.05, -0.05, 0.1),
                                    Eigen::Vector3d(0.1, -0.1, 0.5) * units::kDegToRad);
    P0 = testing::initialCovariance(opt.noise);
  } else {
    ins::AlignmentOptions a;
    a.p_b_a_b = opt.p_b_a_b;
    a.gyro_bias_std = imu::initialSensorStd(opt.noise).head<3>().maxCoeff();
    auto aligned = ins::align(o.imu_measured, o.gnss, a);
    ASSERT_TRUE(aligned.ok()) << aligned.error().message;
    start.nav = aligned.value().state;
    start.sensors.gyro_bias = aligned.value().gyro_bias;
    P0 = initialCovariance(Eigen::Vector3d(0.1, 0.1, 0.2), Eigen::Vector3d::Constant(0.05),
                           Eigen::Vector3d(0.2 * units::kDegToRad, 0.2 * units::kDegToRad, *aligned.value().yaw_std),
                           opt.noise);
    *align_at = secondsBetween(o.truth.front().t, start.nav.t);
  }
  Ekf filter(start, P0, opt);
  runFilter(o.imu_measured, o.gnss, filter, track);
}

double meanOf(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

void twelveHeadings(bool static_start) {
  for (imu::ImuGrade grade : {imu::ImuGrade::kAutomotive, imu::ImuGrade::kConsumer}) {
    std::vector<double> nees_sum, nees_true_sum;
    double worst_converge = 0.0;
    for (int i = 0; i < kHeadings; ++i) {
      const double yaw_deg = -165.0 + 30.0 * i;
      auto sim = sim::simulate(matchedDrive(grade, 3000 + i, yaw_deg, static_start));
      ASSERT_TRUE(sim.ok()) << sim.error().message;
      Track any(sim.value()), truth(sim.value());
      double align_at = 0.0;
      runFrom(sim.value(), grade, false, any, &align_at);
      runFrom(sim.value(), grade, true, truth, nullptr);
      std::printf("%s%s yaw %7.1f: aligned at %5.1f s, converged (|dyaw| < 3 sigma, sigma < 2 deg) at %6.1f s, "
                  "max horizontal error after %6.2f m (true start %6.2f m), yaw inside 3 sigma %.4f (true start %.4f), "
                  "mean NEES %5.2f (true start %5.2f)\n",
                  static_start ? "" : "moving ", imu::gradeName(grade), yaw_deg, align_at, any.converged_at, any.max_error_after,
                  truth.max_error_after, any.yawInside(), truth.yawInside(), meanOf(any.nees), meanOf(truth.nees));
      // The yaw error is as often inside its 3 sigma as from the true start (both see the same drive).
      EXPECT_GT(any.yawInside(), truth.yawInside() - 0.02) << yaw_deg;
      EXPECT_GE(any.converged_at, 0.0) << yaw_deg;
      EXPECT_LT(any.converged_at, 100.0) << yaw_deg;
      worst_converge = std::max(worst_converge, any.converged_at);
      // After convergence the bridging is that of the true start (the outages dominate both).
      EXPECT_LT(any.max_error_after, 1.15 * truth.max_error_after + 0.5) << yaw_deg;
      ASSERT_EQ(any.nees.size(), truth.nees.size());
      if (nees_sum.empty()) nees_sum.assign(any.nees.size(), 0.0), nees_true_sum.assign(any.nees.size(), 0.0);
      for (std::size_t k = 0; k < any.nees.size(); ++k) {
        nees_sum[k] += any.nees[k] / kHeadings;
        nees_true_sum[k] += truth.nees[k] / kHeadings;
      }
    }
    const double lo = chi2Quantile(0.025, 9.0 * kHeadings) / kHeadings;
    const double hi = chi2Quantile(0.975, 9.0 * kHeadings) / kHeadings;
    auto inside = [&](const std::vector<double>& m) {
      std::size_t n = 0;
      for (double v : m) n += (v >= lo && v <= hi) ? 1 : 0;
      return static_cast<double>(n) / m.size();
    };
    std::printf("%s: worst convergence %.1f s; mean NEES after %.0f s: %.2f (true start %.2f), %.0f %% (true "
                "start %.0f %%) of %zu check times inside [%.2f, %.2f]\n",
                imu::gradeName(grade), worst_converge, kCheckFrom, meanOf(nees_sum), meanOf(nees_true_sum),
                100 * inside(nees_sum), 100 * inside(nees_true_sum), nees_sum.size(), lo, hi);
    EXPECT_GT(inside(nees_sum), inside(nees_true_sum) - 0.1);
    EXPECT_GT(inside(nees_sum), 0.8);
  }
}

TEST(AnyStart, TwelveHeadingsConvergeAndStayConsistent) { twelveHeadings(true); }
TEST(AnyStart, TwelveHeadingsFromAStartInMotion) { twelveHeadings(false); }

}  // namespace
}  // namespace tandem::ekf
