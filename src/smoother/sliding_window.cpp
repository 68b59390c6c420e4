#include "tandem/smoother/sliding_window.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "lagged_rows.h"
#include "run_clock.h"
#include "tandem/smoother/node_schedule.h"
#include "window_heading.h"

namespace tandem::smoother {
namespace {

using detail::threadCpuSeconds;

// The graph's options: the window's re-integration limits (options.h).
SmootherOptions graphOptions(const SmootherOptions& options) {
  SmootherOptions o = options;
  o.reintegration.reference_duration_s = options.window_reintegration_reference_s;
  return o;
}

NodeEstimate estimateOf(const ChainNode& n, const factors::NodeMatrix& P) {
  NodeEstimate e;
  e.t = n.t;
  e.state = n.state();
  e.P = P;
  e.has_covariance = true;
  return e;
}

class Window {
 public:
  Window(const NodeSchedule& sched, const std::vector<GnssEpoch>& gnss,
         const ins::FullState& initial, const SmootherOptions& options, const OutputSink& lagged,
         const OutputSink& realtime, WindowStats& stats)
      : sched_(sched),
        options_(options),
        realtime_(realtime),
        stats_(stats),
        graph_(graphOptions(options), gnss, true),
        mech_rt_(initial.nav),
        lagged_rows_(sched, initial.nav, lagged),
        fix_(options.window_heading_fix) {
    graph_.setSparseLibrary(ceres::EIGEN_SPARSE);
  }

  void run(const ins::FullState& initial, const ins::StateMatrix& P0) {
    if (!ins::isFinite(initial) || !P0.allFinite()) {
      stats_.failure = "the initial state or its covariance is not finite";
      return;
    }
    graph_.addNode(sched_.nodes[0], initial, nullptr, false);
    graph_.addInitialPrior(P0);
    P0_ = P0;
    gateGnss(sched_.nodes[0], P0);
    first_index_ = 0;
    solveNewest();
    for (std::size_t k = 1; k < sched_.nodes.size() && stats_.failure.empty(); ++k) {
      // Causal output up to the new node, and its initial value, from the newest estimate.
      const NodeEstimate& newest = newest_;
      ins::FullState predicted = newest.state;
      predicted.nav = propagateInterval(mech_rt_, newest.state, sched_.intervals[k - 1], false,
                                        [&](const NavState& s) { emitRealtime(s, newest); });
      predicted.nav.t = sched_.nodes[k].t;
      if (!ins::isFinite(predicted)) {  // Ceres aborts on a non-finite parameter block: never give it one
        stats_.failure = "the IMU prediction to node " + std::to_string(k) + " (t = " +
                         std::to_string(predicted.nav.t.seconds()) + " s) is not finite";
        return;
      }
      graph_.addNode(sched_.nodes[k], predicted, &sched_.intervals[k - 1], false);
      const bool turned = fix_ && sched_.nodes[k].t >= fix_->t;
      if (turned) turnToHeading();
      stats_.zupt_factors = graph_.zuptFactors();
      stats_.zupt_dropped = graph_.zuptDropped();
      const factors::NodeMatrix P_pred = graph_.predictNewest(newest_.P);
      gateGnss(sched_.nodes[k], P_pred);
      ++unsolved_;
      // Not solved now (newestMayWait): the filter's update of the prediction is the causal
      // estimate (and the node's initial value) until the next solve; solved when that update is
      // not finite.
      factors::NodeMatrix P_updated;
      const bool held = fix_.has_value();  // before the heading: no solve (nothing is written from it)
      if (!turned && (held || (unsolved_ < static_cast<std::size_t>(std::max(options_.window_solve_every, 1)) &&
                               k + 1 < sched_.nodes.size() && newestMayWait())) &&
          graph_.updateNewest(P_pred, &P_updated)) {
        newest_ = estimateOf(graph_.node(graph_.size() - 1), P_updated);
      } else {
        // The first solve after the turn moves every held node: to convergence, as the batch, before
        // the nodes start leaving with that linearization.
        solveNewest(turned);
        if (!stats_.failure.empty()) return;
      }
      if (sched_.intervals[k - 1].output_at_end.back()) realtime_(newest_.state, newest_.P);
      while (!fix_ && graph_.size() > 1 &&
             secondsBetween(graph_.node(0).t, graph_.node(graph_.size() - 1).t) >
                 options_.window_s) {
        leaveOldest();
      }
    }
    if (fix_ && stats_.failure.empty()) {
      stats_.failure = "the heading fix at t = " + std::to_string(fix_->t.seconds()) + " s is after the last node";
    }
    if (!stats_.failure.empty()) return;  // nothing more to emit: the caller discards the outputs
    // The realtime tail after the last node, then the last window, fully smoothed.
    propagateInterval(mech_rt_, newest_.state, sched_.tail, true,
                      [&](const NavState& s) { emitRealtime(s, newest_); });
    flush();
    stats_.lagged_rows_s = lagged_rows_.finish();
  }

 private:
  // SmootherOptions::window_heading_fix: every node turned to the fix's heading (window_heading.h).
  void turnToHeading() {
    detail::turnAboutVertical(graph_, fix_->yaw, options_.p_b_a_b);
    graph_.addInitialPrior(P0_);  // re-centred on the turned first node, its yaw std still open
    fix_.reset();
  }

  void emitRealtime(const NavState& s, const NodeEstimate& from) {
    ins::FullState row;
    row.nav = s;
    row.sensors = from.state.sensors;
    realtime_(row, from.P);
  }

  // Whether the newest node may go unsolved: the last solve converged, and the node and the
  // one before it have GNSS (the first epoch after a gap is solved: it reaches back to the nodes
  // about to leave), or it has no
  // measurement at all (no NHC or ZUPT/ZARU of its own or in the interval before it, which the
  // filter update has not).
  bool newestMayWait() const {
    const auto gnss = [](const ChainNode& n) { return n.gnss_position.active || n.gnss_velocity.active; };
    const ChainNode& n = graph_.node(graph_.size() - 1);
    const ChainNode& prev = graph_.node(graph_.size() - 2);
    if (!converged_) return false;  // the last solve stopped at the iteration limit: go on
    if (gnss(n)) return gnss(prev);
    return !(n.nhc || n.zupt || !prev.nhc_between.empty() || !prev.zupt_between.empty());
  }

  // The new node's GNSS against its prediction (rejections counted, gate re-opened as the
  // filter's).
  void gateGnss(const NodeSpec& spec, const factors::NodeMatrix& P_pred) {
    if (spec.gnss_index < 0) return;
    const bool force = consecutive_rejections_ >= options_.gate_reopen_after;
    const GnssGate g = graph_.addGnssFactorsPredicted(spec, P_pred, force);
    stats_.outliers.position_gated += g.position_rejected ? 1 : 0;
    stats_.outliers.velocity_gated += g.velocity_rejected ? 1 : 0;
    if (force) ++stats_.gate_reopened;
    consecutive_rejections_ =
        (g.position_rejected || g.velocity_rejected) ? consecutive_rejections_ + 1 : 0;
  }

  void solveNewest(bool to_convergence = false) {
    const double t0 = threadCpuSeconds();
    int iterations = 0;
    const auto solve = [&](int max_iterations) {
      const ceres::Solver::Summary s =
          graph_.solve(max_iterations, options_.window_function_tolerance,
                       options_.window_model_stop ? options_.window_function_tolerance : 0.0,
                       options_.window_newton_stop ? &newton_ : nullptr);
      iterations += static_cast<int>(s.iterations.size());
      ++stats_.solves;
      stats_.not_converged += s.termination_type == ceres::NO_CONVERGENCE ? 1 : 0;
      stats_.newton_stops += newton_.stopped ? 1 : 0;
      converged_ = s.termination_type != ceres::NO_CONVERGENCE;
      // A failed solve (ChainGraph::solve: also a non-finite state or cost) or a non-finite cost
      // stops the run: its state is never used.
      if (stats_.failure.empty() && (!s.IsSolutionUsable() || !std::isfinite(s.final_cost))) {
        const std::size_t k = first_index_ + graph_.size() - 1;
        stats_.failure = "the solve at node " + std::to_string(k) + " (t = " +
                         std::to_string(sched_.nodes[k].t.seconds()) + " s) failed: " +
                         (s.IsSolutionUsable() ? "its cost is not finite" : s.message);
      }
    };
    solve(to_convergence ? std::max(options_.max_iterations, options_.window_max_iterations)
                         : options_.window_max_iterations);
    if (!stats_.failure.empty()) return;
    // The GNSS of every node added since the last solve.
    const OutlierCounts c =
        graph_.testGnss(graph_.size() - std::min(unsolved_, graph_.size()), graph_.size());
    unsolved_ = 0;
    add(c);
    const std::size_t re = graph_.reintegrateWhereNeeded();
    stats_.reintegrated += re;
    if (re > 0 ||
        c.position_dropped + c.position_reweighted + c.velocity_dropped + c.velocity_reweighted > 0)
      solve(options_.window_max_iterations);
    if (!stats_.failure.empty()) return;
    const double dt = threadCpuSeconds() - t0;
    stats_.solve_s += dt;
    stats_.node_solve_s.push_back(dt);
    stats_.node_iterations.push_back(iterations);
    stats_.iterations += static_cast<std::size_t>(iterations);
    const double t1 = threadCpuSeconds();
    bool ok = true;
    // The last solve's Newton test linearized at its final values (the same numbers as a fresh
    // linearization): reused.
    if (newton_.valid) {
      info_ = std::move(newton_.info);
      newest_ = estimateOf(graph_.node(graph_.size() - 1), covarianceOf(newton_.sweep, &ok));
      newton_.valid = false;
    } else {
      info_ = graph_.linearize();
      newest_ = estimateOf(graph_.node(graph_.size() - 1), lastNodeCovariance(info_, &ok));
    }
    stats_.covariance_failures += ok ? 0 : 1;
    stats_.covariance_s += threadCpuSeconds() - t1;
  }

  void add(const OutlierCounts& c) {
    OutlierCounts& o = stats_.outliers;
    o.position_tested += c.position_tested;
    o.position_dropped += c.position_dropped;
    o.position_reweighted += c.position_reweighted;
    o.velocity_tested += c.velocity_tested;
    o.velocity_dropped += c.velocity_dropped;
    o.velocity_reweighted += c.velocity_reweighted;
  }

  // Writes the oldest node's rows (its own and those up to the next node) and marginalizes it.
  void leaveOldest() {
    const double t0 = threadCpuSeconds();
    bool ok = true;
    // The information of the last solve (its nodes: the newer ones not solved since add no
    // information 30 s back), less the nodes that left since (eliminateFirstNode below).
    if (info_.diagonal.size() < 2) info_ = graph_.linearize();
    const NodeEstimate e = estimateOf(graph_.node(0), firstNodeCovarianceKeepingSweep(info_, &ok));
    // The chain's information without the node, at the same linearization: what the
    // marginalization below keeps as the next node's prior.
    eliminateFirstNode(info_, &ok);
    stats_.covariance_failures += ok ? 0 : 1;
    const double t1 = threadCpuSeconds();
    stats_.covariance_s += t1 - t0;
    lagged_rows_.push(e, nullptr, first_index_);
    const double t2 = threadCpuSeconds();
    graph_.marginalizeOldest();
    stats_.marginalization_s += threadCpuSeconds() - t2;
    ++first_index_;
    ++stats_.marginalized;
  }

  void flush() {
    bool ok = true;
    const std::vector<factors::NodeMatrix> cov = chainCovariances(graph_.linearize(), &ok);
    stats_.covariance_failures += ok ? 0 : 1;
    std::vector<NodeEstimate> est;
    for (std::size_t k = 0; k < graph_.size(); ++k)
      est.push_back(estimateOf(graph_.node(k), cov[k]));
    for (std::size_t k = 0; k < est.size(); ++k) {
      lagged_rows_.push(est[k], k + 1 < est.size() ? &est[k + 1] : nullptr, first_index_ + k);
    }
  }

  const NodeSchedule& sched_;
  const SmootherOptions& options_;
  const OutputSink& realtime_;
  WindowStats& stats_;
  ChainGraph graph_;
  ins::Strapdown mech_rt_;
  detail::LaggedRows lagged_rows_;  // the leaving nodes' rows, on a second thread
  NodeEstimate newest_;
  // The linearization after the last solve, the nodes that left since eliminated: the first
  // info_.diagonal.size() nodes of the graph.
  ChainInformation info_;
  ChainGraph::NewtonCheck newton_;  // the last solve's linearization at its final values
  int consecutive_rejections_ = 0;
  std::size_t unsolved_ = 1;  // nodes added since the last solve
  bool converged_ = true;     // the last solve did not stop at the iteration limit
  std::size_t first_index_ = 0;  // schedule index of the window's oldest node
  std::optional<SmootherOptions::HeadingFix> fix_;  // pending: the nodes are held and not yet turned
  ins::StateMatrix P0_;
};

}  // namespace

WindowStats runWindow(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                      const ins::FullState& initial, const ins::StateMatrix& P0,
                      const SmootherOptions& options, const OutputSink& lagged,
                      const OutputSink& realtime) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = threadCpuSeconds();
  WindowStats stats;
  const NodeSchedule sched = buildSchedule(log, gnss, initial.nav.t, options);
  stats.nodes = sched.nodes.size();
  stats.gnss_nodes = sched.gnss_nodes;
  stats.outage_nodes = sched.outage_nodes;
  for (const NodeSpec& n : sched.nodes) {
    if (n.gnss_index >= 0) stats.gnss_used.push_back(n.t);
  }
  std::optional<Timestamp> first_row;
  if (options.window_heading_fix) first_row = options.window_heading_fix->t;
  const OutputSink lagged_rows = detail::rowsFrom(lagged, first_row);
  const OutputSink realtime_rows = detail::rowsFrom(realtime, first_row);
  Window window(sched, gnss, initial, options, lagged_rows, realtime_rows, stats);
  window.run(initial, P0);
  stats.total_s = threadCpuSeconds() - c0;
  stats.wall_s = detail::secondsSince(t0);
  return stats;
}

}  // namespace tandem::smoother
