#include "commands/run_command.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <ostream>

#include "commands/filter_estimators.h"
#include "commands/inputs.h"
#include "commands/output_paths.h"
#if TANDEM_HAVE_SMOOTHER
#include "commands/smoother_estimators.h"
#endif
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/eval/outages.h"
#include "tandem/ins/free_inertial.h"
#include "tandem/io/config.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::app {
namespace {

void printReport(const std::string& what, const io::ReadReport& r, std::ostream& out) {
  out << what << ": " << r.rows << " rows";
  if (r.gaps > 0) out << ", " << r.gaps << " gaps";
  if (r.dropped > 0) out << ", " << r.dropped << " dropped";
  out << "\n";
  const std::size_t shown = std::min<std::size_t>(r.notes.size(), 5);
  for (std::size_t i = 0; i < shown; ++i) out << "  note: " << r.notes[i] << "\n";
  if (r.notes.size() > shown) out << "  (" << r.notes.size() - shown << " more notes)\n";
}

Status runIns(const io::RunConfig& config, const RunInputs& inputs, const std::string& path,
              std::ostream& out) {
  auto initial = initialState(config, inputs);
  if (!initial) return initial.error();
  auto writer = io::TrajectoryWriter::open(path, io::TrajectoryWriter::Format::kTandemCsv);
  if (!writer) return writer.error();
  NavState last;
  const std::size_t updates = ins::runFreeInertial(inputs.imu, initial.value(), [&](const NavState& s) {
    writer.value().write(s);
    last = s;
  });
  if (Status st = writer.value().commit(); !st) return st.error();
  const Eigen::Vector3d rpy = eulerFromQuat(last.q_n_b) * units::kRadToDeg;
  out << "ins: " << updates << " IMU updates over " << secondsBetween(initial.value().t, last.t)
      << " s; final lat " << last.p_llh.x() * units::kRadToDeg << " deg, lon "
      << last.p_llh.y() * units::kRadToDeg << " deg, h " << last.p_llh.z() << " m, yaw " << rpy.z()
      << " deg\n";
  return Ok{};
}

// Withholds the GNSS epochs inside the requested outages from every estimator.
Status applyOutages(const RunOptions& options, RunInputs& inputs, std::ostream& out) {
  auto outages = outageIntervals(options.periodic_outages, options.outages_at, inputs.gnss);
  if (!outages) return outages.error();
  if (outages.value().empty()) return Ok{};
  const std::size_t total = inputs.gnss.size();
  const std::vector<GnssEpoch> withheld = withholdGnss(outages.value(), inputs);
  out << "outages: " << outages.value().size() << " intervals, " << withheld.size() << " of " << total
      << " GNSS epochs withheld\n";
  return Ok{};
}

// The estimate of `csv` as an i2Nav .nav file beside it (week, seconds of week, lat, lon, h, NED velocity,
// roll, pitch, yaw), written completely or not at all.
Status writeNavCopy(const std::string& csv, int gps_week, const std::vector<std::string>& inputs, std::ostream& out) {
  auto trajectory = io::readTandemCsv(csv);
  if (!trajectory) return trajectory.error();
  const std::filesystem::path p(csv);
  auto path = outputPath(p.parent_path().string(), p.stem().string() + ".nav", inputs);
  if (!path) return path.error();
  auto writer = io::TrajectoryWriter::open(path.value(), io::TrajectoryWriter::Format::kI2navNav, {}, gps_week);
  if (!writer) return writer.error();
  for (const io::TrajectoryRow& row : trajectory.value().rows) writer.value().write(row.state);
  if (Status st = writer.value().commit(); !st) return st;
  out << "wrote " << path.value() << "\n";
  return Ok{};
}

}  // namespace

const std::vector<std::string>& knownEstimators() {
  static const std::vector<std::string> names = {"ins", "ekf", "rts", "window", "window_rt", "batch"};
  return names;
}

bool estimatorAvailable(const std::string& name) {
#if TANDEM_HAVE_SMOOTHER
  if (name == "window" || name == "window_rt" || name == "batch") return true;
#endif
  return name == "ins" || name == "ekf" || name == "rts";
}

int runCommand(const RunOptions& options, std::ostream& out, std::ostream& err) {
  std::vector<std::string> estimators;
  for (const std::string& name : options.estimators) {
    if (name == "all") {
      for (const std::string& known : knownEstimators()) {
        if (estimatorAvailable(known)) estimators.push_back(known);
      }
    } else if (std::find(knownEstimators().begin(), knownEstimators().end(), name) ==
               knownEstimators().end()) {
      err << "tandem run: unknown estimator '" << name
          << "' (expected ins, ekf, rts, window, window_rt, batch or all)\n";
      return 2;
    } else if (!estimatorAvailable(name)) {
      err << "tandem run: estimator '" << name << "' is not in this build (available: ins, ekf, rts)\n";
      return 2;
    } else {
      estimators.push_back(name);
    }
  }
  auto config = io::loadRunConfig(options.config_path);
  if (!config) {
    err << "tandem run: " << config.error().message << "\n";
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto inputs = loadInputs(config.value());  // NOLINT: modified by applyOutages below
  if (!inputs) {
    err << "tandem run: " << inputs.error().message << "\n";
    return 1;
  }
  if (Status st = applyOutages(options, inputs.value(), out); !st) {
    err << "tandem run: " << st.error().message << "\n";
    return 2;
  }
  printReport("imu " + config.value().imu.file, inputs.value().imu_report, out);
  if (config.value().gnss) printReport("gnss " + config.value().gnss->file, inputs.value().gnss_report, out);

  std::string out_dir = options.out_dir;
  if (out_dir.empty()) out_dir = config.value().output_dir.empty() ? "out" : config.value().output_dir;
  std::vector<std::string> input_files = {options.config_path, config.value().imu.file};
  if (config.value().gnss) input_files.push_back(config.value().gnss->file);

  FilterOutputs filter_outputs;
#if TANDEM_HAVE_SMOOTHER
  SmootherOutputs smoother_outputs;
#endif
  std::vector<std::string> trajectories;  // every estimate's CSV, once (for --nav)
  const auto keep = [&trajectories](const std::string& p) {
    if (std::find(trajectories.begin(), trajectories.end(), p) == trajectories.end()) trajectories.push_back(p);
  };
  for (const std::string& name : estimators) {
    auto path = outputPath(out_dir, name + ".csv", input_files);
    if (!path) {
      err << "tandem run: " << path.error().message << "\n";
      return 1;
    }
    keep(path.value());
    if (name == "ekf") {
      filter_outputs.ekf_path = path.value();
      auto nis_path = outputPath(out_dir, "ekf_innovations.csv", input_files);
      if (nis_path) filter_outputs.innovations_path = nis_path.value();
    }
    if (name == "rts") filter_outputs.rts_path = path.value();
#if TANDEM_HAVE_SMOOTHER
    if (name == "window") {
      // One sliding-window run gives both streams: the lagged estimate and the causal newest node.
      smoother_outputs.window_path = path.value();
      auto rt_path = outputPath(out_dir, "window_rt.csv", input_files);
      if (!rt_path) {
        err << "tandem run: " << rt_path.error().message << "\n";
        return 1;
      }
      smoother_outputs.window_rt_path = rt_path.value();
      keep(rt_path.value());
    }
    if (name == "window_rt") smoother_outputs.window_rt_path = path.value();
    if (name == "batch") smoother_outputs.batch_path = path.value();
#endif
    if (name != "ins") continue;
    Status status = runIns(config.value(), inputs.value(), path.value(), out);
    if (!status) {
      err << "tandem run: ins: " << status.error().message << "\n";
      return 1;
    }
    out << "wrote " << path.value() << "\n";
  }
  if (!filter_outputs.ekf_path.empty() || !filter_outputs.rts_path.empty()) {
    // One forward run serves both: the RTS pass smooths the filter's own run.
    Status status = runFilterEstimators(config.value(), inputs.value(), filter_outputs, out);
    if (!status) {
      err << "tandem run: ekf: " << status.error().message << "\n";
      return 1;
    }
    for (const std::string& p : {filter_outputs.ekf_path, filter_outputs.rts_path}) {
      if (!p.empty()) out << "wrote " << p << "\n";
    }
  }
#if TANDEM_HAVE_SMOOTHER
  const SmootherOutputs& so = smoother_outputs;
  if (!so.window_path.empty() || !so.window_rt_path.empty() || !so.batch_path.empty()) {
    Status status = runSmootherEstimators(config.value(), inputs.value(), so, out);
    if (!status) {
      err << "tandem run: smoother: " << status.error().message << "\n";
      return 1;
    }
    for (const std::string& p : {so.window_path, so.window_rt_path, so.batch_path}) {
      if (!p.empty()) out << "wrote " << p << "\n";
    }
  }
#endif
  if (options.nav) {
    for (const std::string& csv : trajectories) {
      Status st = writeNavCopy(csv, options.gps_week, input_files, out);
      if (!st) {
        err << "tandem run: " << st.error().message << "\n";
        return 1;
      }
    }
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "done in " << elapsed << " s\n";
  return 0;
}

}  // namespace tandem::app
