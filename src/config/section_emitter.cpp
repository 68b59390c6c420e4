// SectionEmitter (config_sections.h): a section's non-default keys, in the units of the keys.
#include "config_sections.h"
#include "tandem/io/text_writer.h"

namespace tandem::config::detail {

SectionEmitter::~SectionEmitter() {
  if (open_) out_ << YAML::EndMap;
}

void SectionEmitter::key(const char* key) {
  if (!open_) out_ << YAML::Key << name_ << YAML::Value << YAML::BeginMap;
  open_ = true;
  out_ << YAML::Key << key << YAML::Value;
}

void SectionEmitter::number(const char* key, double value, double default_value, double si_per_unit) {
  if (value == default_value) return;
  this->key(key);
  out_ << io::detail::unitText(value, si_per_unit);
}

void SectionEmitter::vector2(const char* key, const Eigen::Vector2d& value, const Eigen::Vector2d& default_value) {
  if (value == default_value) return;
  this->key(key);
  out_ << YAML::Flow << YAML::BeginSeq << io::detail::exactText(value.x()) << io::detail::exactText(value.y()) << YAML::EndSeq;
}

void SectionEmitter::vector3(const char* key, const Eigen::Vector3d& value, const Eigen::Vector3d& default_value,
                             double si_per_unit) {
  if (value == default_value) return;
  this->key(key);
  out_ << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < 3; ++k) out_ << io::detail::unitText(value[k], si_per_unit);
  out_ << YAML::EndSeq;
}

void SectionEmitter::boolean(const char* key, bool value, bool default_value) {
  if (value == default_value) return;
  this->key(key);
  out_ << value;
}

void SectionEmitter::text(const char* key, const std::string& value, const std::string& default_value) {
  if (value == default_value) return;
  this->key(key);
  out_ << value;
}

}  // namespace tandem::config::detail
