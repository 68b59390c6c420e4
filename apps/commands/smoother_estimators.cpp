#include "commands/smoother_estimators.h"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>

#include <filesystem>

#include "commands/calibration_outputs.h"
#include "commands/estimate_columns.h"
#include "commands/estimate_stream.h"
#include "tandem/core/rotation.h"
#include "tandem/config/calibration_config.h"
#include "tandem/io/trajectory_io.h"
#include "tandem/smoother/batch.h"
#include "tandem/smoother/sliding_window.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool wants(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Keep freed memory in the heap: Ceres allocates its per-solve buffers afresh,
// and with glibc's defaults every window solve page-faults them in again
// (about half of the window's time). A process-wide allocator setting, so the app sets it.
void keepFreedMemory() {
  static const bool done = [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_TOP_PAD, 64 << 20);
    return true;
  }();
  (void)done;
}

// A sink that writes the filter's CSV columns (formatted on the stream's thread).
smoother::OutputSink csvSink(EstimateStream& rows) {
  return [&rows](const ins::FullState& s, const ekf::StateMatrix& P) {
    rows.push(s, P.topLeftCorner<ekf::kNavDim, ekf::kNavDim>());
  };
}

// A sink that keeps the trajectory in memory.
smoother::OutputSink memorySink(eval::EstimatedTrajectory& t, bool keep_covariance) {
  return [&t, keep_covariance](const ins::FullState& s, const ekf::StateMatrix& P) {
    t.states.push_back(s.nav);
    if (!keep_covariance) return;
    t.covariance.push_back(P.topLeftCorner<ekf::kNavDim, ekf::kNavDim>());
    eval::SensorEstimate e;
    e.value = imu::toVector(s.sensors);
    e.std = P.diagonal().tail<ekf::kSensorDim>().cwiseMax(0.0).cwiseSqrt();
    t.sensors.push_back(e);
  };
}


std::string batchSummary(const smoother::BatchStats& st, double seconds) {
  std::ostringstream s;
  s.precision(4);
  const smoother::OutlierCounts& c = st.outliers;
  s << st.nodes << " nodes (" << st.gnss_nodes << " at GNSS epochs, " << st.outage_nodes
    << " in gaps), " << st.solves << " solves, " << st.iterations << " iterations, "
    << (st.converged ? "converged" : "NOT converged") << ", cost " << st.initial_cost << " -> "
    << st.final_cost << "; GNSS chi-square: " << c.position_dropped + c.velocity_dropped
    << " dropped, " << c.position_reweighted + c.velocity_reweighted << " re-weighted of "
    << c.position_tested + c.velocity_tested << "; " << st.reintegrated
    << " re-integrations; ";
  if (st.zupt_factors + st.zupt_dropped > 0)
    s << "ZUPT/ZARU " << st.zupt_factors << " factors, " << st.zupt_dropped << " static epochs dropped; ";
  s << "covariance " << st.covariance_method
    << (st.covariance_ok ? "" : " (not positive definite somewhere)") << " (" << seconds << " s)";
  return s.str();
}

// The window has no calibration (the batch's): its options without it.
smoother::SmootherOptions withoutCalibration(smoother::SmootherOptions o) {
  o.calibrate = smoother::CalibrationOptions{};
  return o;
}

// Where the window begins: at a static start before the heading was found (its yaw held open until
// the heading estimator's epoch, SmootherOptions::window_heading_fix), else where the filter does.
struct WindowStart {
  const ins::FullState& state;
  const ekf::StateMatrix& P;
  smoother::SmootherOptions options;
};
WindowStart windowStart(const FilterSetup& start, const smoother::SmootherOptions& o) {
  smoother::SmootherOptions options = withoutCalibration(o);
  if (!start.before_heading) return {start.state, start.P, options};
  options.window_heading_fix = smoother::SmootherOptions::HeadingFix{start.state.nav.t,
                                                                     eulerFromQuat(start.state.nav.q_n_b).z()};
  return {start.before_heading->state, start.before_heading->P, options};
}

}  // namespace

std::string windowSummary(const smoother::WindowStats& st, const smoother::SmootherOptions& o) {
  std::ostringstream s;
  s.precision(3);
  const smoother::OutlierCounts& c = st.outliers;
  s << st.nodes << " nodes (" << st.gnss_nodes << " at GNSS epochs, " << st.outage_nodes
    << " in gaps), " << o.window_s << " s window, " << st.solves << " solves, "
    << static_cast<double>(st.iterations) / std::max<std::size_t>(st.nodes, 1) << " iterations and "
    << 1e3 * st.solve_s / std::max<std::size_t>(st.nodes, 1) << " ms CPU of solver per node, "
    << 1e3 * st.total_s / std::max<std::size_t>(st.nodes, 1)
    << " ms CPU per node in all (+ " << 1e3 * st.lagged_rows_s / std::max<std::size_t>(st.nodes, 1)
    << " on the lagged rows' thread); GNSS: " << c.position_gated + c.velocity_gated
    << " rejected by the innovation gate (" << st.gate_reopened << " re-opened), "
    << c.position_dropped + c.velocity_dropped << " dropped and "
    << c.position_reweighted + c.velocity_reweighted << " re-weighted by the chi-square test; "
    << st.reintegrated << " re-integrations; " << st.marginalized << " nodes marginalized";
  if (o.zupt) s << "; ZUPT/ZARU " << st.zupt_factors << " factors, " << st.zupt_dropped << " static epochs dropped";
  if (st.not_converged > 0) s << "; " << st.not_converged << " solves stopped at the iteration limit";
  if (st.newton_stops > 0) s << "; " << st.newton_stops << " solves ended by the Newton decrement test";
  if (st.covariance_failures > 0) s << "; " << st.covariance_failures << " covariances not positive definite";
  if (o.window_heading_fix) {
    s.precision(10);
    s << "; began at the static start with its yaw open, turned to the heading at " << o.window_heading_fix->t.seconds()
      << " s (no rows before)";
    s.precision(3);
  }
  s << " (" << st.wall_s << " s)";
  return s.str();
}

Result<smoother::SmootherOptions> smootherOptions(const config::RunConfig& config,
                                                  const FilterSetup& setup) {
  const config::SmootherConfig& sc = config.smoother;
  smoother::SmootherOptions o;
  static_cast<ins::MeasurementOptions&>(o) = setup.options;  // the filter's measurement model, read once
  o.outage_node_spacing_s = sc.outage_node_spacing_s;
  o.loss = sc.robust_loss == "cauchy" ? smoother::RobustLoss::kCauchy
           : sc.robust_loss == "none" ? smoother::RobustLoss::kNone
                                      : smoother::RobustLoss::kHuber;
  o.loss_scale = sc.loss_scale;
  o.chi2_probability = sc.chi2_probability;
  o.outlier_action = sc.outlier_action == "reweight" ? smoother::OutlierAction::kReweight
                                                     : smoother::OutlierAction::kDrop;
  o.max_iterations = sc.max_iterations;
  o.function_tolerance = sc.function_tolerance;
  o.num_threads = sc.num_threads;
  o.covariance = sc.covariance == "ceres"  ? smoother::CovarianceMethod::kCeres
                 : sc.covariance == "none" ? smoother::CovarianceMethod::kNone
                                           : smoother::CovarianceMethod::kChain;
  o.initializer = sc.initializer == "dead_reckoning" ? smoother::BatchInitializer::kDeadReckoning
                                                     : smoother::BatchInitializer::kFilter;
  o.window_s = sc.window_s;
  o.window_max_iterations = sc.window_max_iterations;
  o.window_function_tolerance = sc.window_function_tolerance;
  o.window_solve_every = sc.window_solve_every;
  o.window_model_stop = sc.window_model_stop;
  o.window_newton_stop = sc.window_newton_stop;
  const config::CalibrateConfig& cal = config.calibrate;
  o.calibrate.time_offset = cal.time_offset;
  o.calibrate.lever_arm = cal.lever_arm;
  o.calibrate.time_offset0 = config.imu.time_offset_s;
  o.calibrate.time_offset_prior = config.imu.time_offset_s;
  o.calibrate.time_offset_std = cal.time_offset_std;
  o.calibrate.lever_arm_std = cal.lever_arm_std;
  o.calibrate.mounting = cal.mounting && o.nhc;  // seen through the NHC only
  o.calibrate.mounting_std = cal.mounting_std;
  return o;
}

Status runSmootherEstimators(const config::RunConfig& config, const RunInputs& inputs,
                             const SmootherOutputs& outputs, std::ostream& out) {
  keepFreedMemory();
  auto setup = filterSetup(config, inputs);
  if (!setup) return setup.error();
  auto options = smootherOptions(config, setup.value());
  if (!options) return options.error();
  const smoother::SmootherOptions& o = options.value();
  const FilterSetup& start = setup.value();
  out << "smoother: start at " << start.state.nav.t.seconds() << " s: " << start.how << "\n";
  const auto open = [](const std::string& path) {
    return io::TrajectoryWriter::open(path, io::TrajectoryWriter::Format::kTandemCsv,
                                      estimateColumnNames());
  };
  if (!outputs.window_path.empty() || !outputs.window_rt_path.empty()) {
    std::optional<io::TrajectoryWriter> lag, rt;
    if (!outputs.window_path.empty()) {
      auto w = open(outputs.window_path);
      if (!w) return w.error();
      lag.emplace(std::move(w).value());
    }
    if (!outputs.window_rt_path.empty()) {
      auto w = open(outputs.window_rt_path);
      if (!w) return w.error();
      rt.emplace(std::move(w).value());
    }
    std::optional<EstimateStream> lag_rows, rt_rows;
    if (lag) lag_rows.emplace(*lag);
    if (rt) rt_rows.emplace(*rt);
    const smoother::OutputSink none = [](const ins::FullState&, const ekf::StateMatrix&) {};
    const WindowStart from = windowStart(start, o);
    const smoother::WindowStats st = smoother::runWindow(inputs.imu, inputs.gnss, from.state, from.P, from.options,
                                                         lag ? csvSink(*lag_rows) : none, rt ? csvSink(*rt_rows) : none);
    if (!st.failure.empty()) return Error{"window: " + st.failure + "; nothing written"};
    if (lag_rows) lag_rows->finish();
    if (rt_rows) rt_rows->finish();
    if (lag) {
      if (Status s = lag->commit(); !s) return s;
    }
    if (rt) {
      if (Status s = rt->commit(); !s) return s;
    }
    out << "window: " << windowSummary(st, from.options) << "\n";
  }
  if (!outputs.batch_path.empty()) {
    const auto t0 = Clock::now();
    const smoother::BatchResult r =
        smoother::runBatch(inputs.imu, inputs.gnss, start.state, start.P, o);
    if (!r.stats.failure.empty()) return Error{"batch: " + r.stats.failure + "; nothing written"};
    auto w = open(outputs.batch_path);
    if (!w) return w.error();
    {
      EstimateStream rows(w.value());
      smoother::emitBatchOutput(r, csvSink(rows));
      rows.finish();  // before the commit below: a writer thread's failure is thrown here
    }
    const bool calibration_files = r.calibration && !outputs.calibration_path.empty();
    if (calibration_files) {
      if (Status s = writeCalibrationOutputs(config, *r.calibration, outputs); !s) return s;
    }
    if (Status s = w.value().commit(); !s) {
      if (calibration_files) {
        std::error_code ignored;
        std::filesystem::remove(outputs.calibration_path, ignored);
        std::filesystem::remove(outputs.calibrated_config_path, ignored);
      }
      return s;
    }
    out << "batch: " << batchSummary(r.stats, secondsSince(t0)) << "\n";
    if (r.calibration) out << calibrationSummary(*r.calibration, r.stats.calibration_passes) << "\n";
  }
  return Ok{};
}

Result<std::vector<EstimatorOutput>> runSmootherFamily(const EstimatorContext& context,
                                                       const std::vector<std::string>& members) {
  keepFreedMemory();
  auto options = smootherOptions(context.config, context.setup);
  if (!options) return options.error();
  const smoother::SmootherOptions& o = options.value();
  const FilterSetup& start = context.setup;
  std::vector<EstimatorOutput> v;
  if (wants(members, "window") || wants(members, "window_rt")) {
    const auto t0 = Clock::now();
    EstimatorOutput lag, rt;
    lag.trajectory.name = "window";
    rt.trajectory.name = "window_rt";
    const WindowStart from = windowStart(start, o);
    const smoother::WindowStats st =
        smoother::runWindow(context.inputs.imu, context.inputs.gnss, from.state, from.P, from.options,
                            memorySink(lag.trajectory, context.keep_covariance),
                            memorySink(rt.trajectory, context.keep_covariance));
    if (!st.failure.empty()) return Error{"window: " + st.failure};
    const double seconds = secondsSince(t0);
    for (EstimatorOutput* e : {&lag, &rt}) {
      e->run_time_s = seconds;
      e->summary = windowSummary(st, from.options);
      e->gnss_used = st.gnss_used;
    }
    if (wants(members, "window")) v.push_back(std::move(lag));
    if (wants(members, "window_rt")) v.push_back(std::move(rt));
  }
  if (wants(members, "batch")) {
    const auto t0 = Clock::now();
    EstimatorOutput b;
    b.trajectory.name = "batch";
    const smoother::BatchResult r =
        smoother::runBatch(context.inputs.imu, context.inputs.gnss, start.state, start.P, o);
    if (!r.stats.failure.empty()) return Error{"batch: " + r.stats.failure};
    smoother::emitBatchOutput(r, memorySink(b.trajectory, context.keep_covariance));
    b.run_time_s = secondsSince(t0);
    b.summary = batchSummary(r.stats, b.run_time_s);
    if (r.calibration) b.summary += "; " + calibrationSummary(*r.calibration, r.stats.calibration_passes);
    for (const smoother::NodeSpec& n : r.schedule.nodes) {
      if (n.gnss_index >= 0) b.gnss_used.push_back(n.t);
    }
    v.push_back(std::move(b));
  }
  return v;
}

}  // namespace tandem::app
