#pragma once
// Internal to the io module: the two run-config dialects (see config.h).
#include <yaml-cpp/yaml.h>

#include <string>

#include "tandem/config/config.h"
#include "yaml_fields.h"

namespace tandem::config::detail {

// Both fill `config` from the root map; errors go into `fields`.
void parseTandemDialect(const YAML::Node& root, YamlFields& fields, RunConfig& config);
void parseKfGinsDialect(const YAML::Node& root, YamlFields& fields, RunConfig& config);

// A path from the config, resolved against the config file's directory
// (absolute paths unchanged).
std::string resolveAgainstConfig(const std::string& config_path, const std::string& path);

}  // namespace tandem::config::detail
