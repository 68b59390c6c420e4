#include "commands/run_command.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <ostream>

#include "commands/compare_estimators.h"
#include "commands/filter_estimators.h"
#include "commands/inputs.h"
#include "commands/output_paths.h"
#include "commands/smoother_estimators.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/eval/outages.h"
#include "tandem/config/config.h"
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

// The same `ins` as compare's (runFreeInertial from insSetup), written as CSV.
Status runIns(const config::RunConfig& config, const RunInputs& inputs, const std::string& path, std::ostream& out) {
  auto setup = insSetup(config, inputs);
  if (!setup) return setup.error();
  auto ins = runFreeInertial(setup.value(), inputs, nullptr, "");
  if (!ins) return ins.error();
  const std::vector<NavState>& states = ins.value().trajectory.states;
  auto writer = io::TrajectoryWriter::open(path, io::TrajectoryWriter::Format::kTandemCsv);
  if (!writer) return writer.error();
  for (const NavState& s : states) writer.value().write(s);
  if (Status st = writer.value().commit(); !st) return st.error();
  const NavState last = states.empty() ? setup.value().state.nav : states.back();
  const Eigen::Vector3d rpy = eulerFromQuat(last.q_n_b) * units::kRadToDeg;
  out << "ins: " << ins.value().summary << " over " << secondsBetween(setup.value().state.nav.t, last.t)
      << " s from " << setup.value().how << "; final lat " << last.p_llh.x() * units::kRadToDeg << " deg, lon "
      << last.p_llh.y() * units::kRadToDeg << " deg, h " << last.p_llh.z() << " m, yaw " << rpy.z() << " deg\n";
  return Ok{};
}

// Withholds the GNSS epochs inside the requested outages from every estimator.
Status applyOutages(const RunOptions& options, RunInputs& inputs, std::ostream& out) {
  auto outages = eval::outageIntervals(options.periodic_outages, options.outages_at, inputs.gnss);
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

int runCommand(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const auto fail = [&err](int code, const std::string& message) {
    err << "tandem run: " << message << "\n";
    return code;
  };
  // The registry's names, in its order: gnss is compare's reference track, not an estimate run writes.
  auto names = resolveEstimators(options.estimators, {"gnss"});
  if (!names) return fail(2, names.error().message);
  const std::vector<std::string>& estimators = names.value();
  auto config = config::loadRunConfig(options.config_path);
  if (!config) return fail(1, config.error().message);
  // loadRunConfig checked every section before any data is read (a typo under smoother: fails -e ekf too).
  const config::CalibrateConfig& calibrate_config = config.value().calibrate;
  if (Status st = eval::checkOutageSpecs(options.periodic_outages, options.outages_at); !st) {
    return fail(2, st.error().message);
  }

  std::string out_dir = options.out_dir;
  if (out_dir.empty()) out_dir = config.value().output_dir.empty() ? "out" : config.value().output_dir;
  auto directory = OutputDirectory::check(out_dir);  // removes the directory again if this run fails early
  if (!directory) return fail(1, directory.error().message);
  std::vector<std::string> input_files = {options.config_path, config.value().imu.file};
  if (config.value().gnss) input_files.push_back(config.value().gnss->file);

  // Every output path, checked against the inputs before anything runs.
  FilterOutputs filter_outputs;
  SmootherOutputs smoother_outputs;
  std::string ins_path;
  std::vector<std::string> trajectories;  // every estimate's CSV, once (for --nav)
  const auto path_of = [&](const std::string& name) -> Result<std::string> {
    auto path = outputPath(out_dir, name, input_files);
    if (path && std::find(trajectories.begin(), trajectories.end(), path.value()) == trajectories.end() &&
        name != "ekf_innovations.csv" && std::filesystem::path(name).extension() == ".csv") {
      trajectories.push_back(path.value());
    }
    return path;
  };
  for (const std::string& name : estimators) {
    std::vector<std::pair<std::string, std::string*>> wanted = {{name + ".csv", nullptr}};
    if (name == "ins") wanted[0].second = &ins_path;
    if (name == "ekf") {
      wanted[0].second = &filter_outputs.ekf_path;
      wanted.emplace_back("ekf_innovations.csv", &filter_outputs.innovations_path);
    }
    if (name == "rts") wanted[0].second = &filter_outputs.rts_path;
    // One sliding-window run gives both streams: the lagged estimate and the causal newest node.
    if (name == "window") {
      wanted[0].second = &smoother_outputs.window_path;
      wanted.emplace_back("window_rt.csv", &smoother_outputs.window_rt_path);
    }
    if (name == "window_rt") wanted[0].second = &smoother_outputs.window_rt_path;
    if (name == "batch") wanted[0].second = &smoother_outputs.batch_path;
    // The batch writes calibration.yaml when it runs (it sees the whole drive).
    if (name == "batch" && calibrate_config.any()) {
      wanted.emplace_back("calibration.yaml", &smoother_outputs.calibration_path);
      wanted.emplace_back("calibrated_config.yaml", &smoother_outputs.calibrated_config_path);
    }
    for (const auto& [file, target] : wanted) {
      auto path = path_of(file);
      if (!path) return fail(1, path.error().message);
      *target = path.value();
    }
  }
  // Without the batch, the filter's calibration (ekf, or the ekf run under rts) is the one written.
  if (calibrate_config.any() && smoother_outputs.calibration_path.empty() &&
      (!filter_outputs.ekf_path.empty() || !filter_outputs.rts_path.empty())) {
    for (const auto& [file, target] : {std::pair<std::string, std::string*>{"calibration.yaml", &filter_outputs.calibration_path},
                                       {"calibrated_config.yaml", &filter_outputs.calibrated_config_path}}) {
      auto path = path_of(file);
      if (!path) return fail(1, path.error().message);
      *target = path.value();
    }
  }
  if (options.nav) {
    for (const std::string& csv : trajectories) {
      const std::filesystem::path p(csv);
      if (auto nav = outputPath(out_dir, p.stem().string() + ".nav", input_files); !nav) {
        return fail(1, nav.error().message);
      }
    }
  }

  if (calibrate_config.mounting && !config.value().ekf.nhc) {
    out << "note: calibrate.mounting is seen through the non-holonomic constraint only; ekf.nhc is off, so the "
           "mounting is not estimated\n";
  }
  if (calibrate_config.any()) {
    out << "note: calibrate: is estimated by ekf (rts smooths a second run with the ekf's estimates) and batch; "
           "window, window_rt and ins use the configured values\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto inputs = loadInputs(config.value());  // NOLINT: modified by applyOutages below
  if (!inputs) return fail(1, inputs.error().message);
  if (Status st = applyOutages(options, inputs.value(), out); !st) return fail(2, st.error().message);
  printReport("imu " + config.value().imu.file, inputs.value().imu_report, out);
  if (config.value().gnss) printReport("gnss " + config.value().gnss->file, inputs.value().gnss_report, out);
  for (const std::string& w : inputs.value().warnings) err << "tandem run: warning: " << w << "\n";

  if (!ins_path.empty()) {
    if (Status status = runIns(config.value(), inputs.value(), ins_path, out); !status) {
      return fail(1, "ins: " + status.error().message);
    }
    out << "wrote " << ins_path << "\n";
  }
  if (!filter_outputs.ekf_path.empty() || !filter_outputs.rts_path.empty()) {
    // One forward run serves both: the RTS pass smooths the filter's own run.
    Status status = runFilterEstimators(config.value(), inputs.value(), filter_outputs, out);
    if (!status) return fail(1, "ekf: " + status.error().message);
    for (const std::string& p : {filter_outputs.ekf_path, filter_outputs.rts_path, filter_outputs.calibration_path,
                                 filter_outputs.calibrated_config_path}) {
      if (!p.empty()) out << "wrote " << p << "\n";
    }
  }
  const SmootherOutputs& so = smoother_outputs;
  if (!so.window_path.empty() || !so.window_rt_path.empty() || !so.batch_path.empty()) {
    Status status = runSmootherEstimators(config.value(), inputs.value(), so, out);
    if (!status) return fail(1, "smoother: " + status.error().message);
    for (const std::string& p : {so.window_path, so.window_rt_path, so.batch_path, so.calibration_path,
                                 so.calibrated_config_path}) {
      if (!p.empty()) out << "wrote " << p << "\n";
    }
  }
  if (options.nav) {
    for (const std::string& csv : trajectories) {
      if (Status st = writeNavCopy(csv, options.gps_week, input_files, out); !st) return fail(1, st.error().message);
    }
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << "done in " << elapsed << " s\n";
  return 0;
}

}  // namespace tandem::app
