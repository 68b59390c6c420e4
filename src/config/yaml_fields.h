#pragma once
// Internal to the io module: typed, unit-converting access to YAML map keys
// with "file:line: what was expected" errors (yaml-cpp marks are 0-based; the
// messages are 1-based). The first error wins: once one call fails, the rest
// do nothing and return false, so a section reads as a flat list of calls
// followed by one `if (!fields.ok())`.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/result.h"

namespace tandem::config::detail {

enum class Need { kOptional, kRequired };
enum class Sign { kAny, kNonNegative, kPositive };

class YamlFields {
 public:
  explicit YamlFields(std::string path) : path_(std::move(path)) {}

  bool ok() const { return !error_; }
  const Error& error() const { return *error_; }
  const std::string& path() const { return path_; }
  // Records an error at `at` (its line) unless one is recorded already.
  void fail(const YAML::Node& at, const std::string& what);
  void failAtLine(long line, const std::string& what);

  // `node` must be a map whose keys are all in `allowed`, without duplicates.
  // `section` names it in messages ("imu.noise"; "" = the top level).
  bool checkMap(const YAML::Node& node, const std::string& section,
                const std::vector<std::string>& allowed);

  // Each reader: true if the key is present and valid (out set, multiplied by
  // `scale`); false if absent (error if required) or invalid (error).
  bool number(const YAML::Node& map, const std::string& section, const char* key, double scale,
              Sign sign, Need need, double& out);
  bool number(const YAML::Node& map, const std::string& section, const char* key, double scale,
              Sign sign, std::optional<double>& out);
  // A sequence of three numbers, or (allow_scalar) one number for all axes.
  bool vector3(const YAML::Node& map, const std::string& section, const char* key, double scale,
               Sign sign, bool allow_scalar, Eigen::Vector3d& out);
  bool vector3(const YAML::Node& map, const std::string& section, const char* key, double scale,
               Sign sign, bool allow_scalar, std::optional<Eigen::Vector3d>& out);
  // A sequence of two numbers, or (allow_scalar) one number for both.
  bool vector2(const YAML::Node& map, const std::string& section, const char* key, double scale,
               Sign sign, bool allow_scalar, Eigen::Vector2d& out);
  bool text(const YAML::Node& map, const std::string& section, const char* key, Need need,
            std::string& out);
  bool boolean(const YAML::Node& map, const std::string& section, const char* key, bool& out);
  // A string that must be one of `options`.
  bool choice(const YAML::Node& map, const std::string& section, const char* key,
              const std::vector<std::string>& options, std::string& out);

  // 1-based line of a node (0 if unknown).
  static long lineOf(const YAML::Node& node);

 private:
  // The value of `key`, or nullopt if absent (an error if required) or failed already.
  std::optional<YAML::Node> present(const YAML::Node& map, const std::string& section,
                                    const char* key, Need need);
  bool scalarNumber(const YAML::Node& node, const std::string& name, double scale, Sign sign,
                    double& out);
  // `n` numbers (or one for all, allow_scalar) into out[0..n); out untouched unless all are valid.
  bool numbers(const YAML::Node& map, const std::string& section, const char* key, double scale,
               Sign sign, bool allow_scalar, std::size_t n, double* out);

  std::string path_;
  std::optional<Error> error_;
};

// "imu.rate_hz" / "rate_hz".
std::string qualified(const std::string& section, const char* key);

// Parses a YAML file; errors "path: cannot open the <what>" and
// "path:line: YAML syntax error: ...".
Result<YAML::Node> loadYamlFile(const std::string& path, const std::string& what);

}  // namespace tandem::config::detail
