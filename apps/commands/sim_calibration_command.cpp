#include "commands/sim_calibration_command.h"

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "commands/output_paths.h"
#include "tandem/core/units.h"
#include "tandem/io/imu_reader.h"

namespace tandem::app {
namespace {

namespace u = units;

std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.10g", value);
  return text;
}

std::string quoted(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=,:+") ==
      std::string::npos) {
    return s;
  }
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Seconds of a segment from the log start (= the first sample's start).
std::string window(const sim::LogSegmentTruth& s, Timestamp start) {
  return num(secondsBetween(start, s.t0)) + ":" + num(secondsBetween(start, s.t1));
}

// AXIS=RATE:START:END for every steady segment at a commanded rate.
std::string rateSpec(const sim::CalibrationLog& log, Timestamp start) {
  std::string spec;
  for (const sim::LogSegmentTruth& s : log.segments) {
    if (!s.steady || s.axis < 0) continue;
    spec += (spec.empty() ? "" : ",") + std::string(1, "xyz"[s.axis]) + "=" +
            num(s.rate * u::kRadToDeg) + ":" + window(s, start);
  }
  return spec;
}

// ORIENT:START:END for every hold, in the order of the scenario's positions.
std::string positionSpec(const sim::CalibrationLog& log, const std::vector<std::string>& labels,
                         Timestamp start) {
  std::string spec;
  std::size_t i = 0;
  for (const sim::LogSegmentTruth& s : log.segments) {
    if (!s.steady || i >= labels.size()) continue;
    spec += (spec.empty() ? "" : ",") + labels[i++] + ":" + window(s, start);
  }
  return spec;
}

std::string input(const CalibInput& in) {
  return quoted(in.file) + " --rate-hz " + num(*in.rate_hz) + " --out " + quoted(in.out_dir);
}

}  // namespace

std::string CalibInvocation::commandLine() const {
  switch (kind) {
    case config::ScenarioKind::kRateTable:
      return "tandem calib rate-table " + input(rate_table.input) + " --rates " +
             rate_table.rates + " --axis " + rate_table.axis + " --table-axis " +
             rate_table.table_axis + " --lat-deg " + num(*rate_table.lat_deg);
    case config::ScenarioKind::kMultiPosition:
      return "tandem calib multi-position " + input(multi_position.input) + " --positions " +
             quoted(multi_position.positions) + " --lat-deg " + num(*multi_position.lat_deg) +
             " --h-m " + num(multi_position.h_m);
    default:
      return "tandem calib allan " + input(allan.input) + (allan.plot ? "" : " --no-plot");
  }
}

int CalibInvocation::run(std::ostream& out, std::ostream& err) const {
  switch (kind) {
    case config::ScenarioKind::kRateTable: return calibRateTableCommand(rate_table, out, err);
    case config::ScenarioKind::kMultiPosition: return calibMultiPositionCommand(multi_position, out, err);
    default: return calibAllanCommand(allan, out, err);
  }
}

CalibInvocation calibInvocation(const config::CalibScenario& scenario, const sim::CalibrationLog& log,
                                const std::string& imu_path, const std::string& calib_out_dir) {
  const sim::LogCommon& c = scenario.common();
  CalibInput in;
  in.file = imu_path;
  in.rate_hz = c.rate_hz;
  in.out_dir = calib_out_dir;
  CalibInvocation call;
  call.kind = scenario.kind;
  call.allan.input = call.rate_table.input = call.multi_position.input = in;
  call.rate_table.rates = rateSpec(log, c.start);
  call.rate_table.axis.clear();
  for (int a : scenario.rate_table.axes) {
    call.rate_table.axis += (call.rate_table.axis.empty() ? "" : ",") + std::string(1, "xyz"[a]);
  }
  call.rate_table.table_axis = scenario.rate_table.axis_down ? "down" : "up";
  call.rate_table.lat_deg = call.multi_position.lat_deg = c.site.lat * u::kRadToDeg;
  call.multi_position.h_m = c.site.h;
  call.multi_position.positions = positionSpec(log, scenario.position_labels, c.start);
  return call;
}

int simCalibrationCommand(const SimOptions& options, std::ostream& out, std::ostream& err) {
  const auto fail = [&](const std::string& what) {
    err << "tandem sim: " << what << "\n";
    return 1;
  };
  auto scenario = config::loadCalibScenario(options.scenario_path);
  if (!scenario) return fail(scenario.error().message);
  const config::CalibScenario& s = scenario.value();
  const sim::CalibrationLog log = s.kind == config::ScenarioKind::kRateTable
                                      ? sim::rateTableLog(s.rate_table)
                                  : s.kind == config::ScenarioKind::kMultiPosition
                                      ? sim::multiPositionLog(s.multi_position)
                                      : sim::staticLog(s.static_log);
  if (log.measured.empty()) return fail(options.scenario_path + ": the log has no samples");
  const std::vector<std::string> inputs = {options.scenario_path};
  auto imu_path = outputPath(options.out_dir, "imu.txt", inputs);
  if (!imu_path) return fail(imu_path.error().message);
  auto truth_path = outputPath(options.out_dir, "calib_truth.yaml", inputs);
  if (!truth_path) return fail(truth_path.error().message);
  const std::string calib_dir = (std::filesystem::path(options.out_dir) / "calib").string();
  const CalibInvocation call = calibInvocation(s, log, imu_path.value(), calib_dir);
  Status status = io::writeImuIncrements(imu_path.value(), log.measured);
  if (status) status = config::writeCalibrationTruth(truth_path.value(), s, log, call.commandLine());
  if (!status) return fail(status.error().message);
  out << "sim " << s.name << " (" << config::scenarioKindName(s.kind) << "): "
      << secondsBetween(s.common().start, log.measured.back().t) << " s, " << log.measured.size()
      << " IMU samples -> " << options.out_dir << " (imu.txt calib_truth.yaml)\n"
      << "analyse with:\n  " << call.commandLine() << "\n";
  return 0;
}

}  // namespace tandem::app
