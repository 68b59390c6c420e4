// The KF-GINS config dialect (i2Nav-WHU/KF-GINS dataset/kf-gins.yaml), mapped
// onto RunConfig; the table is in docs/formats.md. KF-GINS inputs are i2Nav
// increments and i2Nav GNSS position (no velocity), mounting identity.
#include <cmath>
#include <filesystem>

#include "config_dialects.h"
#include "tandem/core/units.h"

namespace tandem::config::detail {

namespace {

namespace u = units;

const std::vector<std::string> kKfGinsKeys = {
    "imupath",     "gnsspath",    "outputpath",   "imudatalen",   "imudatarate", "starttime",
    "endtime",     "initpos",     "initvel",      "initatt",      "initposstd",  "initvelstd",
    "initattstd",  "imunoise",    "antlever",     "initgyrbias",  "initaccbias", "initgyrscale",
    "initaccscale", "initbgstd",  "initbastd",    "initsgstd",    "initsastd",   "isuseoutage",
    "outagetime",  "outagelen",   "outageperiod"};
// Accepted, with no Tandem meaning (noted): initial sensor-error std (Tandem
// uses the noise model's std) and OB_GINS' simulated outages.
const std::vector<std::string> kIgnoredKeys = {"initbgstd",   "initbastd",  "initsgstd",
                                               "initsastd",   "isuseoutage", "outagetime",
                                               "outagelen",   "outageperiod"};
const std::vector<std::string> kImuNoiseKeys = {"arw",   "vrw",   "gbstd",   "abstd",
                                                "gsstd", "asstd", "corrtime"};

// KF-GINS runs from its repository root with paths like "./dataset/x.txt":
// prefer the config's directory, fall back to the working directory (noted).
std::string resolveKfGinsPath(const YAML::Node& root, const char* key, YamlFields& f,
                              const std::string& given, RunConfig& config) {
  const std::string next_to_config = resolveAgainstConfig(config.source_path, given);
  std::error_code ec;
  if (std::filesystem::exists(next_to_config, ec) || std::filesystem::path(given).is_absolute()) {
    return next_to_config;
  }
  if (std::filesystem::exists(given, ec)) {
    config.notes.push_back(f.path() + ":" + std::to_string(YamlFields::lineOf(root[key])) + ": " +
                           key + " '" + given +
                           "' is not next to the config; using it relative to the working "
                           "directory (KF-GINS convention)");
    return std::filesystem::path(given).lexically_normal().string();
  }
  return next_to_config;
}

void parseImuNoise(const YAML::Node& node, YamlFields& f, imu::ImuNoise& noise) {
  const std::string s = "imunoise";
  if (!f.checkMap(node, s, kImuNoiseKeys)) return;
  constexpr Sign kNonNeg = Sign::kNonNegative;
  f.vector3(node, s, "arw", u::kDegPerSqrtHourToRadPerSqrtSec, kNonNeg, true, noise.arw);
  f.vector3(node, s, "vrw", u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec, kNonNeg, true, noise.vrw);
  f.vector3(node, s, "gbstd", u::kDegPerHourToRadPerSec, kNonNeg, true, noise.gyro_bias_std);
  f.vector3(node, s, "abstd", u::kMilliGalToMPerSec2, kNonNeg, true, noise.accel_bias_std);
  f.vector3(node, s, "gsstd", u::kPpm, kNonNeg, true, noise.gyro_scale_std);
  f.vector3(node, s, "asstd", u::kPpm, kNonNeg, true, noise.accel_scale_std);
  f.number(node, s, "corrtime", u::kSecondsPerHour, Sign::kPositive, Need::kOptional, noise.corr_time);
}

void parseKfGinsInitial(const YAML::Node& root, YamlFields& f, RunConfig& config) {
  constexpr Sign kAny = Sign::kAny;
  constexpr Sign kNonNeg = Sign::kNonNegative;
  InitialConfig& init = config.initial;
  f.number(root, "", "starttime", 1.0, kAny, init.time_s);
  double end_time = -1.0;
  if (f.number(root, "", "endtime", 1.0, kAny, Need::kOptional, end_time) && end_time >= 0.0) {
    config.end_time_s = end_time;  // KF-GINS: -1 = to the end of the IMU file
  }
  std::optional<Eigen::Vector3d> pos;
  if (f.vector3(root, "", "initpos", 1.0, kAny, false, pos)) {
    if (!(std::abs(pos->x()) <= 89.9)) {
      f.fail(root["initpos"], "initpos: expected a latitude in [-89.9, 89.9] deg first (the NED mechanization is "
                              "singular at the poles)");
    }
    init.p_llh = Eigen::Vector3d(pos->x() * u::kDegToRad, pos->y() * u::kDegToRad, pos->z());
  }
  f.vector3(root, "", "initvel", 1.0, kAny, false, init.v_n);
  f.vector3(root, "", "initatt", u::kDegToRad, kAny, false, init.rpy);
  f.vector3(root, "", "initposstd", 1.0, kNonNeg, true, init.pos_std_n);
  f.vector3(root, "", "initvelstd", 1.0, kNonNeg, true, init.vel_std_n);
  f.vector3(root, "", "initattstd", u::kDegToRad, kNonNeg, true, init.rpy_std);
  f.vector3(root, "", "initgyrbias", u::kDegPerHourToRadPerSec, kAny, true, init.gyro_bias);
  f.vector3(root, "", "initaccbias", u::kMilliGalToMPerSec2, kAny, true, init.accel_bias);
  f.vector3(root, "", "initgyrscale", u::kPpm, kAny, true, init.gyro_scale);
  f.vector3(root, "", "initaccscale", u::kPpm, kAny, true, init.accel_scale);
}

}  // namespace

void parseKfGinsDialect(const YAML::Node& root, YamlFields& f, RunConfig& config) {
  config.dialect = "kf-gins";
  if (!f.checkMap(root, "", kKfGinsKeys)) return;
  constexpr Sign kAny = Sign::kAny;

  std::string path;
  if (f.text(root, "", "imupath", Need::kRequired, path)) {
    config.imu.file = resolveKfGinsPath(root, "imupath", f, path, config);
  }
  config.imu.format = ImuConfig::Format::kIncrements;
  f.number(root, "", "imudatarate", 1.0, Sign::kPositive, Need::kRequired, config.imu.rate_hz);
  double columns = 7.0;
  if (f.number(root, "", "imudatalen", 1.0, kAny, Need::kOptional, columns) && columns < 7.0) {
    f.fail(root["imudatalen"], "imudatalen: expected at least 7 columns, found " +
                                   root["imudatalen"].Scalar());
  }
  if (root["imunoise"].IsDefined()) parseImuNoise(root["imunoise"], f, config.imu.noise);

  if (f.text(root, "", "gnsspath", Need::kOptional, path)) {
    GnssConfig gnss;
    gnss.file = resolveKfGinsPath(root, "gnsspath", f, path, config);
    gnss.format = GnssConfig::Format::kI2nav;
    gnss.use_velocity = false;
    f.vector3(root, "", "antlever", 1.0, kAny, false, gnss.p_b_a_b);
    config.gnss = gnss;
  } else if (root["antlever"].IsDefined() && f.ok()) {
    config.notes.push_back(f.path() + ":" + std::to_string(YamlFields::lineOf(root["antlever"])) +
                           ": antlever ignored: no gnsspath");
  }
  if (f.text(root, "", "outputpath", Need::kOptional, path)) {
    config.output_dir = resolveKfGinsPath(root, "outputpath", f, path, config);
  }

  parseKfGinsInitial(root, f, config);
  if (!f.ok()) return;
  for (const std::string& key : kIgnoredKeys) {
    if (!root[key].IsDefined()) continue;
    config.notes.push_back(f.path() + ":" + std::to_string(YamlFields::lineOf(root[key])) + ": " +
                           key + " accepted and ignored (no Tandem equivalent)");
  }
  if (root["imudatalen"].IsDefined() && columns > 7.0) {
    config.notes.push_back(f.path() + ":" + std::to_string(YamlFields::lineOf(root["imudatalen"])) +
                           ": imudatalen " + root["imudatalen"].Scalar() +
                           ": only the first 7 IMU columns are used");
  }
}

}  // namespace tandem::config::detail
