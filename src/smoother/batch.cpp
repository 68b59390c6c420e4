#include "tandem/smoother/batch.h"

#include <chrono>
#include <exception>
#include <thread>

#include "tandem/core/assert.h"
#include "tandem/geodesy/earth.h"
#include "batch_covariance.h"
#include "node_feed.h"
#include "run_clock.h"

namespace tandem::smoother {
namespace {

using detail::secondsSince;

void accumulateSummary(const ceres::Solver::Summary& s, BatchStats& stats) {
  if (stats.solves == 0) {
    stats.initial_cost = s.initial_cost;
    stats.solver_report = s.FullReport();
  }
  ++stats.solves;
  stats.iterations += static_cast<int>(s.iterations.size());
  stats.final_cost = s.final_cost;
  stats.converged = s.termination_type == ceres::CONVERGENCE;
  if (s.termination_type == ceres::FAILURE && stats.failure.empty()) stats.failure = s.message;
}


}  // namespace

namespace {

BatchResult runBatchOnce(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                         const ins::FullState& initial, const ins::StateMatrix& P0,
                         const SmootherOptions& options) {
  const auto t_build = std::chrono::steady_clock::now();
  BatchResult result;
  result.schedule = buildSchedule(log, gnss, initial.nav.t, options);
  const NodeSchedule& sched = result.schedule;
  BatchStats& stats = result.stats;
  stats.nodes = sched.nodes.size();
  stats.gnss_nodes = sched.gnss_nodes;
  stats.outage_nodes = sched.outage_nodes;
  if (!P0.allFinite()) {
    stats.failure = "the initial covariance is not finite";
    return result;
  }
  ChainGraph graph(options, gnss);
  // The nodes go into the graph (preintegration, factors) on a second thread while the initializing
  // filter runs: each node as soon as the filter has passed it (detail::NodeFeed). The same graph as
  // adding them after the filter, in the same order.
  detail::NodeFeed feed(sched.nodes.size());
  std::exception_ptr build_error;
  std::thread builder([&] {
    try {
      for (std::size_t k = 0; k < feed.size(); ++k) {
        const ins::FullState* value = feed.wait(k);
        if (value == nullptr) return;  // the filter stopped (its exception is rethrown below)
        if (!ins::isFinite(*value)) {  // Ceres aborts on a non-finite parameter block
          stats.failure = "the initial value of node " + std::to_string(k) + " (t = " +
                          std::to_string(sched.nodes[k].t.seconds()) + " s) is not finite";
          return;
        }
        graph.addNode(sched.nodes[k], *value, k > 0 ? &sched.intervals[k - 1] : nullptr);
      }
    } catch (...) {
      build_error = std::current_exception();
    }
  });
  const NodeValueSink publish = [&feed](std::size_t k, const ins::FullState& s) { feed.publish(k, s); };
  try {
    if (options.initializer == BatchInitializer::kFilter) {
      filterNodes(sched, log, gnss, initial, P0, options, publish);
    } else {
      const std::vector<ins::FullState> dead_reckoned = deadReckonedNodes(sched, gnss, initial, options);
      for (std::size_t k = 0; k < dead_reckoned.size(); ++k) publish(k, dead_reckoned[k]);
    }
  } catch (...) {
    feed.close();
    builder.join();
    throw;
  }
  feed.close();
  builder.join();
  if (build_error) std::rethrow_exception(build_error);
  if (!stats.failure.empty()) return result;
  // The prior is about the configured initial state, not the dead-reckoned node 0 (they are equal).
  graph.addInitialPrior(P0);
  stats.zupt_factors = graph.zuptFactors();
  stats.zupt_dropped = graph.zuptDropped();
  stats.build_s = secondsSince(t_build);

  const auto t_solve = std::chrono::steady_clock::now();
  accumulateSummary(graph.solve(options.max_iterations, options.function_tolerance), stats);
  if (!stats.failure.empty()) return result;
  for (int round = 0; round < options.max_reintegration_rounds; ++round) {
    const std::size_t n = graph.reintegrateWhereNeeded();
    stats.reintegrated += n;
    if (n == 0) break;
    accumulateSummary(graph.solve(options.max_iterations, options.function_tolerance), stats);
  }
  stats.outliers = graph.testGnss(0, graph.size());
  const OutlierCounts& o = stats.outliers;
  if (o.position_dropped + o.position_reweighted + o.velocity_dropped + o.velocity_reweighted > 0) {
    accumulateSummary(graph.solve(options.max_iterations, options.function_tolerance), stats);
  }
  stats.solve_s = secondsSince(t_solve);
  if (!stats.failure.empty()) return result;

  const auto t_cov = std::chrono::steady_clock::now();
  result.nodes.resize(graph.size());
  for (std::size_t k = 0; k < graph.size(); ++k) {
    result.nodes[k].t = graph.node(k).t;
    result.nodes[k].state = graph.node(k).state();
  }
  stats.covariance_method = "none";
  if (options.covariance != CovarianceMethod::kNone) {
    bool done = false;
    if (options.covariance == CovarianceMethod::kCeres) {
      done = detail::ceresCovariances(graph, options, result.nodes);
      stats.covariance_method = done ? "ceres" : "chain (ceres::Covariance failed)";
      stats.covariance_ok = done;
    } else {
      stats.covariance_method = "chain";
    }
    if (!done) {
      bool ok = true;
      const std::vector<factors::NodeMatrix> cov = chainCovariances(graph.linearize(), &ok);
      for (std::size_t k = 0; k < cov.size(); ++k) {
        result.nodes[k].P = cov[k];
        result.nodes[k].has_covariance = true;
      }
      stats.covariance_ok = ok;
    }
  }
  stats.covariance_s = secondsSince(t_cov);
  if (graph.calibrating()) result.calibration = detail::calibrationResult(graph, options);
  return result;
}

}  // namespace

// With the time offset estimated: while the estimate is far from the offset the
// graph is linearized about (the first-order shift of core/antenna_model.h
// loses accuracy as delta^2 and, for the lever arm's rotation, delta), move the
// GNSS epochs by the difference on the IMU time (an epoch stamped t_g belongs to
// the IMU stamp t_g - delta: the IMU log, the start and the output epochs stay)
// and solve again, the prior staying on the configured value. Each later pass
// starts (its filter initialization, the blocks' initial values, the GNSS
// velocity's a_n) from the previous pass's lever arm and mounting, the priors
// staying at the config's: a wrong mounting otherwise leaves the initial
// attitude, and through a_n the time offset's model, off by as much.
BatchResult runBatch(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                     const ins::FullState& initial, const ins::StateMatrix& P0,
                     const SmootherOptions& options) {
  BatchResult result = runBatchOnce(log, gnss, initial, P0, options);
  const CalibrationOptions& c = options.calibrate;
  result.stats.calibration_passes = c.any() ? 1 : 0;
  if (!c.time_offset) return result;
  SmootherOptions o = options;
  std::vector<GnssEpoch> moved = gnss;
  int passes = 1;
  double build_s = result.stats.build_s, solve_s = result.stats.solve_s;
  for (int k = 0; k < c.max_relinearizations && result.stats.failure.empty() && result.calibration;
       ++k) {
    const double shift = result.calibration->time_offset_s - o.calibrate.time_offset0;
    if (!(std::abs(shift) > c.relinearize_above_s)) break;
    const std::int64_t shift_ns = std::llround(shift * 1e9);
    for (GnssEpoch& e : moved) e.t = e.t.plusNanoseconds(-shift_ns);
    o.calibrate.time_offset0 += static_cast<double>(shift_ns) * 1e-9;
    if (c.lever_arm) {
      o.calibrate.lever_arm_prior = c.lever_arm_prior.value_or(options.p_b_a_b);
      o.p_b_a_b = result.calibration->lever_arm_m;
    }
    if (result.calibration->mounting) {
      o.calibrate.mounting_prior_R_v_b = c.mounting_prior_R_v_b.value_or(options.nhc_R_v_b);
      o.nhc_R_v_b = result.calibration->R_v_b;
    }
    // The start's position came from the GNSS epoch stamped t0 (an alignment), which now sits at
    // t0 - s on the IMU time (s, the shift so far): the state at t0 is that plus v s.
    ins::FullState start = initial;
    start.nav.p_llh = geodesy::llhPlusNed(
        initial.nav.p_llh, initial.nav.v_eb_n * (o.calibrate.time_offset0 - c.time_offset0));
    BatchResult next = runBatchOnce(log, moved, start, P0, o);
    if (!next.stats.failure.empty()) break;  // keep the last good solve
    result = std::move(next);
    ++passes;
    build_s += result.stats.build_s;
    solve_s += result.stats.solve_s;
  }
  result.stats.calibration_passes = passes;
  result.stats.build_s = build_s;
  result.stats.solve_s = solve_s;
  return result;
}

void emitBatchOutput(const BatchResult& result, const OutputSink& sink) {
  const NodeSchedule& sched = result.schedule;
  ins::Strapdown mech(result.nodes.front().state.nav);
  for (std::size_t k = 0; k < result.nodes.size(); ++k) {
    const bool last = k + 1 == result.nodes.size();
    const bool node_row = k > 0 && sched.intervals[k - 1].output_at_end.back() != 0;
    const IntervalData& interval = last ? sched.tail : sched.intervals[k];
    emitNodeRows(mech, result.nodes[k], last ? nullptr : &result.nodes[k + 1], interval, node_row,
                 last, sink);
  }
}

}  // namespace tandem::smoother
