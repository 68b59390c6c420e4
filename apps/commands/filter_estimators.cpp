#include "commands/filter_estimators.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>

#include "commands/calibration_outputs.h"
#include "commands/estimate_columns.h"
#include "commands/estimate_stream.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/ekf/rts.h"
#include "tandem/imu/imu_conversion.h"
#include "tandem/imu/imu_model.h"
#include "tandem/ins/alignment.h"
#include "tandem/config/calibration_config.h"
#include "tandem/config/config.h"
#include "tandem/io/table_writer.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::app {
namespace {

// The configured initial sensor errors (initial.gyro_bias_deg_h, ...): the prior mean.
imu::SensorErrors initialSensors(const config::InitialConfig& ini) {
  imu::SensorErrors s;
  s.gyro_bias = ini.gyro_bias;
  s.accel_bias = ini.accel_bias;
  s.gyro_scale = ini.gyro_scale;
  s.accel_scale = ini.accel_scale;
  return s;
}

// The filter's options from the run config (it has a gnss section): the measurement model every
// estimator shares and the filter's own keys.
ekf::EkfOptions filterOptions(const config::RunConfig& config) {
  ekf::EkfOptions options;
  const config::EkfConfig& c = config.ekf;
  options.mode = c.mode == "feedforward" ? ekf::EkfOptions::Mode::kFeedforward : ekf::EkfOptions::Mode::kFeedback;
  options.noise = config.imu.noise;
  options.p_b_a_b = config.gnss->p_b_a_b;
  options.use_velocity = config.gnss->use_velocity;
  options.gate_probability = c.gate_probability;
  options.gate_reopen_after = c.gate_reopen_after;
  options.float_std_factor = c.float_std_factor;
  options.single_std_factor = c.single_std_factor;
  options.lever_rate_window_s = c.lever_rate_window;
  options.nhc = c.nhc;
  options.nhc_std = c.nhc_std;
  options.nhc_p_b_c_b = c.nhc_p_b_c_b;
  options.nhc_R_v_b = quatFromEuler(c.nhc_mounting_rpy).toRotationMatrix();
  options.nhc_rate_hz = c.nhc_rate_hz;
  options.zupt = c.zupt;
  options.zupt_rate_hz = c.zupt_rate_hz;
  options.zupt_std = c.zupt_std;
  options.zaru_std = c.zaru_std;
  options.static_detector.window = c.static_window;
  options.static_detector.gyro_std = c.static_gyro_std;
  options.static_detector.accel_std = c.static_accel_std;
  options.static_detector.max_rate = c.static_max_rate;
  const config::CalibrateConfig& cal = config.calibrate;
  options.calibrate.time_offset = cal.time_offset;
  options.calibrate.lever_arm = cal.lever_arm;
  options.calibrate.time_offset_std = cal.time_offset_std;
  options.calibrate.lever_arm_std = cal.lever_arm_std;
  options.calibrate.mounting = cal.mounting && options.nhc;  // seen through the NHC only
  options.calibrate.mounting_std = cal.mounting_std;
  return options;
}

// The start (state and P0) for the filter with `options`: the config's state, or the alignment.
Result<FilterSetup> initialFilterState(const config::RunConfig& config, const RunInputs& inputs,
                                       const ekf::EkfOptions& options) {
  const config::InitialConfig& ini = config.initial;
  const config::EkfConfig& ekf_config = config.ekf;
  FilterSetup start;
  Eigen::Vector3d rpy_std = ini.rpy_std;
  start.state.sensors = initialSensors(ini);
  // Without an attitude the heading comes from the data (align: motion).
  if (ini.align == "none" && ini.rpy) {
    auto nav = initialState(config, inputs);
    if (!nav) return nav.error();
    start.state.nav = nav.value();
    start.how = "initial state from the config";
  } else {
    ins::AlignmentOptions a;
    a.method = ini.align == "static"  ? ins::AlignmentOptions::Method::kStatic
               : ini.align == "track" ? ins::AlignmentOptions::Method::kTrack
                                      : ins::AlignmentOptions::Method::kMotion;
    a.min_speed = ekf_config.align_min_speed;
    a.max_static_speed = ekf_config.align_static_speed;
    a.max_static_duration = ekf_config.align_max_static;
    a.gyrocompass = ekf_config.gyrocompass;
    a.gsf_models = ekf_config.gsf_models;
    a.gsf_yaw_std = ekf_config.gsf_yaw_std;
    a.gyro_bias_std = imu::initialSensorStd(options.noise).head<3>().maxCoeff();
    a.nhc = options.nhc && ekf_config.gsf_nhc;
    a.nhc_lateral_std = options.nhc_std.x();
    // With the mounting estimated, the NHC's frame is known only to its prior.
    if (options.calibrate.mounting) a.nhc_misalignment = std::hypot(a.nhc_misalignment, options.calibrate.mounting_std);
    a.nhc_R_v_b = options.nhc_R_v_b;
    a.p_b_a_b = options.p_b_a_b;
    // gnss.use_velocity: false — the receiver's velocities are not used by the alignment either.
    a.use_gnss_velocity = options.use_velocity;
    // initial.time_s given: align on the data from there on (a start anywhere in the log).
    if (ini.time_s) a.start = Timestamp::fromSeconds(*ini.time_s);
    auto aligned = ins::align(inputs.imu, inputs.gnss, a);
    if (!aligned) {
      return fileError(config.source_path, 0,
                       aligned.error().message + (ini.time_s ? " (initial.time_s)" : std::string()));
    }
    start.state.nav = aligned.value().state;
    start.state.sensors.gyro_bias += aligned.value().gyro_bias;
    start.how = aligned.value().method;
    start.heading_converged = aligned.value().heading_converged;
    if (const std::optional<NavState>& at_rest = aligned.value().levelled_start) {
      FilterSetup::BeforeHeading before;
      before.state.nav = *at_rest;
      before.state.sensors = start.state.sensors;
      const double uniform_heading_std = units::kPi / std::sqrt(3.0);  // of a heading uniform in (-pi, pi]
      before.P = ekf::initialCovariance(ini.pos_std_n, ini.vel_std_n,
                                        Eigen::Vector3d(rpy_std.x(), rpy_std.y(), uniform_heading_std), options.noise);
      start.before_heading = before;
    }
    // The estimated heading's own std replaces the configured yaw std.
    if (aligned.value().yaw_std) rpy_std.z() = *aligned.value().yaw_std;
  }
  start.P = ekf::initialCovariance(ini.pos_std_n, ini.vel_std_n, rpy_std, options.noise);
  return start;
}

// eval keeps its own copy of the layout (it does not depend on imu): the same offsets.
static_assert(eval::kGyroBias == imu::kGyroBias && eval::kAccelBias == imu::kAccelBias &&
              eval::kGyroScale == imu::kGyroScale && eval::kAccelScale == imu::kAccelScale);

eval::SensorEstimate sensorEstimate(const ekf::SensorErrors& s, const Eigen::Matrix<double, ekf::kSensorDim, 1>& var) {
  eval::SensorEstimate out;
  out.value = imu::toVector(s);
  out.std = var.cwiseMax(0.0).cwiseSqrt();
  return out;
}

// Keeps the forward filter's estimate at every output epoch (and reports progress).
class MemoryObserver : public ekf::FilterObserver {
 public:
  MemoryObserver(eval::EstimatedTrajectory* out, bool keep_covariance, Timestamp t0, Timestamp t1,
                 std::function<void(double)> progress)
      : out_(out), keep_covariance_(keep_covariance), t0_(t0), t1_(t1), progress_(std::move(progress)) {}
  void onOutput(const ekf::Ekf& ekf) override {
    if (out_ != nullptr) {
      const ins::FullState s = ekf.estimate();
      out_->states.push_back(s.nav);
      if (keep_covariance_) {
        const ekf::StateMatrix& P = ekf.covariance();
        out_->covariance.push_back(P.topLeftCorner<ekf::kNavDim, ekf::kNavDim>());
        out_->sensors.push_back(sensorEstimate(s.sensors, P.diagonal().tail<ekf::kSensorDim>()));
      }
    }
    if (progress_ && (++count_ & 1023u) == 0) {
      progress_(secondsBetween(t0_, ekf.time()) / std::max(secondsBetween(t0_, t1_), 1e-9));
    }
  }
  void onGnss(const ekf::Ekf& /*ekf*/, const GnssEpoch& epoch, const ekf::UpdateResult& /*r*/) override {
    gnss_used.push_back(epoch.t);
  }
  std::vector<Timestamp> gnss_used;

 private:
  eval::EstimatedTrajectory* out_;
  bool keep_covariance_;
  Timestamp t0_, t1_;
  std::function<void(double)> progress_;
  unsigned count_ = 0;
};

// Streams the forward filter's estimate at every output epoch, and each GNSS
// epoch's innovation test to the diagnostics table.
class CsvObserver : public ekf::FilterObserver {
 public:
  CsvObserver(EstimateStream* rows, io::TableWriter* innovations) : rows_(rows), innovations_(innovations) {}
  void onOutput(const ekf::Ekf& ekf) override {
    if (rows_ == nullptr) return;
    rows_->push(ekf.estimate(), ekf.covariance().topLeftCorner<ekf::kNavDim, ekf::kNavDim>());
  }
  void onGnss(const ekf::Ekf& ekf, const GnssEpoch& epoch, const ekf::UpdateResult& r) override {
    if (innovations_ == nullptr) return;
    row_.assign({ekf.time().seconds(), static_cast<double>(epoch.quality), static_cast<double>(r.dim), r.nis,
                 r.accepted ? 1.0 : 0.0, r.forced ? 1.0 : 0.0});
    for (int i = 0; i < ekf::kMaxMeasDim; ++i) row_.push_back(i < r.dim ? r.innovation[i] : 0.0);
    for (int i = 0; i < ekf::kMaxMeasDim; ++i) row_.push_back(i < r.dim ? r.innovation_std[i] : 0.0);
    innovations_->write(row_);
  }

  static std::vector<std::string> innovationColumns() {
    return {"time_s", "quality", "dim", "nis", "accepted", "forced",
            "y_n_m", "y_e_m", "y_d_m", "y_vn_m_s", "y_ve_m_s", "y_vd_m_s",
            "s_n_m", "s_e_m", "s_d_m", "s_vn_m_s", "s_ve_m_s", "s_vd_m_s"};
  }

 private:
  EstimateStream* rows_;
  io::TableWriter* innovations_;
  std::vector<double> row_;
};

// The forward run an RTS pass smooths when the filter estimated calibration states: a second one
// on the calibrated config (recalibratedRun), recorded.
struct RtsForward {
  std::optional<RecalibratedRun> second;
  std::optional<ekf::RtsRecorder> recorder;
  ekf::FilterRunSummary summary;
};

// A numerically broken run is an error naming where it broke, never a NaN trajectory.
Status runHealth(const ekf::FilterRunSummary& summary, const RunInputs& inputs) {
  if (!summary.failed) return Ok{};
  std::string where = "t = " + std::to_string(summary.failed_at.seconds()) + " s";
  if (summary.failed_sample < inputs.imu.size()) {
    where += ", IMU sample " + std::to_string(summary.failed_sample + 1) + " of " + std::to_string(inputs.imu.size()) +
             " (t = " + std::to_string(inputs.imu[summary.failed_sample].t.seconds()) + " s)";
  }
  return Error{"ekf: the state became non-finite in the " + summary.failure + " at " + where +
               "; nothing written (check the IMU values there and the config's noise and initial values)"};
}

// The RTS pass of a finite forward run is finite unless its covariances were singular: checked all the same.
Status smoothedHealth(const ekf::SmoothedEpoch& e) {
  const NavState& n = e.state.nav;
  if (!n.p_llh.allFinite() || !n.v_eb_n.allFinite() || !n.q_n_b.coeffs().allFinite() || !e.P_nav.allFinite()) {
    return Error{"rts: the smoothed state became non-finite at t = " + std::to_string(n.t.seconds()) +
                 " s; nothing written"};
  }
  return Ok{};
}

}  // namespace

Result<FilterSetup> insSetup(const config::RunConfig& config, const RunInputs& inputs) {
  if (config.gnss) return filterSetup(config, inputs);
  auto nav = initialState(config, inputs);
  if (!nav) return nav.error();
  FilterSetup setup;
  setup.state.nav = nav.value();
  setup.state.sensors = initialSensors(config.initial);
  setup.how = "initial state from the config";
  return setup;
}

Result<FilterSetup> filterSetup(const config::RunConfig& config, const RunInputs& inputs) {
  if (!config.gnss) return fileError(config.source_path, 0, "ekf/rts need a gnss section");
  const ekf::EkfOptions options = filterOptions(config);
  auto start = initialFilterState(config, inputs, options);
  if (!start) return start.error();
  FilterSetup setup = std::move(start).value();
  setup.options = options;
  setup.time_offset0 = config.imu.time_offset_s;
  return setup;
}

namespace {

Status runRecalibrated(const config::RunConfig& config, const RunInputs& inputs, const config::CalibrationEstimates& estimates,
                       RtsForward& rts) {
  auto run = recalibratedRun(config, inputs, estimates);
  if (!run) return run.error();
  rts.second.emplace(std::move(run).value());
  const FilterSetup& s = rts.second->setup;
  ekf::Ekf forward(s.state, s.P, s.options);
  rts.recorder.emplace(forward, s.options.noise, s.options.mode == ekf::EkfOptions::Mode::kFeedback,
                       &rts.second->inputs.imu);
  rts.summary = ekf::runFilter(rts.second->inputs.imu, rts.second->inputs.gnss, forward, *rts.recorder);
  return runHealth(rts.summary, rts.second->inputs);
}

}  // namespace

Result<RecalibratedRun> recalibratedRun(const config::RunConfig& config, const RunInputs& inputs,
                                        const config::CalibrationEstimates& estimates) {
  RecalibratedRun run;
  run.config = config::calibratedConfig(config, estimates);
  run.inputs = inputs;
  // The readers shifted the IMU stamps by the configured offset; shift them on by the estimate's change.
  const double shift = run.config.imu.time_offset_s - config.imu.time_offset_s;
  if (shift != 0.0) imu::shiftTime(shift, run.inputs.imu);
  auto setup = filterSetup(run.config, run.inputs);
  if (!setup) return setup.error();
  run.setup = std::move(setup).value();
  run.setup.options.calibrate = ekf::CalibrationStateOptions{};
  return run;
}

std::string filterSummaryText(const ekf::FilterRunSummary& summary, bool nhc) {
  std::ostringstream out;
  out << summary.outputs << " epochs, " << summary.gnss_epochs << " GNSS epochs: " << summary.stats.updates
      << " used, " << summary.stats.rejected << " rejected by the NIS gate, " << summary.stats.reopened
      << " accepted by the re-opened gate";
  if (nhc) {
    out << "; non-holonomic updates " << summary.stats.nhc_updates << " used, " << summary.stats.nhc_rejected
        << " rejected";
  }
  const ekf::EkfStats& st = summary.stats;
  if (st.zupt_updates + st.zupt_rejected > 0) {
    out << "; ZUPT/ZARU " << st.zupt_updates << " used, " << st.zupt_rejected << " not applied";
  }
  // Numerical health, each as what it is (never folded into one "repair" count).
  if (st.health_repairs > 0) out << "; a non-positive variance reset after " << st.health_repairs << " updates";
  if (st.singular_innovations > 0) {
    out << "; " << st.singular_innovations << " updates skipped (innovation covariance not positive definite)";
  }
  if (st.non_finite > 0) out << "; " << st.non_finite << " non-finite innovations refused";
  return out.str();
}

Status runFilterEstimators(const config::RunConfig& config, const RunInputs& inputs, const FilterOutputs& outputs,
                           std::ostream& out) {
  auto setup = filterSetup(config, inputs);
  if (!setup) return setup.error();
  const FilterSetup& start = setup.value();
  const ekf::EkfOptions& options = start.options;
  out << "ekf: start at " << start.state.nav.t.seconds() << " s: " << start.how << "\n";

  std::optional<io::TrajectoryWriter> writer;
  std::optional<io::TableWriter> innovations;
  if (!outputs.ekf_path.empty()) {
    auto w = io::TrajectoryWriter::open(outputs.ekf_path, io::TrajectoryWriter::Format::kTandemCsv,
                                        estimateColumnNames());
    if (!w) return w.error();
    writer.emplace(std::move(w).value());
  }
  if (!outputs.innovations_path.empty()) {
    auto w = io::TableWriter::open(outputs.innovations_path, CsvObserver::innovationColumns());
    if (!w) return w.error();
    innovations.emplace(std::move(w).value());
  }
  const auto t0 = std::chrono::steady_clock::now();
  ekf::Ekf filter(start.state, start.P, options);
  std::optional<EstimateStream> rows;  // formats ekf.csv on a second thread
  if (writer) rows.emplace(*writer);
  CsvObserver csv(rows ? &*rows : nullptr, innovations ? &*innovations : nullptr);
  // With calibration states the RTS pass smooths a second forward run with the filter's final estimates
  // (the smoothed estimate of a constant; see docs/ekf.md#calibration-states).
  const bool calibrating = options.calibrate.any();
  std::optional<ekf::RtsRecorder> recorder;
  if (!outputs.rts_path.empty() && !calibrating) {
    recorder.emplace(filter, options.noise, options.mode == ekf::EkfOptions::Mode::kFeedback, &inputs.imu);
  }
  std::vector<ekf::FilterObserver*> observers = {&csv};
  if (recorder) observers.push_back(&*recorder);
  ekf::ObserverFanout fan(observers);
  const ekf::FilterRunSummary summary = ekf::runFilter(inputs.imu, inputs.gnss, filter, fan);
  if (rows) rows->finish();
  if (Status st = runHealth(summary, inputs); !st) return st;  // the writers' temporaries go with them
  if (writer) {
    if (Status st = writer->commit(); !st) return st;
  }
  if (innovations) {
    if (Status st = innovations->commit(); !st) return st;
  }
  const double t_forward = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "ekf: " << filterSummaryText(summary, options.nhc) << " (" << t_forward << " s)\n";
  RtsForward second;  // with calibration states: the RTS pass's own forward run
  if (calibrating) {
    const config::CalibrationEstimates estimates = filterCalibrationEstimates(filter, config.imu.time_offset_s);
    out << calibrationSummary(estimates) << "\n";
    if (!outputs.calibration_path.empty()) {
      if (Status st = writeCalibrationOutputs(config, estimates, outputs.calibration_path,
                                              outputs.calibrated_config_path);
          !st) {
        return st;
      }
    }
    if (!outputs.rts_path.empty()) {
      if (Status st = runRecalibrated(config, inputs, estimates, second); !st) return st;
      out << "rts: a second forward run with the ekf's calibration: "
          << filterSummaryText(second.summary, second.second->setup.options.nhc) << "\n";
      recorder = std::move(second.recorder);
    }
  }

  if (recorder) {
    const auto t1 = std::chrono::steady_clock::now();
    std::size_t failed = 0, smoothed = 0;
    auto w = io::TrajectoryWriter::open(outputs.rts_path, io::TrajectoryWriter::Format::kTandemCsv,
                                        estimateColumnNames());
    if (!w) return w.error();
    Status health = Ok{};
    EstimateStream smoothed_rows(w.value());  // formats rts.csv on a second thread
    recorder->smooth(  // streamed in time order; a non-finite epoch stops it and nothing is committed
        [&](const ekf::SmoothedEpoch& e) {
          if (health = smoothedHealth(e); !health) return false;
          smoothed_rows.push(e.state, e.P_nav);
          ++smoothed;
          return true;
        },
        &failed);
    smoothed_rows.finish();
    if (!health) return health;
    if (Status st = w.value().commit(); !st) return st;
    out << "rts: " << smoothed << " epochs smoothed";
    if (failed > 0) out << ", " << failed << " updates with a non-positive-definite prior";
    out << " (" << std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() << " s)\n";
  }
  return Ok{};
}

Result<FilterRunResult> runFilterInMemory(const FilterSetup& setup, const RunInputs& inputs,
                                          const FilterRunRequest& request) {
  FilterRunResult result;
  if (inputs.imu.empty()) return Error{"no IMU samples"};
  const ekf::EkfOptions& options = setup.options;
  eval::EstimatedTrajectory forward;
  forward.name = "ekf";
  if (request.ekf) forward.states.reserve(inputs.imu.size());
  if (request.ekf && request.keep_covariance) {
    forward.covariance.reserve(inputs.imu.size());
    forward.sensors.reserve(inputs.imu.size());
  }
  const auto t0 = std::chrono::steady_clock::now();
  ekf::Ekf filter(setup.state, setup.P, options);
  MemoryObserver memory(request.ekf ? &forward : nullptr, request.keep_covariance, setup.state.nav.t,
                        inputs.imu.back().t, request.progress);
  const bool calibrating = options.calibrate.any();
  std::optional<ekf::RtsRecorder> recorder;
  if (request.rts && !calibrating) {
    recorder.emplace(filter, options.noise, options.mode == ekf::EkfOptions::Mode::kFeedback, &inputs.imu);
  }
  std::vector<ekf::FilterObserver*> observers = {&memory};
  if (recorder) observers.push_back(&*recorder);
  ekf::ObserverFanout fan(observers);
  result.summary = ekf::runFilter(inputs.imu, inputs.gnss, filter, fan);
  if (Status st = runHealth(result.summary, inputs); !st) return st.error();
  RtsForward second;
  if (calibrating) {
    result.calibration = filterCalibrationEstimates(filter, setup.time_offset0);
    if (request.rts) {
      if (request.config == nullptr) return Error{"rts with calibration states needs the run config"};
      if (Status st = runRecalibrated(*request.config, inputs, *result.calibration, second); !st) return st.error();
      recorder = std::move(second.recorder);
    }
  }
  result.forward_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.gnss_used = std::move(memory.gnss_used);
  if (request.ekf) result.ekf = std::move(forward);
  if (recorder) {
    const auto t1 = std::chrono::steady_clock::now();
    eval::EstimatedTrajectory rts;
    rts.name = "rts";
    rts.states.reserve(result.summary.outputs);
    if (request.keep_covariance) {
      rts.covariance.reserve(result.summary.outputs);
      rts.sensors.reserve(result.summary.outputs);
    }
    Status health = Ok{};
    recorder->smooth(  // streamed in time order
        [&](const ekf::SmoothedEpoch& e) {
          if (health = smoothedHealth(e); !health) return false;
          rts.states.push_back(e.state.nav);
          if (request.keep_covariance) {
            rts.covariance.push_back(e.P_nav);
            rts.sensors.push_back(sensorEstimate(e.state.sensors, e.sensor_var));
          }
          return true;
        },
        &result.rts_failed_steps);
    if (!health) return health.error();
    result.rts = std::move(rts);
    result.backward_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  }
  return result;
}

}  // namespace tandem::app
