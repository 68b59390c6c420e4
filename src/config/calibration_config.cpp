#include "tandem/config/calibration_config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "tandem/core/units.h"
#include "tandem/io/text_writer.h"

namespace tandem::config {

std::string observabilityNote(double posterior_std, double prior_std) {
  return posterior_std > kPriorDominatedRatio * prior_std ? "prior-dominated" : "measured";
}

namespace {

void emitVector(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < 3; ++k) out << io::detail::exactText(v[k]);
  out << YAML::EndSeq;
}

}  // namespace

Status writeCalibrationFile(const std::string& path, const CalibrationEstimates& e) {
  const bool dt = e.time_offset_s && e.time_offset_std_s && e.time_offset_prior_std_s;
  const bool lever = e.lever_arm_m && e.lever_arm_std_m;
  const bool mounting = e.mounting_rpy && e.mounting_rpy_std;
  const double deg = units::kRadToDeg;
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "estimator" << YAML::Value << e.estimator;
  if (dt) {
    out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap << YAML::Key << "time_offset_s"
        << YAML::Value << io::detail::exactText(*e.time_offset_s) << YAML::EndMap;
  }
  if (lever) {
    out << YAML::Key << "gnss" << YAML::Value << YAML::BeginMap << YAML::Key << "lever_arm_m"
        << YAML::Value;
    emitVector(out, *e.lever_arm_m);
    out << YAML::EndMap;
  }
  if (mounting) {
    out << YAML::Key << "ekf" << YAML::Value << YAML::BeginMap << YAML::Key << "nhc_mounting_rpy_deg" << YAML::Value;
    emitVector(out, *e.mounting_rpy * deg);
    out << YAML::EndMap;
  }
  out << YAML::Key << "std" << YAML::Value << YAML::BeginMap;
  if (dt) {
    out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap << YAML::Key << "time_offset_s"
        << YAML::Value << io::detail::exactText(*e.time_offset_std_s) << YAML::EndMap;
  }
  if (lever) {
    out << YAML::Key << "gnss" << YAML::Value << YAML::BeginMap << YAML::Key << "lever_arm_m"
        << YAML::Value;
    emitVector(out, *e.lever_arm_std_m);
    out << YAML::EndMap;
  }
  if (mounting) {
    out << YAML::Key << "ekf" << YAML::Value << YAML::BeginMap << YAML::Key << "nhc_mounting_rpy_deg" << YAML::Value;
    emitVector(out, *e.mounting_rpy_std * deg);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "prior" << YAML::Value << YAML::BeginMap;
  if (dt) {
    out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap << YAML::Key << "time_offset_s"
        << YAML::Value << io::detail::exactText(e.time_offset_prior_s) << YAML::Key
        << "time_offset_std_s" << YAML::Value << io::detail::exactText(*e.time_offset_prior_std_s)
        << YAML::EndMap;
  }
  if (lever) {
    out << YAML::Key << "gnss" << YAML::Value << YAML::BeginMap << YAML::Key << "lever_arm_m"
        << YAML::Value;
    emitVector(out, e.lever_arm_prior_m);
    out << YAML::Key << "lever_arm_std_m" << YAML::Value
        << io::detail::exactText(e.lever_arm_prior_std_m) << YAML::EndMap;
  }
  if (mounting) {
    out << YAML::Key << "ekf" << YAML::Value << YAML::BeginMap << YAML::Key << "nhc_mounting_rpy_deg" << YAML::Value;
    emitVector(out, e.mounting_rpy_prior * deg);
    out << YAML::Key << "mounting_std_deg" << YAML::Value << io::detail::exactText(e.mounting_prior_std * deg)
        << YAML::EndMap;
  }
  out << YAML::EndMap;
  // Observability: a component whose std the data barely reduced is the prior's, not a measurement.
  out << YAML::Key << "observability" << YAML::Value << YAML::BeginMap;
  if (dt) {
    out << YAML::Key << "imu" << YAML::Value << YAML::BeginMap << YAML::Key << "time_offset_s"
        << YAML::Value << observabilityNote(*e.time_offset_std_s, *e.time_offset_prior_std_s)
        << YAML::EndMap;
  }
  if (lever) {
    out << YAML::Key << "gnss" << YAML::Value << YAML::BeginMap << YAML::Key << "lever_arm_m"
        << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 3; ++k) {
      out << observabilityNote((*e.lever_arm_std_m)[k], e.lever_arm_prior_std_m);
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  if (mounting) {
    out << YAML::Key << "ekf" << YAML::Value << YAML::BeginMap << YAML::Key << "nhc_mounting_rpy_deg" << YAML::Value
        << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 3; ++k) out << observabilityNote((*e.mounting_rpy_std)[k], e.mounting_prior_std);
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  if (!out.good()) {
    return fileError(path, 0, std::string("cannot format the calibration: ") + out.GetLastError());
  }
  Result<io::detail::AtomicTextFile> file = io::detail::AtomicTextFile::open(path);
  if (!file) return file.error();
  file.value().append(
      "# Tandem calibration (docs/formats.md#calibration-output): estimates under the run "
      "config's keys,\n# 1-sigma under std; prior-dominated = the data barely reduced the prior "
      "std (not a measurement)\n");
  file.value().append(out.c_str());
  file.value().endLine();
  return file.value().commit();
}

RunConfig calibratedConfig(const RunConfig& config, const CalibrationEstimates& e) {
  RunConfig out = config;
  const auto absolute = [](std::string& p) {
    if (!p.empty()) p = std::filesystem::absolute(p).lexically_normal().string();
  };
  absolute(out.imu.file);
  if (out.gnss) absolute(out.gnss->file);
  absolute(out.output_dir);
  if (e.time_offset_s) out.imu.time_offset_s = *e.time_offset_s;
  if (e.lever_arm_m && out.gnss) out.gnss->p_b_a_b = *e.lever_arm_m;
  if (e.mounting_rpy) out.ekf.nhc_mounting_rpy = *e.mounting_rpy;
  return out;
}

}  // namespace tandem::config
