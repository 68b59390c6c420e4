// writeRunConfig: the Tandem dialect, in the units of its keys, so that
// loadRunConfig reads the same values back (to ~1e-15 relative: values are
// written with 15 significant digits after the unit conversion, times exactly).
#include <yaml-cpp/yaml.h>

#include "config_sections.h"
#include "tandem/core/units.h"
#include "tandem/config/config.h"
#include "tandem/io/text_writer.h"

namespace tandem::config {

namespace {

namespace u = units;

void emitNumber(YAML::Emitter& out, const char* key, double value_si, double si_per_unit) {
  out << YAML::Key << key << YAML::Value << io::detail::unitText(value_si, si_per_unit);
}

void emitVector(YAML::Emitter& out, const char* key, const Eigen::Vector3d& value_si,
                double si_per_unit, bool scalar_if_equal) {
  out << YAML::Key << key << YAML::Value;
  if (scalar_if_equal && value_si.x() == value_si.y() && value_si.y() == value_si.z()) {
    out << io::detail::unitText(value_si.x(), si_per_unit);
    return;
  }
  out << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < 3; ++k) out << io::detail::unitText(value_si[k], si_per_unit);
  out << YAML::EndSeq;
}

void emitImu(YAML::Emitter& out, const ImuConfig& imu) {
  out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "file" << YAML::Value << imu.file;
  out << YAML::Key << "format" << YAML::Value
      << (imu.format == ImuConfig::Format::kRates ? "rates" : "increments");
  emitNumber(out, "rate_hz", imu.rate_hz, 1.0);
  emitVector(out, "mounting_rpy_deg", imu.mounting_rpy, u::kDegToRad, false);
  emitNumber(out, "time_offset_s", imu.time_offset_s, 1.0);
  const imu::ImuNoise& n = imu.noise;
  out << YAML::Key << "noise" << YAML::Value << YAML::BeginMap;
  emitVector(out, "arw_deg_sqrt_h", n.arw, u::kDegPerSqrtHourToRadPerSqrtSec, true);
  emitVector(out, "vrw_m_s_sqrt_h", n.vrw, u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec, true);
  emitVector(out, "gyro_bias_std_deg_h", n.gyro_bias_std, u::kDegPerHourToRadPerSec, true);
  emitVector(out, "accel_bias_std_mgal", n.accel_bias_std, u::kMilliGalToMPerSec2, true);
  emitVector(out, "gyro_scale_std_ppm", n.gyro_scale_std, u::kPpm, true);
  emitVector(out, "accel_scale_std_ppm", n.accel_scale_std, u::kPpm, true);
  emitNumber(out, "corr_time_h", n.corr_time, u::kSecondsPerHour);
  const auto initial_std = [&](const char* key, const std::optional<Eigen::Vector3d>& v, double si_per_unit) {
    if (v) emitVector(out, key, *v, si_per_unit, true);
  };
  initial_std("gyro_bias_initial_std_deg_h", n.gyro_bias_initial_std, u::kDegPerHourToRadPerSec);
  initial_std("accel_bias_initial_std_mgal", n.accel_bias_initial_std, u::kMilliGalToMPerSec2);
  initial_std("gyro_scale_initial_std_ppm", n.gyro_scale_initial_std, u::kPpm);
  initial_std("accel_scale_initial_std_ppm", n.accel_scale_initial_std, u::kPpm);
  out << YAML::EndMap << YAML::EndMap;
}

void emitGnss(YAML::Emitter& out, const GnssConfig& gnss) {
  out << YAML::Key << "gnss" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "file" << YAML::Value << gnss.file;
  out << YAML::Key << "format" << YAML::Value
      << (gnss.format == GnssConfig::Format::kRtklib ? "rtklib" : "i2nav");
  emitVector(out, "lever_arm_m", gnss.p_b_a_b, 1.0, false);
  out << YAML::Key << "use_velocity" << YAML::Value << gnss.use_velocity;
  out << YAML::EndMap;
}

void emitInitial(YAML::Emitter& out, const InitialConfig& init) {
  out << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
  if (init.time_s) emitNumber(out, "time_s", *init.time_s, 1.0);
  if (init.p_llh) {
    emitNumber(out, "lat_deg", init.p_llh->x(), u::kDegToRad);
    emitNumber(out, "lon_deg", init.p_llh->y(), u::kDegToRad);
    emitNumber(out, "h_m", init.p_llh->z(), 1.0);
  }
  if (init.v_n) emitVector(out, "vel_ned_m_s", *init.v_n, 1.0, false);
  if (init.rpy) emitVector(out, "rpy_deg", *init.rpy, u::kDegToRad, false);
  emitVector(out, "pos_std_m", init.pos_std_n, 1.0, false);
  emitVector(out, "vel_std_m_s", init.vel_std_n, 1.0, false);
  emitVector(out, "rpy_std_deg", init.rpy_std, u::kDegToRad, false);
  out << YAML::Key << "align" << YAML::Value << init.align;
  if (!init.gyro_bias.isZero(0.0)) emitVector(out, "gyro_bias_deg_h", init.gyro_bias, u::kDegPerHourToRadPerSec, false);
  if (!init.accel_bias.isZero(0.0)) emitVector(out, "accel_bias_mgal", init.accel_bias, u::kMilliGalToMPerSec2, false);
  if (!init.gyro_scale.isZero(0.0)) emitVector(out, "gyro_scale_ppm", init.gyro_scale, u::kPpm, false);
  if (!init.accel_scale.isZero(0.0)) emitVector(out, "accel_scale_ppm", init.accel_scale, u::kPpm, false);
  out << YAML::EndMap;
}

}  // namespace

Status writeRunConfig(const std::string& path, const RunConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  emitImu(out, config.imu);
  if (config.gnss) emitGnss(out, *config.gnss);
  emitInitial(out, config.initial);
  if (config.end_time_s) emitNumber(out, "end_time_s", *config.end_time_s, 1.0);
  if (!config.output_dir.empty()) out << YAML::Key << "output_dir" << YAML::Value << config.output_dir;
  detail::emitEkfSection(out, config.ekf);
  detail::emitSmootherSection(out, config.smoother);
  detail::emitCalibrateSection(out, config.calibrate);
  out << YAML::EndMap;
  if (!out.good()) return fileError(path, 0, std::string("cannot format the config: ") + out.GetLastError());

  Result<io::detail::AtomicTextFile> file = io::detail::AtomicTextFile::open(path);
  if (!file) return file.error();
  file.value().append("# Tandem run configuration (keys and units: docs/formats.md)\n");
  file.value().append(out.c_str());
  file.value().endLine();
  return file.value().commit();
}

}  // namespace tandem::config
