// Reading back what `tandem calib multi-position --allan` needs from an allan.yaml (calib_io.h).
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "tandem/core/units.h"
#include "tandem/config/calib_io.h"
#include "yaml_fields.h"

namespace tandem::config {
namespace {

// A non-negative finite 3-vector drift.KEY, scaled to SI.
Result<Eigen::Vector3d> driftVector(const YAML::Node& drift, const std::string& path,
                                    const char* key, double si_per_unit) {
  const YAML::Node node = drift[key];
  const auto line = [&](const YAML::Node& n) { return n.Mark().is_null() ? 0 : n.Mark().line + 1; };
  if (!node.IsDefined() || !node.IsSequence() || node.size() != 3) {  // a missing key: IsSequence() throws
    return fileError(path, line(node.IsDefined() ? node : drift),
                     std::string("drift.") + key + ": expected a sequence of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    double x = 0.0;
    if (!YAML::convert<double>::decode(node[k], x) || !std::isfinite(x) || x < 0.0) {
      return fileError(path, line(node[k]),
                       std::string("drift.") + key + ": expected a number >= 0, found " +
                           node[k].Scalar());
    }
    v[k] = x * si_per_unit;
  }
  return v;
}

}  // namespace

Result<InRunInstability> readAllanInstability(const std::string& path) {
  const Result<YAML::Node> loaded = detail::loadYamlFile(path, "allan report");
  if (!loaded) return loaded.error();
  const YAML::Node& root = loaded.value();
  // A const lookup of a missing key, or into an empty, scalar or sequence document, is an
  // invalid node on which everything but IsDefined() throws.
  const YAML::Node drift = root.IsMap() ? root["drift"] : YAML::Node();
  if (!drift.IsDefined() || !drift.IsMap()) {
    return fileError(path, 0, "no drift block (expected the allan.yaml of tandem calib allan)");
  }
  InRunInstability out;
  out.file = path;
  auto gyro = driftVector(drift, path, "gyro_instability_deg_h", units::kDegPerHourToRadPerSec);
  if (!gyro) return gyro.error();
  auto accel = driftVector(drift, path, "accel_instability_mgal", units::kMilliGalToMPerSec2);
  if (!accel) return accel.error();
  auto gyro_rrw = driftVector(drift, path, "gyro_rrw_deg_h_sqrt_h",
                              units::kDegPerHourToRadPerSec / units::kSqrtSecondsPerHour);
  if (!gyro_rrw) return gyro_rrw.error();
  auto accel_rrw = driftVector(drift, path, "accel_rrw_m_s2_sqrt_s", 1.0);
  if (!accel_rrw) return accel_rrw.error();
  out.gyro = gyro.value();
  out.accel = accel.value();
  out.gyro_rrw = gyro_rrw.value();
  out.accel_rrw = accel_rrw.value();
  return out;
}

}  // namespace tandem::config
