// The window's lagged rows on their own thread (src/smoother/lagged_rows.h): the same rows, in the same
// order, as emitNodeRows called node after node on the caller's thread; what the sink throws reaches the
// caller; a run that stops early (its outputs discarded) does not wait for the rows still queued.
#include <gtest/gtest.h>

#include <stdexcept>

#include "../../src/smoother/lagged_rows.h"
#include "smoother_support.h"

namespace tandem::smoother {
namespace {

struct Row {
  ins::FullState state;
  ins::StateMatrix P;
};

// Node k's estimate: the drive's start moved along, a sensor estimate and a covariance that differ per node.
NodeEstimate nodeAt(const NodeSchedule& sched, std::size_t k, const NavState& start) {
  NodeEstimate e;
  e.t = sched.nodes[k].t;
  e.state.nav = start;
  e.state.nav.t = e.t;
  e.state.nav.p_llh.z() += 0.1 * static_cast<double>(k);
  e.state.sensors.gyro_bias = Eigen::Vector3d(1e-5, -2e-5, 3e-5) * static_cast<double>(k % 7);
  e.P = ins::StateMatrix::Identity() * (1.0 + static_cast<double>(k));
  e.has_covariance = true;
  return e;
}

class LaggedRowsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::Scenario s = testing::drive600(imu::ImuGrade::kAutomotive, 3);
    s.segments = {sim::staticFor(2), sim::accelerateTo(8, 4), sim::cruise(40)};
    auto r = sim::simulate(s);
    ASSERT_TRUE(r.ok());
    sim_ = std::move(r).value();
    start_ = testing::driveStart(sim_).nav;
    options_ = testing::smootherOptionsFor(imu::ImuGrade::kAutomotive, true);
    sched_ = buildSchedule(sim_.imu_measured, sim_.gnss, start_.t, options_);
    ASSERT_GT(sched_.nodes.size(), 40u);  // more nodes than the ring holds
  }

  // Every node's rows, the last one with the tail; the last two nodes with `next` (as the window's flush).
  template <class Emit>
  void emitAll(Emit&& emit) {
    const std::size_t n = sched_.nodes.size();
    for (std::size_t k = 0; k < n; ++k) {
      const NodeEstimate e = nodeAt(sched_, k, start_);
      if (k + 2 == n) {
        const NodeEstimate next = nodeAt(sched_, k + 1, start_);
        emit(e, &next, k);
      } else {
        emit(e, nullptr, k);
      }
    }
  }

  sim::SimOutput sim_;
  NavState start_;
  SmootherOptions options_;
  NodeSchedule sched_;
};

TEST_F(LaggedRowsTest, WritesTheRowsOfTheCallersThreadInOrder) {
  std::vector<Row> direct, threaded;
  const OutputSink to_direct = [&](const ins::FullState& s, const ins::StateMatrix& P) { direct.push_back({s, P}); };
  const OutputSink to_threaded = [&](const ins::FullState& s, const ins::StateMatrix& P) {
    threaded.push_back({s, P});
  };
  ins::Strapdown mech(start_);
  emitAll([&](const NodeEstimate& e, const NodeEstimate* next, std::size_t k) {
    const bool node_row = k > 0 && sched_.intervals[k - 1].output_at_end.back() != 0;
    const bool last = k + 1 == sched_.nodes.size();
    emitNodeRows(mech, e, next, last ? sched_.tail : sched_.intervals[k], node_row, last, to_direct);
  });
  double cpu = -1.0;
  {
    detail::LaggedRows rows(sched_, start_, to_threaded);
    emitAll([&](const NodeEstimate& e, const NodeEstimate* next, std::size_t k) { rows.push(e, next, k); });
    cpu = rows.finish();
  }
  EXPECT_GE(cpu, 0.0);
  ASSERT_EQ(direct.size(), threaded.size());
  ASSERT_GT(direct.size(), sim_.imu_measured.size() / 2);
  for (std::size_t i = 0; i < direct.size(); ++i) {
    ASSERT_EQ(direct[i].state.nav.t, threaded[i].state.nav.t) << i;
    ASSERT_EQ(direct[i].state.nav.p_llh, threaded[i].state.nav.p_llh) << i;  // bit for bit
    ASSERT_EQ(direct[i].state.nav.v_eb_n, threaded[i].state.nav.v_eb_n) << i;
    ASSERT_EQ(direct[i].state.nav.q_n_b.coeffs(), threaded[i].state.nav.q_n_b.coeffs()) << i;
    ASSERT_EQ(direct[i].state.sensors.gyro_bias, threaded[i].state.sensors.gyro_bias) << i;
    ASSERT_EQ(direct[i].P, threaded[i].P) << i;
  }
}

TEST_F(LaggedRowsTest, TheSinksExceptionReachesTheCaller) {
  std::size_t written = 0;
  const OutputSink sink = [&](const ins::FullState&, const ins::StateMatrix&) {
    if (++written == 500) throw std::runtime_error("disk full");
  };
  detail::LaggedRows rows(sched_, start_, sink);
  emitAll([&](const NodeEstimate& e, const NodeEstimate* next, std::size_t k) { rows.push(e, next, k); });
  EXPECT_THROW(
      {
        try {
          rows.finish();
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "disk full");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_EQ(written, 500u);  // nothing written after the failure
}

TEST_F(LaggedRowsTest, AStoppedRunDoesNotWaitForItsQueuedRows) {
  std::size_t written = 0;
  const OutputSink sink = [&](const ins::FullState&, const ins::StateMatrix&) { ++written; };
  {
    detail::LaggedRows rows(sched_, start_, sink);
    for (std::size_t k = 0; k < 20; ++k) rows.push(nodeAt(sched_, k, start_), nullptr, k);
  }  // destroyed without finish(): joins, whatever it had written
  EXPECT_LE(written, sim_.imu_measured.size());
}

}  // namespace
}  // namespace tandem::smoother
