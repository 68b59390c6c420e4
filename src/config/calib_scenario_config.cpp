// Calibration scenario YAML -> sim calibration-log options (see
// calib_scenario_config.h; keys in docs/simulator.md#calibration-scenarios).
// Units are converted here, once; typed access and file:line messages come
// from yaml_fields.h (first error wins), the imu section from scenario_imu.h.
#include "tandem/config/calib_scenario_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "scenario_imu.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "yaml_fields.h"

namespace tandem::config {
namespace {

namespace u = units;
using detail::Need;
using detail::Sign;
using detail::YamlFields;

std::optional<ScenarioKind> kindFromName(const std::string& name) {
  for (ScenarioKind k : {ScenarioKind::kDrive, ScenarioKind::kStatic, ScenarioKind::kRateTable,
                         ScenarioKind::kMultiPosition}) {
    if (name == scenarioKindName(k)) return k;
  }
  return std::nullopt;
}

const char* sectionOf(ScenarioKind kind) { return scenarioKindName(kind); }

void readSite(const YAML::Node& n, YamlFields& f, sim::CalibrationSite& site) {
  if (!f.checkMap(n, "site", {"lat_deg", "h_m"})) return;
  f.number(n, "site", "lat_deg", u::kDegToRad, Sign::kAny, Need::kRequired, site.lat);
  f.number(n, "site", "h_m", 1.0, Sign::kAny, Need::kOptional, site.h);
  if (f.ok() && !(std::abs(site.lat) < 0.5 * u::kPi)) {
    f.fail(n["lat_deg"], "site.lat_deg: expected a latitude within (-90, 90) deg");
  }
}

// The flicker (1/f) bias of sim::FlickerBias: B per sensor, the octave bank's range.
void readFlicker(const YAML::Node& n, YamlFields& f, sim::FlickerBias& b) {
  const std::string sec = "flicker";
  if (!f.checkMap(n, sec, {"gyro_deg_h", "accel_ug", "tau_lo_s", "tau_hi_s"})) return;
  f.vector3(n, sec, "gyro_deg_h", u::kDegPerHourToRadPerSec, Sign::kNonNegative, true, b.gyro);
  f.vector3(n, sec, "accel_ug", u::kMicroGToMPerSec2, Sign::kNonNegative, true, b.accel);
  f.number(n, sec, "tau_lo_s", 1.0, Sign::kPositive, Need::kOptional, b.tau_lo);
  f.number(n, sec, "tau_hi_s", 1.0, Sign::kPositive, Need::kOptional, b.tau_hi);
  if (f.ok() && !(b.tau_hi >= b.tau_lo && b.tau_hi / b.tau_lo < 1e12)) {
    f.fail(n, "flicker: expected tau_lo_s <= tau_hi_s (at most 40 octaves)");
  }
}

void readStatic(const YAML::Node& n, YamlFields& f, sim::StaticLogOptions& o) {
  const std::string sec = "static";
  if (!f.checkMap(n, sec, {"duration_s", "rpy_deg"})) return;
  f.number(n, sec, "duration_s", 1.0, Sign::kPositive, Need::kRequired, o.duration_s);
  f.vector3(n, sec, "rpy_deg", u::kDegToRad, Sign::kAny, false, o.rpy);
}

// A non-empty list of numbers (converted by `scale`).
bool numberList(const YAML::Node& map, YamlFields& f, const std::string& name, const char* key,
                double scale, std::vector<double>& out) {
  const YAML::Node& const_map = map;
  const YAML::Node list = const_map[key];
  if (!f.ok()) return false;
  if (!list.IsDefined()) {
    f.fail(map, "missing required key '" + std::string(key) + "' in '" + name + "'");
    return false;
  }
  if (!list.IsSequence() || list.size() == 0) {
    f.fail(list, name + "." + key + ": expected a non-empty list of numbers");
    return false;
  }
  for (const YAML::Node& item : list) {
    double v = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, v) || !std::isfinite(v)) {
      f.fail(item, name + "." + key + ": expected a number, found '" +
                       (item.IsScalar() ? item.Scalar() : std::string("?")) + "'");
      return false;
    }
    out.push_back(v * scale);
  }
  return true;
}

void readAxes(const YAML::Node& n, YamlFields& f, std::vector<int>& axes) {
  const YAML::Node& const_map = n;
  const YAML::Node list = const_map["axes"];
  if (!f.ok() || !list.IsDefined()) return;
  const std::string what = "rate_table.axes: expected a list of x, y, z without repeats";
  if (!list.IsSequence() || list.size() == 0 || list.size() > 3) return f.fail(list, what);
  axes.clear();
  std::set<int> seen;
  for (const YAML::Node& item : list) {
    const std::string name = item.IsScalar() ? item.Scalar() : "";
    const int axis = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
    if (axis < 0 || !seen.insert(axis).second) return f.fail(item, what + ", found '" + name + "'");
    axes.push_back(axis);
  }
}

void readRateTable(const YAML::Node& n, YamlFields& f, sim::RateTableLogOptions& o) {
  const std::string sec = "rate_table";
  if (!f.checkMap(n, sec,
                  {"axes", "rates_deg_s", "table_axis", "yaw_deg", "segment_s", "ramp_s", "lead_s",
                   "remount_s"})) {
    return;
  }
  readAxes(n, f, o.axes);
  o.rates.clear();
  numberList(n, f, sec, "rates_deg_s", u::kDegToRad, o.rates);
  std::string direction = "down";
  if (f.choice(n, sec, "table_axis", {"down", "up"}, direction)) o.axis_down = direction == "down";
  f.number(n, sec, "yaw_deg", u::kDegToRad, Sign::kAny, Need::kOptional, o.yaw);
  f.number(n, sec, "segment_s", 1.0, Sign::kPositive, Need::kOptional, o.segment_s);
  f.number(n, sec, "ramp_s", 1.0, Sign::kPositive, Need::kOptional, o.ramp_s);
  f.number(n, sec, "lead_s", 1.0, Sign::kPositive, Need::kOptional, o.lead_s);
  f.number(n, sec, "remount_s", 1.0, Sign::kPositive, Need::kOptional, o.remount_s);
  if (f.ok() && !(o.segment_s > o.ramp_s)) {
    f.fail(n["segment_s"] ? n["segment_s"] : n, "rate_table.segment_s: expected more than ramp_s");
  }
}

// One position: an axis token (xup ... zdown, heading yaw) or {rpy_deg: [r, p, y]}.
void readPosition(const YAML::Node& item, YamlFields& f, double yaw, Eigen::Matrix3d& R_n_b,
                  std::string& label) {
  const std::string what = "multi_position.positions: expected xup, xdown, yup, ydown, zup, "
                           "zdown or {rpy_deg: [roll, pitch, yaw]}";
  if (item.IsMap()) {
    if (!f.checkMap(item, "multi_position.positions[]", {"rpy_deg"})) return;
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    if (!f.vector3(item, "multi_position.positions[]", "rpy_deg", u::kDegToRad, Sign::kAny, false,
                   rpy)) {
      if (f.ok()) f.fail(item, what);
      return;
    }
    R_n_b = dcmFromEuler(rpy);
    char text[96];
    std::snprintf(text, sizeof(text), "%.10g/%.10g/%.10g", rpy[0] * u::kRadToDeg,
                  rpy[1] * u::kRadToDeg, rpy[2] * u::kRadToDeg);
    label = text;
    return;
  }
  const std::string token = item.IsScalar() ? item.Scalar() : "";
  if (token.size() < 3 || (token.substr(1) != "up" && token.substr(1) != "down") ||
      (token[0] != 'x' && token[0] != 'y' && token[0] != 'z')) {
    return f.fail(item, what + ", found '" + token + "'");
  }
  R_n_b = sim::attitudeWithAxisVertical(token[0] - 'x', token.substr(1) == "up", yaw);
  label = token;
}

void readMultiPosition(const YAML::Node& n, YamlFields& f, sim::MultiPositionLogOptions& o,
                       std::vector<std::string>& labels) {
  const std::string sec = "multi_position";
  if (!f.checkMap(n, sec, {"positions", "yaw_deg", "hold_s", "transition_s"})) return;
  double yaw = 0.0;
  f.number(n, sec, "yaw_deg", u::kDegToRad, Sign::kAny, Need::kOptional, yaw);
  f.number(n, sec, "hold_s", 1.0, Sign::kPositive, Need::kOptional, o.hold_s);
  f.number(n, sec, "transition_s", 1.0, Sign::kPositive, Need::kOptional, o.transition_s);
  const YAML::Node& const_map = n;
  const YAML::Node list = const_map["positions"];
  if (!f.ok()) return;
  if (!list.IsDefined()) {
    o.attitudes = sim::sixPositionAttitudes(yaw);
    labels = {"xup", "xdown", "yup", "ydown", "zup", "zdown"};
    return;
  }
  if (!list.IsSequence() || list.size() < 4) {
    return f.fail(list, "multi_position.positions: expected a list of at least 4 positions");
  }
  o.attitudes.clear();
  for (const YAML::Node& item : list) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    std::string label;
    readPosition(item, f, yaw, R, label);
    if (!f.ok()) return;
    o.attitudes.push_back(R);
    labels.push_back(label);
  }
}

// The shortest segment must hold a few samples (the generators assert positive durations).
void checkLength(const YAML::Node& root, YamlFields& f, const CalibScenario& s) {
  const double dt = 1.0 / s.static_log.common.rate_hz;
  const char* key = "duration_s";
  double shortest = s.static_log.duration_s;
  if (s.kind == ScenarioKind::kRateTable) {
    key = "segment_s";
    shortest = s.rate_table.segment_s;
  }
  if (s.kind == ScenarioKind::kMultiPosition) {
    key = "hold_s";
    shortest = s.multi_position.hold_s;
  }
  if (f.ok() && !(shortest >= 10.0 * dt)) {
    const YAML::Node section = root[sectionOf(s.kind)];
    f.fail(section[key] ? section[key] : section,
           std::string(sectionOf(s.kind)) + "." + key + ": shorter than 10 IMU intervals");
  }
}

void readCalibScenario(const YAML::Node& root, YamlFields& f, CalibScenario& s) {
  std::string kind_name;
  if (!f.text(root, "", "kind", Need::kRequired, kind_name)) return;
  const std::optional<ScenarioKind> kind = kindFromName(kind_name);
  if (!kind || *kind == ScenarioKind::kDrive) {
    return f.fail(root["kind"], "kind: expected one of static, rate_table, multi_position, found '" +
                                    kind_name + "'");
  }
  s.kind = *kind;
  const char* section = sectionOf(s.kind);
  if (!f.checkMap(root, "",
                  {"kind", "name", "seed", "start_time_s", "site", "imu", "flicker", section})) {
    return;
  }
  sim::LogCommon common;
  s.name = detail::fileStem(f.path());
  f.text(root, "", "name", Need::kOptional, s.name);
  detail::unsignedInteger(root, f, "", "seed", common.errors.seed);
  double start_s = common.start.seconds();
  f.number(root, "", "start_time_s", 1.0, Sign::kAny, Need::kOptional, start_s);
  common.start = Timestamp::fromSeconds(start_s);
  if (f.ok() && root["site"]) readSite(root["site"], f, common.site);
  detail::ScenarioImu imu;
  imu.rate_hz = common.rate_hz;
  if (f.ok() && root["imu"]) detail::readScenarioImu(root["imu"], f, imu);
  common.rate_hz = imu.rate_hz;
  s.grade = imu.grade;
  if (imu.errors) common.errors.model = *imu.errors;
  if (f.ok() && root["flicker"]) readFlicker(root["flicker"], f, common.errors.flicker);
  if (f.ok() && !root[section]) {
    return f.fail(root, "missing required key '" + std::string(section) + "' in the top level");
  }
  if (s.kind == ScenarioKind::kStatic) readStatic(root[section], f, s.static_log);
  if (s.kind == ScenarioKind::kRateTable) readRateTable(root[section], f, s.rate_table);
  if (s.kind == ScenarioKind::kMultiPosition) {
    readMultiPosition(root[section], f, s.multi_position, s.position_labels);
  }
  s.static_log.common = s.rate_table.common = s.multi_position.common = common;
  checkLength(root, f, s);
}

}  // namespace

const char* scenarioKindName(ScenarioKind kind) {
  switch (kind) {
    case ScenarioKind::kDrive: return "drive";
    case ScenarioKind::kStatic: return "static";
    case ScenarioKind::kRateTable: return "rate_table";
    case ScenarioKind::kMultiPosition: return "multi_position";
  }
  return "drive";
}

const sim::LogCommon& CalibScenario::common() const {
  if (kind == ScenarioKind::kRateTable) return rate_table.common;
  if (kind == ScenarioKind::kMultiPosition) return multi_position.common;
  return static_log.common;
}

Result<ScenarioKind> loadScenarioKind(const std::string& path) {
  auto root = detail::loadYamlFile(path, "scenario file");
  if (!root) return root.error();
  const YAML::Node& node = root.value();
  if (!node.IsMap() || !node["kind"]) return ScenarioKind::kDrive;
  const YAML::Node kind = node["kind"];
  const std::optional<ScenarioKind> k =
      kind.IsScalar() ? kindFromName(kind.Scalar()) : std::nullopt;
  if (!k) {
    return fileError(path, detail::YamlFields::lineOf(kind),
                     "kind: expected one of drive, static, rate_table, multi_position, found '" +
                         (kind.IsScalar() ? kind.Scalar() : std::string("?")) + "'");
  }
  return *k;
}

Result<CalibScenario> loadCalibScenario(const std::string& path) {
  auto root = detail::loadYamlFile(path, "scenario file");
  if (!root) return root.error();
  YamlFields fields(path);
  CalibScenario scenario;
  try {
    readCalibScenario(root.value(), fields, scenario);
  } catch (const YAML::Exception& e) {  // e.g. a subscript into a scalar
    return fileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
  if (!fields.ok()) return fields.error();
  return scenario;
}

}  // namespace tandem::config
