// Scenario YAML -> sim::Scenario. Units are converted here, once, by the named
// constants of core/units.h; the key reference is docs/simulator.md#scenario-yaml.
// Typed access and the file:line messages come from yaml_fields.h (first error wins).
#include "tandem/config/scenario_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <vector>

#include "tandem/core/units.h"
#include "tandem/imu/imu_model.h"
#include "tandem/sim/simulator.h"
#include "scenario_imu.h"
#include "yaml_fields.h"

namespace tandem::config {
namespace detail {

bool unsignedInteger(const YAML::Node& map, YamlFields& f, const std::string& section,
                     const char* key, std::uint64_t& out) {
  const YAML::Node& const_map = map;
  const YAML::Node node = const_map[key];
  if (!f.ok() || !node.IsDefined()) return false;
  std::uint64_t value = 0;
  if (!node.IsScalar() || node.Scalar().empty() || node.Scalar()[0] == '-' ||
      !YAML::convert<std::uint64_t>::decode(node, value)) {
    f.fail(node, qualified(section, key) + ": expected a non-negative integer, found '" +
                     (node.IsScalar() ? node.Scalar() : std::string("?")) + "'");
    return false;
  }
  out = value;
  return true;
}

}  // namespace detail

namespace {

namespace u = units;
using detail::Need;
using detail::Sign;
using detail::YamlFields;
using detail::unsignedInteger;

// Where each flattened segment came from, for the whole-scenario checks.
using SegmentLines = std::vector<long>;

void readInitial(const YAML::Node& n, YamlFields& f, sim::Scenario& s) {
  const std::string sec = "initial";
  if (!f.checkMap(n, sec, {"lat_deg", "lon_deg", "h_m", "yaw_deg", "speed_m_s"})) return;
  f.number(n, sec, "lat_deg", u::kDegToRad, Sign::kAny, Need::kRequired, s.p0_llh.x());
  f.number(n, sec, "lon_deg", u::kDegToRad, Sign::kAny, Need::kRequired, s.p0_llh.y());
  f.number(n, sec, "h_m", 1.0, Sign::kAny, Need::kOptional, s.p0_llh.z());
  f.number(n, sec, "yaw_deg", u::kDegToRad, Sign::kAny, Need::kOptional, s.initial_yaw);
  f.number(n, sec, "speed_m_s", 1.0, Sign::kNonNegative, Need::kOptional, s.initial_speed);
  if (f.ok() && !(std::abs(s.p0_llh.x()) < 0.5 * u::kPi)) {
    f.fail(n["lat_deg"], "initial.lat_deg: expected a latitude within (-90, 90) deg");
  }
}

// The IMU error-model keys: name, SI scale, and the field (per axis or one number).
struct ImuKey {
  const char* name;
  double to_si;
  Eigen::Vector3d imu::ImuErrorModel::*vector = nullptr;
  double imu::ImuErrorModel::*scalar = nullptr;
  std::optional<Eigen::Vector3d> imu::ImuErrorModel::*exact = nullptr;
  std::optional<Eigen::Matrix3d> imu::ImuErrorModel::*exact_matrix = nullptr;
};

const std::vector<ImuKey>& imuKeys() {
  using M = imu::ImuErrorModel;
  static const std::vector<ImuKey> keys = {
      {"arw_deg_sqrt_h", u::kDegPerSqrtHourToRadPerSqrtSec, &M::arw},
      {"vrw_m_s_sqrt_h", u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec, &M::vrw},
      {"gyro_bias_std_deg_h", u::kDegPerHourToRadPerSec, &M::gyro_turn_on_std},
      {"accel_bias_std_ug", u::kMicroGToMPerSec2, &M::accel_turn_on_std},
      {"gyro_instability_deg_h", u::kDegPerHourToRadPerSec, &M::gyro_gm_std},
      {"accel_instability_ug", u::kMicroGToMPerSec2, &M::accel_gm_std},
      {"bias_corr_time_s", 1.0, nullptr, &M::gm_corr_time},
      {"gyro_rrw_deg_h_sqrt_h", u::kDegPerHourToRadPerSec / u::kSqrtSecondsPerHour, &M::gyro_rrw},
      {"accel_rrw_ug_sqrt_s", u::kMicroGToMPerSec2, &M::accel_rrw},
      {"gyro_scale_std_ppm", u::kPpm, &M::gyro_scale_std},
      {"accel_scale_std_ppm", u::kPpm, &M::accel_scale_std},
      {"gyro_misalignment_std_deg", u::kDegToRad, nullptr, &M::gyro_misalignment_std},
      {"accel_misalignment_std_deg", u::kDegToRad, nullptr, &M::accel_misalignment_std},
      {"gyro_bias_deg_h", u::kDegPerHourToRadPerSec, nullptr, nullptr, &M::gyro_bias},
      {"accel_bias_ug", u::kMicroGToMPerSec2, nullptr, nullptr, &M::accel_bias},
      {"gyro_scale_ppm", u::kPpm, nullptr, nullptr, &M::gyro_scale},
      {"accel_scale_ppm", u::kPpm, nullptr, nullptr, &M::accel_scale},
      {"gyro_misalignment_mrad", 1e-3, nullptr, nullptr, nullptr, &M::gyro_misalignment},
      {"accel_misalignment_mrad", 1e-3, nullptr, nullptr, nullptr, &M::accel_misalignment},
  };
  return keys;
}

// An exact misalignment: three rows of three numbers, zero diagonal.
bool misalignmentMatrix(const YAML::Node& map, YamlFields& f, const std::string& sec,
                        const char* key, double to_si, std::optional<Eigen::Matrix3d>& out) {
  const YAML::Node& const_map = map;
  const YAML::Node node = const_map[key];
  if (!f.ok() || !node.IsDefined()) return false;
  const std::string name = detail::qualified(sec, key);
  Eigen::Matrix3d m;
  bool shaped = node.IsSequence() && node.size() == 3;
  for (std::size_t r = 0; shaped && r < 3; ++r) {
    shaped = node[r].IsSequence() && node[r].size() == 3;
    for (std::size_t c = 0; shaped && c < 3; ++c) {
      shaped = YAML::convert<double>::decode(node[r][c], m(r, c)) && std::isfinite(m(r, c));
    }
  }
  if (!shaped) {
    f.fail(node, name + ": expected three rows of three numbers [[0, m_xy, m_xz], ...]");
    return false;
  }
  if (m.diagonal().cwiseAbs().maxCoeff() != 0.0) {
    f.fail(node, name + ": expected a zero diagonal (the scale factors are separate keys)");
    return false;
  }
  out = m * to_si;
  return true;
}

}  // namespace

namespace detail {

std::string fileStem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

// grade: none | consumer | automotive | tactical | legacy_consumer sets a preset; any error key
// overrides one figure of it (or of an all-zero model with grade none).
void readScenarioImu(const YAML::Node& n, YamlFields& f, ScenarioImu& out) {
  const std::string sec = "imu";
  std::vector<std::string> allowed = {"rate_hz", "grade"};
  for (const ImuKey& k : imuKeys()) allowed.push_back(k.name);
  if (!f.checkMap(n, sec, allowed)) return;
  f.number(n, sec, "rate_hz", 1.0, Sign::kPositive, Need::kOptional, out.rate_hz);
  imu::ImuErrorModel model;
  bool has_errors = false;
  std::string grade = "none";
  if (f.text(n, sec, "grade", Need::kOptional, grade) && grade != "none") {
    const std::optional<imu::ImuGrade> g = imu::gradeFromString(grade);
    if (!g) {
      f.fail(n["grade"],
             "imu.grade: expected one of none, consumer, automotive, tactical, legacy_consumer, found '" +
                 grade + "'");
      return;
    }
    out.grade = g;
    model = imu::errorModelPreset(*g);
    has_errors = true;
  }
  for (const ImuKey& k : imuKeys()) {
    bool found = false;
    if (k.scalar) {
      found =
          f.number(n, sec, k.name, k.to_si, Sign::kNonNegative, Need::kOptional, model.*k.scalar);
    } else if (k.vector) {
      found = f.vector3(n, sec, k.name, k.to_si, Sign::kNonNegative, true, model.*k.vector);
    } else if (k.exact) {
      found = f.vector3(n, sec, k.name, k.to_si, Sign::kAny, true, model.*k.exact);
    } else {
      found = misalignmentMatrix(n, f, sec, k.name, k.to_si, model.*k.exact_matrix);
    }
    has_errors = has_errors || found;
  }
  if (has_errors) out.errors = model;
}

}  // namespace detail

namespace {

void readImu(const YAML::Node& n, YamlFields& f, sim::Scenario& s) {
  detail::ScenarioImu imu;
  imu.rate_hz = s.imu_rate_hz;
  detail::readScenarioImu(n, f, imu);
  s.imu_rate_hz = imu.rate_hz;
  s.imu_grade = imu.grade;
  if (imu.errors) s.imu_errors = imu.errors;
}

void readOutages(const YAML::Node& n, YamlFields& f, sim::GnssSimOptions& g) {
  const YAML::Node& const_map = n;
  const YAML::Node list = const_map["outages_s"];
  if (!f.ok() || !list.IsDefined()) return;
  if (!list.IsSequence()) return f.fail(list, "gnss.outages_s: expected a list of [start, end]");
  for (const YAML::Node& o : list) {
    double begin = 0.0, end = 0.0;
    if (!o.IsSequence() || o.size() != 2 || !YAML::convert<double>::decode(o[0], begin) ||
        !YAML::convert<double>::decode(o[1], end)) {
      return f.fail(o, "gnss.outages_s: expected each outage as [start, end] in seconds");
    }
    if (!(begin >= 0.0 && end > begin && std::isfinite(end))) {
      return f.fail(o, "gnss.outages_s: expected 0 <= start < end");
    }
    g.outages.emplace_back(begin, end);
  }
}

void readGnss(const YAML::Node& n, YamlFields& f, sim::GnssSimOptions& g) {
  const std::string sec = "gnss";
  if (!f.checkMap(n, sec,
                  {"enabled", "rate_hz", "lever_arm_m", "pos_std_m", "vel_std_m_s", "velocity",
                   "outages_s", "outlier_probability", "outlier_m"})) {
    return;
  }
  g.enabled = true;
  f.boolean(n, sec, "enabled", g.enabled);
  f.number(n, sec, "rate_hz", 1.0, Sign::kPositive, Need::kOptional, g.rate_hz);
  f.vector3(n, sec, "lever_arm_m", 1.0, Sign::kAny, false, g.p_b_a_b);
  f.vector3(n, sec, "pos_std_m", 1.0, Sign::kNonNegative, true, g.pos_std_n);
  f.vector3(n, sec, "vel_std_m_s", 1.0, Sign::kNonNegative, true, g.vel_std_n);
  f.boolean(n, sec, "velocity", g.with_velocity);
  readOutages(n, f, g);
  f.number(n, sec, "outlier_probability", 1.0, Sign::kNonNegative, Need::kOptional,
           g.outlier_probability);
  f.number(n, sec, "outlier_m", 1.0, Sign::kNonNegative, Need::kOptional, g.outlier_magnitude);
}

void readVibration(const YAML::Node& n, YamlFields& f, sim::Scenario& s) {
  const std::string sec = "vibration";
  if (!f.checkMap(n, sec, {"angular_deg", "angular_hz", "linear_m", "linear_hz", "speed_ref_m_s"})) {
    return;
  }
  sim::Vibration v;
  f.vector3(n, sec, "angular_deg", u::kDegToRad, Sign::kNonNegative, true, v.angular_amplitude);
  f.number(n, sec, "angular_hz", 1.0, Sign::kPositive, Need::kOptional, v.angular_frequency_hz);
  f.vector3(n, sec, "linear_m", 1.0, Sign::kNonNegative, true, v.linear_amplitude);
  f.number(n, sec, "linear_hz", 1.0, Sign::kPositive, Need::kOptional, v.linear_frequency_hz);
  f.number(n, sec, "speed_ref_m_s", 1.0, Sign::kPositive, Need::kOptional, v.speed_ref);
  s.vibration = v;
}

// The IMU body frame in the vehicle frame (sim::ImuMounting); the lever arm is in IMU axes.
void readMounting(const YAML::Node& n, YamlFields& f, sim::Scenario& s) {
  const std::string sec = "mounting";
  if (!f.checkMap(n, sec, {"rpy_deg", "yaw_sway_deg", "yaw_sway_period_s", "sway_speed_ref_m_s"})) {
    return;
  }
  sim::ImuMounting m;
  f.vector3(n, sec, "rpy_deg", u::kDegToRad, Sign::kAny, false, m.rpy);
  f.number(n, sec, "yaw_sway_deg", u::kDegToRad, Sign::kNonNegative, Need::kOptional,
           m.yaw_sway_amplitude);
  const YAML::Node& const_map = n;
  const Need period = const_map["yaw_sway_deg"].IsDefined() ? Need::kRequired : Need::kOptional;
  f.number(n, sec, "yaw_sway_period_s", 1.0, Sign::kPositive, period, m.yaw_sway_period);
  f.number(n, sec, "sway_speed_ref_m_s", 1.0, Sign::kPositive, Need::kOptional, m.sway_speed_ref);
  s.mounting = m;
}

void readSegment(const YAML::Node& n, YamlFields& f, const std::string& sec, sim::Segment& g) {
  if (!n.IsMap()) return f.fail(n, sec + ": expected a map like {type: cruise, duration_s: 10}");
  std::string name;
  if (!f.text(n, sec, "type", Need::kRequired, name)) return;
  const std::optional<sim::SegmentType> type = sim::segmentTypeFromString(name);
  if (!type) {
    return f.fail(n["type"], sec +
                                 ".type: expected one of static, accelerate, cruise, turn, "
                                 "climb, stop, found '" +
                                 name + "'");
  }
  g.type = *type;
  std::vector<std::string> keys = {"type", "duration_s"};
  if (g.type == sim::SegmentType::kAccelerate) keys.push_back("speed_m_s");
  if (g.type == sim::SegmentType::kTurn) keys.insert(keys.end(), {"angle_deg", "bank_deg"});
  if (g.type == sim::SegmentType::kClimb) keys.push_back("pitch_deg");
  if (!f.checkMap(n, sec + " (" + name + ")", keys)) return;
  f.number(n, sec, "duration_s", 1.0, Sign::kPositive, Need::kRequired, g.duration);
  if (g.type == sim::SegmentType::kAccelerate) {
    f.number(n, sec, "speed_m_s", 1.0, Sign::kNonNegative, Need::kRequired, g.target_speed);
  }
  if (g.type == sim::SegmentType::kTurn) {
    f.number(n, sec, "angle_deg", u::kDegToRad, Sign::kAny, Need::kRequired, g.turn_angle);
    f.number(n, sec, "bank_deg", u::kDegToRad, Sign::kAny, Need::kOptional, g.bank);
  }
  if (g.type == sim::SegmentType::kClimb) {
    f.number(n, sec, "pitch_deg", u::kDegToRad, Sign::kAny, Need::kRequired, g.target_pitch);
  }
}

// A list of segments and {repeat: N, segments: [...]} groups, flattened.
void readSegments(const YAML::Node& list, YamlFields& f, const std::string& sec, int depth,
                  std::vector<sim::Segment>& out, SegmentLines& lines) {
  if (!list.IsSequence() || list.size() == 0) {
    return f.fail(list, sec + ": expected a non-empty list of segments");
  }
  for (std::size_t i = 0; i < list.size() && f.ok(); ++i) {
    const YAML::Node item = list[i];
    const std::string name = sec + "[" + std::to_string(i + 1) + "]";
    if (!item.IsMap() || !item["repeat"]) {
      sim::Segment g;
      readSegment(item, f, name, g);
      out.push_back(g);
      lines.push_back(YamlFields::lineOf(item));
      continue;
    }
    if (!f.checkMap(item, name, {"repeat", "segments"})) return;
    std::uint64_t times = 0;
    unsignedInteger(item, f, name, "repeat", times);
    if (f.ok() && (times < 1 || times > 100000)) {
      return f.fail(item["repeat"], name + ".repeat: expected 1 .. 100000");
    }
    if (f.ok() && (!item["segments"] || depth >= 8)) {
      return f.fail(item, name + ": expected 'segments' (groups nest at most 8 deep)");
    }
    std::vector<sim::Segment> group;
    SegmentLines group_lines;
    readSegments(item["segments"], f, name + ".segments", depth + 1, group, group_lines);
    for (std::uint64_t r = 0; r < times && f.ok(); ++r) {
      out.insert(out.end(), group.begin(), group.end());
      lines.insert(lines.end(), group_lines.begin(), group_lines.end());
    }
  }
}

void readScenario(const YAML::Node& root, YamlFields& f, sim::Scenario& s, SegmentLines& lines) {
  std::vector<std::string> keys = {"name", "seed",      "start_time_s", "initial", "imu",
                                   "gnss", "vibration", "mounting",     "segments"};
  // `kind: drive` (the default) is accepted; other kinds are calibration scenarios.
  if (root.IsMap() && root["kind"]) {
    keys.insert(keys.begin(), "kind");
    std::string kind = "drive";
    if (f.text(root, "", "kind", Need::kOptional, kind) && kind != "drive") {
      return f.fail(root["kind"], "kind '" + kind +
                                      "' is a calibration scenario (config::loadCalibScenario), "
                                      "not a drive: expected kind: drive here");
    }
  }
  if (!f.checkMap(root, "", keys)) return;
  s.name = detail::fileStem(f.path());
  f.text(root, "", "name", Need::kOptional, s.name);
  unsignedInteger(root, f, "", "seed", s.seed);
  double start_s = 0.0;
  f.number(root, "", "start_time_s", 1.0, Sign::kAny, Need::kOptional, start_s);
  s.start = Timestamp::fromSeconds(start_s);
  if (f.ok() && !root["initial"]) f.fail(root, "missing required key 'initial' in the top level");
  if (f.ok()) readInitial(root["initial"], f, s);
  if (f.ok() && root["imu"]) readImu(root["imu"], f, s);
  s.gnss.enabled = false;  // no section, no GNSS
  if (f.ok() && root["gnss"]) readGnss(root["gnss"], f, s.gnss);
  if (f.ok() && root["vibration"]) readVibration(root["vibration"], f, s);
  if (f.ok() && root["mounting"]) readMounting(root["mounting"], f, s);
  if (f.ok() && !root["segments"]) f.fail(root, "missing required key 'segments' in the top level");
  if (f.ok()) readSegments(root["segments"], f, "segments", 0, s.segments, lines);
}

}  // namespace

Result<sim::Scenario> loadScenario(const std::string& path) {
  const Result<YAML::Node> loaded = detail::loadYamlFile(path, "scenario file");
  if (!loaded) return loaded.error();
  const YAML::Node& root = loaded.value();
  YamlFields fields(path);
  sim::Scenario scenario;
  SegmentLines lines;
  try {
    readScenario(root, fields, scenario, lines);
  } catch (const YAML::Exception& e) {  // e.g. a subscript into a scalar
    return fileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
  if (!fields.ok()) return fields.error();
  std::optional<std::size_t> bad_segment;
  const Status valid = sim::validateScenario(scenario, &bad_segment);
  if (!valid) {
    const long line = bad_segment && *bad_segment < lines.size() ? lines[*bad_segment] : 0;
    return fileError(path, line, valid.error().message);
  }
  return scenario;
}

}  // namespace tandem::config
