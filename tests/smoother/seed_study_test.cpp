// Is `batch` at the model's optimum on the simulated 600 s drives? One seed's
// two-outage RMS has a large spread, so over 10 seeds per grade (position-only
// GNSS, the case the peers report): the mean and spread of the RMS over the two
// outages of each outage's maximum horizontal error for ekf, rts and batch; and
// how honest each estimator's covariance is inside the outages: the predicted
// 1-sigma horizontal error sqrt(P_nn + P_ee) at each outage's worst epoch
// against the actual error there (RMS over seeds and outages), and the mean
// horizontal NEES over all outage epochs (2 for a consistent estimator).
// A consistent estimator with the same information as rts cannot beat it
// beyond noise, so batch/rts ~ 1 says batch is at the optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "smoother_support.h"
#include "tandem/smoother/batch.h"

namespace tandem::smoother {
namespace {

constexpr double kOutages[2][2] = {{200.0, 260.0}, {420.0, 480.0}};

struct Tally {
  std::vector<double> rms;  // per seed: RMS over the two outages of the max error
  double err2 = 0.0, sigma2 = 0.0, nees = 0.0;
  std::size_t outages = 0, epochs = 0;
  void add(const testing::OutageScore& a, const testing::OutageScore& b) {
    rms.push_back(std::sqrt(0.5 * (a.max_error * a.max_error + b.max_error * b.max_error)));
    for (const testing::OutageScore* s : {&a, &b}) {
      err2 += s->max_error * s->max_error;
      sigma2 += s->sigma_at_max * s->sigma_at_max;
      nees += s->nees_sum;
      epochs += s->epochs;
      ++outages;
    }
  }
  double mean() const {
    double m = 0.0;
    for (double x : rms) m += x;
    return m / static_cast<double>(rms.size());
  }
  double stddev() const {
    const double m = mean();
    double v = 0.0;
    for (double x : rms) v += (x - m) * (x - m);
    return std::sqrt(v / static_cast<double>(rms.size() - 1));
  }
};

class SeedStudy : public ::testing::TestWithParam<imu::ImuGrade> {};

TEST_P(SeedStudy, BatchIsAtTheModelOptimum) {
  const imu::ImuGrade grade = GetParam();
  constexpr int kSeeds = 10;
  Tally ekf_t, rts_t, batch_t;
  std::vector<double> ratio;  // batch / rts per seed
  for (int seed = 1; seed <= kSeeds; ++seed) {
    auto simr = sim::simulate(testing::drive600(grade, static_cast<std::uint64_t>(seed)));
    ASSERT_TRUE(simr.ok());
    const sim::SimOutput& sim = simr.value();
    const SmootherOptions so = testing::smootherOptionsFor(grade, false);
    testing::Trajectory ekf_out, rts_out, b;
    testing::runFilterAndRts(sim, so, &ekf_out, &rts_out);
    const BatchResult batch = runBatch(sim.imu_measured, sim.gnss, testing::driveStart(sim),
                                       testing::initialCovariance(so.noise), so);
    EXPECT_TRUE(batch.stats.converged) << "seed " << seed;
    emitBatchOutput(batch, testing::collectInto(b));
    for (auto [tally, traj] : {std::pair<Tally*, const testing::Trajectory*>{&ekf_t, &ekf_out},
                               {&rts_t, &rts_out},
                               {&batch_t, &b}}) {
      tally->add(testing::scoreOutage(*traj, sim, kOutages[0][0], kOutages[0][1]),
                 testing::scoreOutage(*traj, sim, kOutages[1][0], kOutages[1][1]));
    }
    ratio.push_back(batch_t.rms.back() / rts_t.rms.back());
    std::printf("[%s seed %2d] RMS of outage max h error: ekf %.3f rts %.3f batch %.3f m\n",
                imu::gradeName(grade), seed, ekf_t.rms.back(), rts_t.rms.back(),
                batch_t.rms.back());
  }
  std::printf("[%s, position only, %d seeds] mean +- std of the two-outage RMS [m]; at each "
              "outage's worst epoch RMS actual vs predicted 1-sigma h [m]; mean h NEES in the "
              "outages (2 = consistent)\n",
              imu::gradeName(grade), kSeeds);
  for (const auto& [name, t] : {std::pair<const char*, const Tally*>{"ekf", &ekf_t},
                                {"rts", &rts_t},
                                {"batch", &batch_t}}) {
    std::printf("  %-5s %8.3f +- %7.3f (min %.3f, max %.3f); worst epoch %.3f vs %.3f; NEES %.2f\n",
                name, t->mean(), t->stddev(), *std::min_element(t->rms.begin(), t->rms.end()),
                *std::max_element(t->rms.begin(), t->rms.end()),
                std::sqrt(t->err2 / static_cast<double>(t->outages)),
                std::sqrt(t->sigma2 / static_cast<double>(t->outages)),
                t->nees / static_cast<double>(t->epochs));
  }
  double r_mean = 0.0;
  for (double r : ratio) r_mean += r / kSeeds;
  std::printf("  batch/rts per seed: mean %.3f, min %.3f, max %.3f\n", r_mean,
              *std::min_element(ratio.begin(), ratio.end()),
              *std::max_element(ratio.begin(), ratio.end()));
  // The same model and information: batch is rts to a few percent on average
  // (the node schedule and the outlier decisions are the only differences).
  EXPECT_LT(batch_t.mean(), 1.1 * rts_t.mean());
  EXPECT_GT(batch_t.mean(), 0.9 * rts_t.mean());
}

INSTANTIATE_TEST_SUITE_P(Grades, SeedStudy,
                         ::testing::Values(imu::ImuGrade::kTactical, imu::ImuGrade::kAutomotive,
                                           imu::ImuGrade::kConsumer),
                         [](const auto& info) { return std::string(imu::gradeName(info.param)); });

}  // namespace
}  // namespace tandem::smoother
