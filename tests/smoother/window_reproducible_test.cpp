// The window's outputs do not depend on where its data sit in the heap: the same run with the heap laid
// out differently (blocks of odd sizes kept allocated before it) gives the same rows bit for bit. Its
// round-off once followed the heap: Ceres removed a leaving node's factors in the order of a hash set
// keyed by their addresses, and that order became the program's order of every later sum.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "smoother_support.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::smoother {
namespace {

struct Rows {
  std::vector<ins::FullState> states;
  std::vector<ins::StateMatrix> P;
};

auto collect(Rows& r) {
  return [&r](const ins::FullState& s, const ins::StateMatrix& P) {
    r.states.push_back(s);
    r.P.push_back(P);
  };
}

bool same(const Rows& a, const Rows& b, std::size_t* first_difference) {
  const std::size_t n = std::min(a.states.size(), b.states.size());
  for (std::size_t k = 0; k < n; ++k) {
    const NavState &x = a.states[k].nav, &y = b.states[k].nav;
    if (x.t != y.t || x.p_llh != y.p_llh || x.v_eb_n != y.v_eb_n || x.q_n_b.coeffs() != y.q_n_b.coeffs() ||
        imu::toVector(a.states[k].sensors) != imu::toVector(b.states[k].sensors) || a.P[k] != b.P[k]) {
      *first_difference = k;
      return false;
    }
  }
  *first_difference = n;
  return a.states.size() == b.states.size();
}

TEST(WindowReproducible, TheSameRowsWhereverTheHeapPutsItsData) {
  sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 11);
  s.segments = {sim::staticFor(3), sim::accelerateTo(12, 6), sim::cruise(20), sim::turn(90, 10), sim::cruise(60)};
  auto r = sim::simulate(s);
  ASSERT_TRUE(r.ok());
  const sim::SimOutput& sim = r.value();
  SmootherOptions so = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
  so.window_s = 10.0;  // nodes leave from 10 s on: 70 marginalizations
  const auto run = [&](Rows& lag, Rows& rt) {
    return runWindow(sim.imu_measured, sim.gnss, testing::driveStart(sim), testing::initialCovariance(so.noise), so,
                     collect(lag), collect(rt));
  };
  Rows lag0, rt0;
  const WindowStats st0 = run(lag0, rt0);
  ASSERT_TRUE(st0.failure.empty()) << st0.failure;
  ASSERT_GT(st0.marginalized, 50u);
  for (std::size_t shift : {24u, 40u, 72u, 136u}) {
    // Blocks of odd sizes between runs: the next run's allocations land elsewhere.
    std::vector<std::unique_ptr<char[]>> keep;
    for (int i = 0; i < 300; ++i) keep.emplace_back(new char[shift + 16 * static_cast<std::size_t>(i % 7)]);
    Rows lag, rt;
    const WindowStats st = run(lag, rt);
    ASSERT_TRUE(st.failure.empty()) << st.failure;
    std::size_t k = 0;
    EXPECT_TRUE(same(lag0, lag, &k)) << "lagged rows differ from row " << k << " (heap shift " << shift << ")";
    EXPECT_TRUE(same(rt0, rt, &k)) << "realtime rows differ from row " << k << " (heap shift " << shift << ")";
    EXPECT_EQ(st0.solves, st.solves);
  }
}

}  // namespace
}  // namespace tandem::smoother
