// Filter consistency by Monte Carlo (label: slow): 50 simulated drives with fixed
// seeds and the sensor model the filter assumes (Gauss-Markov biases, constant
// scale factors, white noise). The run-averaged NEES of the 9 navigation errors
// at check times and the run-averaged NIS at each GNSS epoch must lie inside
// their two-sided 95 % chi-square bounds (Bar-Shalom et al. 2001, Sect. 5.4.2).
#include <gtest/gtest.h>

#include <cstdlib>

#include <Eigen/Cholesky>
#include <random>

#include "filter_test_support.h"
#include "tandem/core/chi2.h"

namespace tandem::ekf {
namespace {

constexpr int kRuns = 50;
constexpr double kCheckEvery = 5.0;  // [s]

struct Consistency : FilterObserver {
  Consistency(const sim::SimOutput& sim) : sim_(sim) {}
  void onOutput(const Ekf& ekf) override {
    ++k_;
    const double t = secondsBetween(sim_.truth.front().t, ekf.time());
    if (std::fmod(t + 1e-9, kCheckEvery) > 1e-6) return;
    const NavState& truth = sim_.truth[k_];
    const FullState est = ekf.estimate();
    Eigen::Matrix<double, kNavDim, 1> e;
    e << geodesy::nedFromLlhDelta(est.nav.p_llh, truth.p_llh), truth.v_eb_n - est.nav.v_eb_n,
        attitudeMinus(truth.q_n_b, est.nav.q_n_b);
    const Eigen::Matrix<double, kNavDim, kNavDim> P = ekf.covariance().topLeftCorner<kNavDim, kNavDim>();
    nees.push_back(e.dot(P.ldlt().solve(e)));
    for (int b = 0; b < 3; ++b) {
      const Eigen::Vector3d eb = e.segment<3>(3 * b);
      blocks[b].push_back(eb.dot(P.block<3, 3>(3 * b, 3 * b).ldlt().solve(eb)));
    }
  }
  std::vector<double> blocks[3];
  void onGnss(const Ekf& /*ekf*/, const GnssEpoch& /*g*/, const UpdateResult& r) override { nis.push_back(r.nis); }

  std::vector<double> nees, nis;

 private:
  const sim::SimOutput& sim_;
  std::size_t k_ = 0;
};

double fractionInside(const std::vector<double>& mean, double dof_per_run) {
  const double lo = chi2Quantile(0.025, dof_per_run * kRuns) / kRuns;
  const double hi = chi2Quantile(0.975, dof_per_run * kRuns) / kRuns;
  std::size_t inside = 0;
  for (double m : mean) inside += (m >= lo && m <= hi) ? 1 : 0;
  return static_cast<double>(inside) / static_cast<double>(mean.size());
}

TEST(MonteCarlo, NeesAndNisInsideChiSquareBounds) {
  const imu::ImuGrade grade = imu::ImuGrade::kAutomotive;
  std::vector<double> nees_sum, nis_sum;
  std::vector<double> block_sum[3];
  for (int run = 0; run < kRuns; ++run) {
    sim::Scenario s = testing::drive600(grade, (std::getenv("TANDEM_MC_SEED") ? std::atoi(std::getenv("TANDEM_MC_SEED")) : 1000) + run);
    const imu::ImuNoise n = imu::noisePreset(grade);
    imu::ImuErrorModel m = *s.imu_errors;
    m.gyro_turn_on_std.setZero();
    m.accel_turn_on_std.setZero();
    m.gyro_gm_std = n.gyro_bias_std;  // the filter's Gauss-Markov model exactly
    m.accel_gm_std = n.accel_bias_std;
    m.gm_corr_time = n.corr_time;
    m.gyro_rrw.setZero();
    m.accel_rrw.setZero();
    s.imu_errors = m;
    auto sim = sim::simulate(s);
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    const sim::SimOutput& o = sim.value();
    EkfOptions opt = driveOptions(grade, EkfOptions::Mode::kFeedback, true, Eigen::Vector3d(1.72, 0.30, -1.49));
    opt.gate_probability = 0.0;  // consistency of the raw filter, no gating
    // The simulated sensor errors start from the Gauss-Markov's stationary distribution.
    opt.noise.gyro_bias_initial_std.reset();
    opt.noise.accel_bias_initial_std.reset();
    // Start from the truth perturbed by a draw from the initial covariance.
    const StateMatrix P0 = initialCovariance(opt.noise);
    std::mt19937_64 rng(77 + run);
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::Matrix<double, kNavDim, 1> d;
    for (int i = 0; i < kNavDim; ++i) d[i] = normal(rng) * std::sqrt(P0(i, i));
    const FullState start = testing::perturbedStart(o.truth.front(), -d.segment<3>(0), -d.segment<3>(6));
    FullState start_v = start;
    start_v.nav.v_eb_n -= d.segment<3>(3);
    Ekf filter(start_v, P0, opt);
    Consistency c(o);
    runFilter(o.imu_measured, o.gnss, filter, c);
    if (nees_sum.empty()) {
      nees_sum.assign(c.nees.size(), 0.0);
      nis_sum.assign(c.nis.size(), 0.0);
    }
    ASSERT_EQ(c.nees.size(), nees_sum.size());
    for (std::size_t i = 0; i < c.nees.size(); ++i) nees_sum[i] += c.nees[i];
    for (std::size_t i = 0; i < c.nis.size(); ++i) nis_sum[i] += c.nis[i];
    if (block_sum[0].empty()) for (auto& b : block_sum) b.assign(c.nees.size(), 0.0);
    for (int b = 0; b < 3; ++b)
      for (std::size_t i = 0; i < c.nees.size(); ++i) block_sum[b][i] += c.blocks[b][i] / kRuns;
  }
  std::vector<double> nees_mean, nis_mean;
  for (double v : nees_sum) nees_mean.push_back(v / kRuns);
  for (double v : nis_sum) nis_mean.push_back(v / kRuns);
  double nees_avg = 0.0, nis_avg = 0.0;
  for (double v : nees_mean) nees_avg += v / nees_mean.size();
  for (double v : nis_mean) nis_avg += v / nis_mean.size();
  const double nees_inside = fractionInside(nees_mean, kNavDim);
  const double nis_inside = fractionInside(nis_mean, 6);
  std::printf("Monte Carlo %d runs: mean NEES %.2f (dof 9), %.1f %% of %zu check times inside the 95 %% bounds "
              "[%.2f, %.2f]; mean NIS %.2f (dof 6), %.1f %% of %zu epochs inside [%.2f, %.2f]\n",
              kRuns, nees_avg, 100 * nees_inside, nees_mean.size(), chi2Quantile(0.025, 9.0 * kRuns) / kRuns,
              chi2Quantile(0.975, 9.0 * kRuns) / kRuns, nis_avg, 100 * nis_inside, nis_mean.size(),
              chi2Quantile(0.025, 6.0 * kRuns) / kRuns, chi2Quantile(0.975, 6.0 * kRuns) / kRuns);
  if (std::getenv("TANDEM_MC_PROFILE")) {
    for (std::size_t i = 0; i < nees_mean.size(); ++i) std::printf("%zu %.2f %.2f %.2f %.2f\n", i, nees_mean[i], block_sum[0][i], block_sum[1][i], block_sum[2][i]);
  }
  EXPECT_GT(nees_inside, 0.90);
  EXPECT_GT(nis_inside, 0.90);
}

}  // namespace
}  // namespace tandem::ekf
