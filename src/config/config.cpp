// Run configuration loader and the Tandem dialect (keys carry their units;
// converted to SI once, here). Key reference: docs/formats.md.
#include "tandem/config/config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "config_dialects.h"
#include "config_sections.h"
#include "tandem/core/units.h"

namespace tandem::config {

namespace detail {

namespace {

namespace u = units;

const std::vector<std::string> kTopKeys = {"imu",        "gnss", "initial",  "end_time_s",
                                           "output_dir", "ekf",  "smoother", "calibrate"};
const std::vector<std::string> kImuKeys = {"file", "format", "rate_hz", "mounting_rpy_deg",
                                           "time_offset_s", "noise"};
const std::vector<std::string> kNoiseKeys = {
    "arw_deg_sqrt_h",      "vrw_m_s_sqrt_h",     "gyro_bias_std_deg_h", "accel_bias_std_mgal",
    "gyro_scale_std_ppm", "accel_scale_std_ppm", "corr_time_h",
    "gyro_bias_initial_std_deg_h", "accel_bias_initial_std_mgal", "gyro_scale_initial_std_ppm",
    "accel_scale_initial_std_ppm"};
const std::vector<std::string> kGnssKeys = {"file", "format", "lever_arm_m", "use_velocity"};
const std::vector<std::string> kInitialKeys = {
    "time_s",      "lat_deg",    "lon_deg",         "h_m",           "vel_ned_m_s",
    "rpy_deg",     "pos_std_m",  "vel_std_m_s",     "rpy_std_deg",   "align",
    "gyro_bias_deg_h", "accel_bias_mgal", "gyro_scale_ppm", "accel_scale_ppm"};

void parseNoise(const YAML::Node& node, YamlFields& f, imu::ImuNoise& noise) {
  const std::string s = "imu.noise";
  if (!f.checkMap(node, s, kNoiseKeys)) return;
  constexpr Sign kNonNeg = Sign::kNonNegative;
  f.vector3(node, s, "arw_deg_sqrt_h", u::kDegPerSqrtHourToRadPerSqrtSec, kNonNeg, true, noise.arw);
  f.vector3(node, s, "vrw_m_s_sqrt_h", u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec, kNonNeg, true,
            noise.vrw);
  f.vector3(node, s, "gyro_bias_std_deg_h", u::kDegPerHourToRadPerSec, kNonNeg, true,
            noise.gyro_bias_std);
  f.vector3(node, s, "accel_bias_std_mgal", u::kMilliGalToMPerSec2, kNonNeg, true,
            noise.accel_bias_std);
  f.vector3(node, s, "gyro_scale_std_ppm", u::kPpm, kNonNeg, true, noise.gyro_scale_std);
  f.vector3(node, s, "accel_scale_std_ppm", u::kPpm, kNonNeg, true, noise.accel_scale_std);
  f.number(node, s, "corr_time_h", u::kSecondsPerHour, Sign::kPositive, Need::kOptional,
           noise.corr_time);
  const auto initial_std = [&](const char* key, double si_per_unit, std::optional<Eigen::Vector3d>& out) {
    f.vector3(node, s, key, si_per_unit, kNonNeg, true, out);
  };
  initial_std("gyro_bias_initial_std_deg_h", u::kDegPerHourToRadPerSec, noise.gyro_bias_initial_std);
  initial_std("accel_bias_initial_std_mgal", u::kMilliGalToMPerSec2, noise.accel_bias_initial_std);
  initial_std("gyro_scale_initial_std_ppm", u::kPpm, noise.gyro_scale_initial_std);
  initial_std("accel_scale_initial_std_ppm", u::kPpm, noise.accel_scale_initial_std);
}

// Plausible ranges of the config's numbers (beyond them a value is a typo or a unit error, and times
// would overflow the integer-nanosecond clock).
constexpr double kMinImuRateHz = 1.0;
constexpr double kMaxImuRateHz = 100000.0;
constexpr double kMaxTimeOffsetS = 604800.0;
constexpr double kMaxTimeS = 4.0e9;  // Unix time to 2096; GPS seconds of week; int64 ns holds 9.2e9 s
constexpr double kMaxLatitudeDeg = 89.9;

void requireRange(YamlFields& f, const YAML::Node& map, const std::string& name, double value, double lo, double hi,
                  const std::string& what) {
  if (!f.ok() || (value >= lo && value <= hi)) return;
  const std::string key = name.substr(name.rfind('.') + 1);
  char range[96];
  std::snprintf(range, sizeof range, "[%.15g, %.15g]", lo, hi);
  f.fail(map[key], name + ": expected " + what + " in " + range + ", found " + map[key].Scalar());
}

void parseImu(const YAML::Node& node, YamlFields& f, RunConfig& config) {
  const std::string s = "imu";
  if (!f.checkMap(node, s, kImuKeys)) return;
  ImuConfig& imu = config.imu;
  if (f.text(node, s, "file", Need::kRequired, imu.file)) {
    imu.file = resolveAgainstConfig(config.source_path, imu.file);
  }
  std::string format = "increments";
  f.choice(node, s, "format", {"increments", "rates"}, format);
  imu.format = format == "rates" ? ImuConfig::Format::kRates : ImuConfig::Format::kIncrements;
  if (f.number(node, s, "rate_hz", 1.0, Sign::kPositive, Need::kRequired, imu.rate_hz)) {
    requireRange(f, node, "imu.rate_hz", imu.rate_hz, kMinImuRateHz, kMaxImuRateHz, "an IMU rate [Hz]");
  }
  f.vector3(node, s, "mounting_rpy_deg", u::kDegToRad, Sign::kAny, false, imu.mounting_rpy);
  if (f.number(node, s, "time_offset_s", 1.0, Sign::kAny, Need::kOptional, imu.time_offset_s)) {
    requireRange(f, node, "imu.time_offset_s", imu.time_offset_s, -kMaxTimeOffsetS, kMaxTimeOffsetS,
                 "a time offset [s] of at most one GPS week");
  }
  const YAML::Node noise = node["noise"];
  if (noise.IsDefined()) {
    parseNoise(noise, f, imu.noise);
  } else if (f.ok()) {
    config.notes.push_back(f.path() + ":" + std::to_string(YamlFields::lineOf(node)) +
                           ": imu.noise not given: the default noise model is used");
  }
}

void parseGnss(const YAML::Node& node, YamlFields& f, RunConfig& config) {
  const std::string s = "gnss";
  if (!f.checkMap(node, s, kGnssKeys)) return;
  GnssConfig gnss;
  if (f.text(node, s, "file", Need::kRequired, gnss.file)) {
    gnss.file = resolveAgainstConfig(config.source_path, gnss.file);
  }
  std::string format = "i2nav";
  f.choice(node, s, "format", {"i2nav", "rtklib"}, format);
  gnss.format = format == "rtklib" ? GnssConfig::Format::kRtklib : GnssConfig::Format::kI2nav;
  f.vector3(node, s, "lever_arm_m", 1.0, Sign::kAny, false, gnss.p_b_a_b);
  f.boolean(node, s, "use_velocity", gnss.use_velocity);
  config.gnss = gnss;
}

void parseInitial(const YAML::Node& node, YamlFields& f, InitialConfig& init) {
  const std::string s = "initial";
  if (!f.checkMap(node, s, kInitialKeys)) return;
  constexpr Sign kAny = Sign::kAny;
  constexpr Sign kNonNeg = Sign::kNonNegative;
  if (f.number(node, s, "time_s", 1.0, kAny, init.time_s)) {
    requireRange(f, node, "initial.time_s", *init.time_s, -kMaxTimeS, kMaxTimeS, "a time [s]");
  }
  // Position: all three keys or none.
  const int given = node["lat_deg"].IsDefined() + node["lon_deg"].IsDefined() + node["h_m"].IsDefined();
  if (given != 0) {
    double lat = 0.0;
    double lon = 0.0;
    double h = 0.0;
    f.number(node, s, "lat_deg", 1.0, kAny, Need::kRequired, lat);
    f.number(node, s, "lon_deg", 1.0, kAny, Need::kRequired, lon);
    f.number(node, s, "h_m", 1.0, kAny, Need::kRequired, h);
    // The local-level (NED) mechanization is singular at the poles (1/cos(lat) in the longitude rate).
    if (f.ok() && !(std::abs(lat) <= kMaxLatitudeDeg)) {
      f.fail(node["lat_deg"], "initial.lat_deg: expected a latitude in [-89.9, 89.9] (the NED mechanization is "
                              "singular at the poles), found " + node["lat_deg"].Scalar());
    }
    if (f.ok() && (lon < -180.0 || lon > 360.0)) {
      f.fail(node["lon_deg"], "initial.lon_deg: expected a longitude in [-180, 360], found " + node["lon_deg"].Scalar());
    }
    init.p_llh = Eigen::Vector3d(lat * u::kDegToRad, lon * u::kDegToRad, h);
  }
  f.vector3(node, s, "vel_ned_m_s", 1.0, kAny, false, init.v_n);
  f.vector3(node, s, "rpy_deg", u::kDegToRad, kAny, false, init.rpy);
  f.vector3(node, s, "pos_std_m", 1.0, kNonNeg, true, init.pos_std_n);
  f.vector3(node, s, "vel_std_m_s", 1.0, kNonNeg, true, init.vel_std_n);
  f.vector3(node, s, "rpy_std_deg", u::kDegToRad, kNonNeg, true, init.rpy_std);
  f.choice(node, s, "align", {"none", "static", "motion", "track"}, init.align);
  f.vector3(node, s, "gyro_bias_deg_h", u::kDegPerHourToRadPerSec, kAny, true, init.gyro_bias);
  f.vector3(node, s, "accel_bias_mgal", u::kMilliGalToMPerSec2, kAny, true, init.accel_bias);
  f.vector3(node, s, "gyro_scale_ppm", u::kPpm, kAny, true, init.gyro_scale);
  f.vector3(node, s, "accel_scale_ppm", u::kPpm, kAny, true, init.accel_scale);
}

// True if the estimator section `name` is given (a map; anything else is an error).
bool sectionGiven(const YAML::Node& root, const std::string& name, YamlFields& f) {
  const YAML::Node section = root[name];
  if (!section.IsDefined() || !f.ok()) return false;
  if (!section.IsMap()) {
    f.fail(section, "expected '" + name + "' to be a map of keys");
    return false;
  }
  return true;
}

}  // namespace

std::string resolveAgainstConfig(const std::string& config_path, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  const std::filesystem::path base = std::filesystem::path(config_path).parent_path();
  return (base / p).lexically_normal().string();
}

void parseTandemDialect(const YAML::Node& root, YamlFields& f, RunConfig& config) {
  config.dialect = "tandem";
  if (!f.checkMap(root, "", kTopKeys)) return;
  const YAML::Node imu = root["imu"];
  if (!imu.IsDefined()) {
    f.fail(root, "missing required section 'imu' (with at least imu.file and imu.rate_hz)");
    return;
  }
  parseImu(imu, f, config);
  if (root["gnss"].IsDefined()) parseGnss(root["gnss"], f, config);
  if (root["initial"].IsDefined()) parseInitial(root["initial"], f, config.initial);
  if (f.number(root, "", "end_time_s", 1.0, Sign::kAny, config.end_time_s)) {
    requireRange(f, root, "end_time_s", *config.end_time_s, -kMaxTimeS, kMaxTimeS, "a time [s]");
  }
  if (f.text(root, "", "output_dir", Need::kOptional, config.output_dir)) {
    config.output_dir = resolveAgainstConfig(config.source_path, config.output_dir);
  }
  if (sectionGiven(root, "ekf", f)) parseEkfSection(root["ekf"], f, config.ekf);
  if (sectionGiven(root, "smoother", f)) parseSmootherSection(root["smoother"], f, config.smoother);
  if (sectionGiven(root, "calibrate", f)) parseCalibrateSection(root["calibrate"], f, config.calibrate);
}

}  // namespace detail

Result<RunConfig> loadRunConfig(const std::string& path) {
  const Result<YAML::Node> loaded = detail::loadYamlFile(path, "config file");
  if (!loaded) return loaded.error();
  const YAML::Node& root = loaded.value();
  if (!root.IsDefined() || root.IsNull()) {
    return fileError(path, 0, "empty config (expected a map with at least imu.file and imu.rate_hz)");
  }
  RunConfig config;
  config.source_path = path;
  detail::YamlFields fields(path);
  try {
    const YAML::Node& const_root = root;  // const access never inserts keys
    if (const_root.IsMap() && const_root["imupath"].IsDefined()) {
      detail::parseKfGinsDialect(const_root, fields, config);
    } else {
      detail::parseTandemDialect(const_root, fields, config);
    }
  } catch (const YAML::Exception& e) {  // defensive: yaml-cpp throws on odd node shapes
    return fileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, e.msg);
  }
  if (!fields.ok()) return fields.error();
  return config;
}

}  // namespace tandem::config
