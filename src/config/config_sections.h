#pragma once
// Internal to the io module: the estimators' sections of a Tandem run config
// (ekf:, smoother:, calibrate:), read by loadRunConfig from its one parse and
// written back by writeRunConfig. Each parser expects a map node; errors go
// into `fields`. Each emitter writes the keys whose values differ from the
// defaults, in the units of the keys (nothing when all are defaults).
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>

#include "tandem/config/calibrate_config.h"
#include "tandem/config/estimator_config.h"
#include "tandem/config/smoother_config.h"
#include "yaml_fields.h"

namespace tandem::config::detail {

void parseEkfSection(const YAML::Node& section, YamlFields& fields, EkfConfig& out);
void parseSmootherSection(const YAML::Node& section, YamlFields& fields, SmootherConfig& out);
void parseCalibrateSection(const YAML::Node& section, YamlFields& fields, CalibrateConfig& out);

void emitEkfSection(YAML::Emitter& out, const EkfConfig& config);
void emitSmootherSection(YAML::Emitter& out, const SmootherConfig& config);
void emitCalibrateSection(YAML::Emitter& out, const CalibrateConfig& config);

// One section's keys whose values differ from their defaults: the section's key
// and map are opened at the first such key and closed by the destructor.
class SectionEmitter {
 public:
  SectionEmitter(YAML::Emitter& out, std::string name) : out_(out), name_(std::move(name)) {}
  SectionEmitter(const SectionEmitter&) = delete;
  SectionEmitter& operator=(const SectionEmitter&) = delete;
  ~SectionEmitter();

  // Values in SI; written divided by si_per_unit (the key's unit).
  void number(const char* key, double value, double default_value, double si_per_unit = 1.0);
  void vector2(const char* key, const Eigen::Vector2d& value, const Eigen::Vector2d& default_value);
  void vector3(const char* key, const Eigen::Vector3d& value, const Eigen::Vector3d& default_value,
               double si_per_unit = 1.0);
  void boolean(const char* key, bool value, bool default_value);
  void text(const char* key, const std::string& value, const std::string& default_value);

 private:
  void key(const char* key);

  YAML::Emitter& out_;
  std::string name_;
  bool open_ = false;
};

}  // namespace tandem::config::detail
