#include "commands/compare_estimators.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "commands/calibration_outputs.h"
#include "commands/compare_progress.h"
#include "tandem/ekf/ekf.h"
#include "tandem/eval/gnss_track.h"
#include "tandem/ins/free_inertial.h"
#include "commands/smoother_estimators.h"

namespace tandem::app {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool wants(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string label(const EstimatorContext& c, const std::string& what) { return c.progress_label + " " + what; }

// "<what> (12 s)" every `period` while a family runs that reports no progress of its own.
class Heartbeat {
 public:
  Heartbeat(std::ostream* err, std::string what, std::chrono::seconds period = std::chrono::seconds(5)) {
    if (err == nullptr) return;
    thread_ = std::thread([this, err, what = std::move(what), period] {
      const auto t0 = Clock::now();
      std::unique_lock<std::mutex> lock(mutex_);
      while (!cv_.wait_for(lock, period, [this] { return done_; })) {
        *err << what << " (" << static_cast<long>(secondsSince(t0)) << " s)\n" << std::flush;
      }
    });
  }
  ~Heartbeat() { stop(); }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
};

// GNSS-only: the antenna track at the IMU epochs from the common start (eval::GnssChordTrack).
Result<std::vector<EstimatorOutput>> runGnssOnly(const EstimatorContext& c, const std::vector<std::string>&) {
  const auto t0 = Clock::now();
  const std::vector<GnssEpoch>& gnss = c.inputs.gnss;
  if (gnss.size() < 2) return Error{"gnss: fewer than two GNSS epochs"};
  EstimatorOutput out;
  eval::EstimatedTrajectory& traj = out.trajectory;
  traj.name = "gnss";
  traj.at_antenna = true;
  traj.has_attitude = false;
  eval::GnssChordTrack track(gnss);
  traj.has_velocity = track.hasVelocity();
  const Timestamp start = std::max(c.setup.state.nav.t, track.first());
  for (const imu::ImuSample& s : c.inputs.imu) {
    if (s.t >= start && s.t <= track.last()) traj.states.push_back(track.at(s.t));
  }
  const std::size_t chords = track.gapsOver(1.0);
  for (const GnssEpoch& e : gnss) out.gnss_used.push_back(e.t);
  out.run_time_s = secondsSince(t0);
  out.summary = std::to_string(traj.states.size()) + " epochs from " + std::to_string(gnss.size()) +
                " GNSS epochs; " + std::to_string(chords) + " gaps over 1 s bridged by straight lines";
  std::vector<EstimatorOutput> v;
  v.push_back(std::move(out));
  return v;
}

Result<std::vector<EstimatorOutput>> runIns(const EstimatorContext& c, const std::vector<std::string>&) {
  auto out = runFreeInertial(c.setup, c.inputs, c.progress, label(c, "ins"));
  if (!out) return out.error();
  std::vector<EstimatorOutput> v;
  v.push_back(std::move(out).value());
  return v;
}

Result<std::vector<EstimatorOutput>> runFilterFamily(const EstimatorContext& c, const std::vector<std::string>& names) {
  FilterRunRequest request;
  request.ekf = wants(names, "ekf");
  request.rts = wants(names, "rts");
  request.keep_covariance = c.keep_covariance;
  request.config = &c.config;
  Progress progress(c.progress, label(c, request.rts ? "ekf+rts forward run" : "ekf"));
  request.progress = [&progress](double f) { progress.update(f); };
  auto run = runFilterInMemory(c.setup, c.inputs, request);
  if (!run) return run.error();
  FilterRunResult& r = run.value();
  std::vector<EstimatorOutput> v;
  std::string forward = filterSummaryText(r.summary, c.setup.options.nhc);
  if (r.calibration) forward += "; " + calibrationSummary(*r.calibration);
  if (r.ekf) {
    EstimatorOutput out;
    out.trajectory = std::move(*r.ekf);
    out.run_time_s = r.forward_s;
    out.summary = forward;
    out.gnss_used = r.gnss_used;
    v.push_back(std::move(out));
  }
  if (r.rts) {
    EstimatorOutput out;
    out.trajectory = std::move(*r.rts);
    out.run_time_s = r.forward_s + r.backward_s;
    std::ostringstream s;
    s.precision(3);
    s << "backward pass over " << out.trajectory.states.size() << " epochs (" << r.backward_s
      << " s, after the forward run)";
    if (r.rts_failed_steps > 0) s << ", " << r.rts_failed_steps << " updates with a non-positive-definite prior";
    out.summary = s.str();
    out.gnss_used = r.gnss_used;
    v.push_back(std::move(out));
  }
  return v;
}

}  // namespace

// Free inertial from the filter's initial state, sensors compensated with the
// filter's initial sensor estimate (e.g. the gyro bias of the static alignment).
Result<EstimatorOutput> runFreeInertial(const FilterSetup& setup, const RunInputs& inputs, std::ostream* progress_out,
                                        const std::string& progress_label) {
  const auto t0 = Clock::now();
  imu::ImuLog compensated;
  compensated.reserve(inputs.imu.size());
  for (const imu::ImuSample& s : inputs.imu) compensated.push_back(ekf::compensate(s, setup.state.sensors));
  EstimatorOutput out;
  out.trajectory.name = "ins";
  out.trajectory.states.reserve(compensated.size());
  Progress progress(progress_out, progress_label);
  const Timestamp first = setup.state.nav.t;
  const double span = std::max(secondsBetween(first, compensated.back().t), 1e-9);
  const std::size_t updates = ins::runFreeInertial(compensated, setup.state.nav, [&](const NavState& s) {
    out.trajectory.states.push_back(s);
    if ((out.trajectory.states.size() & 1023u) == 0) progress.update(secondsBetween(first, s.t) / span);
  });
  for (const NavState& s : out.trajectory.states) {  // the health guard of every estimator
    if (!s.p_llh.allFinite() || !s.v_eb_n.allFinite() || !s.q_n_b.coeffs().allFinite()) {
      return Error{"ins: the state became non-finite at t = " + std::to_string(s.t.seconds()) + " s"};
    }
  }
  out.run_time_s = secondsSince(t0);
  out.summary = std::to_string(updates) + " IMU updates, no GNSS";
  return out;
}

const std::vector<EstimatorFamily>& estimatorFamilies() {
  static const std::vector<EstimatorFamily> families = {
      {{{"gnss",
         "GNSS only: the antenna track interpolated linearly at the IMU epochs; across an outage the straight line "
         "between the epochs either side (non-causal), scored at the antenna",
         "#7f7f7f", false}},
       runGnssOnly,
       ""},
      {{{"ins", "free inertial (no GNSS) from the filter's initial state and initial sensor compensation", "#9467bd",
         true}},
       runIns,
       ""},
      {{{"ekf", "21-state loosely coupled error-state Kalman filter, forward only (causal)", "#1f77b4", true},
        {"rts", "Rauch-Tung-Striebel fixed-interval smoother on the ekf run (non-causal)", "#ff7f0e", false}},
       runFilterFamily,
       ""},
      // The Ceres smoothers (apps/commands/smoother_estimators.h; one sliding-window run serves both
      // window outputs).
      {{{"window", "sliding-window factor-graph smoother (Ceres), fixed-lag output (non-causal over the window)",
         "#2ca02c", false},
        {"window_rt", "the same sliding window's real-time output (causal)", "#d62728", true},
        {"batch", "batch factor-graph smoother (Ceres) over the whole run (non-causal)", "#8c564b", false}},
       runSmootherFamily,
       ""},
  };
  return families;
}

std::string referenceColor() { return "#000000"; }

const EstimatorInfo* findEstimator(const std::string& name) {
  for (const EstimatorFamily& f : estimatorFamilies()) {
    for (const EstimatorInfo& m : f.members) {
      if (m.name == name) return &m;
    }
  }
  return nullptr;
}

bool estimatorRunnable(const std::string& name) {
  for (const EstimatorFamily& f : estimatorFamilies()) {
    for (const EstimatorInfo& m : f.members) {
      if (m.name == name) return static_cast<bool>(f.run);
    }
  }
  return false;
}

std::string estimatorNames(const std::vector<std::string>& excluded) {
  std::string names;
  for (const EstimatorFamily& f : estimatorFamilies()) {
    for (const EstimatorInfo& m : f.members) {
      if (!wants(excluded, m.name)) names += (names.empty() ? "" : ", ") + m.name;
    }
  }
  return names;
}

Result<std::vector<std::string>> resolveEstimators(const std::vector<std::string>& requested,
                                                   const std::vector<std::string>& excluded) {
  const std::string known = estimatorNames(excluded);
  std::vector<std::string> wanted;
  for (const std::string& name : requested) {
    if (name == "all") {
      for (const EstimatorFamily& f : estimatorFamilies()) {
        for (const EstimatorInfo& m : f.members) {
          if (f.run && !wants(excluded, m.name)) wanted.push_back(m.name);
        }
      }
    } else if (findEstimator(name) == nullptr) {
      return Error{"unknown estimator '" + name + "' (expected " + known + " or all)"};
    } else if (!estimatorRunnable(name)) {
      return Error{"estimator '" + name + "' is not available yet"};
    } else if (wants(excluded, name)) {
      return Error{"estimator '" + name + "' makes no sense here"};
    } else {
      wanted.push_back(name);
    }
  }
  std::vector<std::string> ordered;
  for (const EstimatorFamily& f : estimatorFamilies()) {
    for (const EstimatorInfo& m : f.members) {
      if (wants(wanted, m.name)) ordered.push_back(m.name);
    }
  }
  if (ordered.empty()) return Error{"no estimator selected"};
  return ordered;
}

std::vector<std::pair<std::string, std::string>> unavailableEstimators() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const EstimatorFamily& f : estimatorFamilies()) {
    if (f.run) continue;
    for (const EstimatorInfo& m : f.members) out.emplace_back(m.name, f.unavailable_reason);
  }
  return out;
}

Result<std::vector<EstimatorOutput>> runEstimators(const EstimatorContext& context,
                                                   const std::vector<std::string>& names) {
  std::vector<EstimatorOutput> all;
  for (const EstimatorFamily& f : estimatorFamilies()) {
    std::vector<std::string> members;
    for (const EstimatorInfo& m : f.members) {
      if (wants(names, m.name)) members.push_back(m.name);
    }
    if (members.empty()) continue;
    if (!f.run) return Error{"estimator '" + members.front() + "': " + f.unavailable_reason};
    std::string list;
    for (const std::string& m : members) list += (list.empty() ? "" : ", ") + m;
    if (context.progress != nullptr) {
      *context.progress << context.progress_label << " running " << list << "\n" << std::flush;
    }
    Heartbeat beat(context.progress, context.progress_label + " " + list + " still running");
    auto outputs = f.run(context, members);
    beat.stop();
    if (!outputs) return Error{members.front() + ": " + outputs.error().message};
    for (EstimatorOutput& o : outputs.value()) all.push_back(std::move(o));
  }
  std::vector<EstimatorOutput> ordered;
  for (const std::string& name : names) {
    for (EstimatorOutput& o : all) {
      if (o.trajectory.name == name) ordered.push_back(std::move(o));
    }
  }
  return ordered;
}

}  // namespace tandem::app
