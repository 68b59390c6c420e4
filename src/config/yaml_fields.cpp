#include "yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "tandem/io/text_writer.h"

namespace tandem::config::detail {

std::string qualified(const std::string& section, const char* key) {
  return section.empty() ? std::string(key) : section + "." + key;
}

namespace {

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "an undefined value";
  }
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

long YamlFields::lineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

void YamlFields::failAtLine(long line, const std::string& what) {
  if (!error_) error_ = fileError(path_, line, what);
}

void YamlFields::fail(const YAML::Node& at, const std::string& what) { failAtLine(lineOf(at), what); }

bool YamlFields::checkMap(const YAML::Node& node, const std::string& section,
                          const std::vector<std::string>& allowed) {
  if (!ok()) return false;
  const std::string name = section.empty() ? "the top level" : "'" + section + "'";
  if (!node.IsMap()) {
    fail(node, "expected " + name + " to be a map of keys, found " + describe(node));
    return false;
  }
  std::set<std::string> seen;
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("?");
    bool known = false;
    for (const std::string& candidate : allowed) known = known || candidate == key;
    if (!known) {
      fail(entry.first, "unknown key '" + key + "' in " + name + " (expected one of: " +
                            joined(allowed) + ")");
      return false;
    }
    if (!seen.insert(key).second) {
      fail(entry.first, "duplicate key '" + key + "' in " + name);
      return false;
    }
  }
  return true;
}

std::optional<YAML::Node> YamlFields::present(const YAML::Node& map, const std::string& section,
                                              const char* key, Need need) {
  if (!ok()) return std::nullopt;
  const YAML::Node& const_map = map;
  YAML::Node value = const_map[key];  // const access: never inserts
  if (value.IsDefined()) return value;
  if (need == Need::kRequired) {
    fail(map, "missing required key '" + std::string(key) + "' in " +
                  (section.empty() ? std::string("the top level") : "'" + section + "'"));
  }
  return std::nullopt;
}

bool YamlFields::scalarNumber(const YAML::Node& node, const std::string& name, double scale,
                              Sign sign, double& out) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    fail(node, name + ": expected a finite number, found " + describe(node));
    return false;
  }
  if ((sign == Sign::kNonNegative && value < 0.0) || (sign == Sign::kPositive && value <= 0.0)) {
    fail(node, name + ": expected a value " + (sign == Sign::kPositive ? "> 0" : ">= 0") +
                   ", found " + node.Scalar());
    return false;
  }
  out = value * scale;
  return true;
}

bool YamlFields::number(const YAML::Node& map, const std::string& section, const char* key,
                        double scale, Sign sign, Need need, double& out) {
  const std::optional<YAML::Node> value = present(map, section, key, need);
  if (!value) return false;
  return scalarNumber(*value, qualified(section, key), scale, sign, out);
}

bool YamlFields::number(const YAML::Node& map, const std::string& section, const char* key,
                        double scale, Sign sign, std::optional<double>& out) {
  double value = 0.0;
  if (!number(map, section, key, scale, sign, Need::kOptional, value)) return false;
  out = value;
  return true;
}

bool YamlFields::numbers(const YAML::Node& map, const std::string& section, const char* key,
                         double scale, Sign sign, bool allow_scalar, std::size_t n, double* out) {
  const std::optional<YAML::Node> found = present(map, section, key, Need::kOptional);
  if (!found) return false;
  const YAML::Node& value = *found;
  const std::string name = qualified(section, key);
  if (allow_scalar && value.IsScalar()) {
    double x = 0.0;
    if (!scalarNumber(value, name, scale, sign, x)) return false;
    std::fill(out, out + n, x);
    return true;
  }
  const std::string seq = "a sequence of " + std::to_string(n) + " numbers";
  const std::string expected = allow_scalar ? "a number or " + seq : seq;
  if (!value.IsSequence()) {
    fail(value, name + ": expected " + expected + ", found " + describe(value));
    return false;
  }
  if (value.size() != n) {
    fail(value, name + ": expected " + expected + ", found " + std::to_string(value.size()) +
                    " elements");
    return false;
  }
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!scalarNumber(value[k], name + "[" + std::to_string(k) + "]", scale, sign, v[k])) return false;
  }
  std::copy(v.begin(), v.end(), out);
  return true;
}

bool YamlFields::vector3(const YAML::Node& map, const std::string& section, const char* key,
                         double scale, Sign sign, bool allow_scalar, Eigen::Vector3d& out) {
  return numbers(map, section, key, scale, sign, allow_scalar, 3, out.data());
}

bool YamlFields::vector2(const YAML::Node& map, const std::string& section, const char* key,
                         double scale, Sign sign, bool allow_scalar, Eigen::Vector2d& out) {
  return numbers(map, section, key, scale, sign, allow_scalar, 2, out.data());
}

bool YamlFields::vector3(const YAML::Node& map, const std::string& section, const char* key,
                         double scale, Sign sign, bool allow_scalar,
                         std::optional<Eigen::Vector3d>& out) {
  Eigen::Vector3d v;
  if (!vector3(map, section, key, scale, sign, allow_scalar, v)) return false;
  out = v;
  return true;
}

bool YamlFields::text(const YAML::Node& map, const std::string& section, const char* key,
                      Need need, std::string& out) {
  const std::optional<YAML::Node> found = present(map, section, key, need);
  if (!found) return false;
  const YAML::Node& value = *found;
  if (!value.IsScalar() || value.Scalar().empty()) {
    fail(value, qualified(section, key) + ": expected a string, found " + describe(value));
    return false;
  }
  out = value.Scalar();
  return true;
}

bool YamlFields::boolean(const YAML::Node& map, const std::string& section, const char* key,
                         bool& out) {
  const std::optional<YAML::Node> found = present(map, section, key, Need::kOptional);
  if (!found) return false;
  const YAML::Node& value = *found;
  bool flag = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, flag)) {
    fail(value, qualified(section, key) + ": expected true or false, found " + describe(value));
    return false;
  }
  out = flag;
  return true;
}

bool YamlFields::choice(const YAML::Node& map, const std::string& section, const char* key,
                        const std::vector<std::string>& options, std::string& out) {
  std::string value;
  if (!text(map, section, key, Need::kOptional, value)) return false;
  for (const std::string& option : options) {
    if (option == value) {
      out = value;
      return true;
    }
  }
  const YAML::Node& const_map = map;
  fail(const_map[key], qualified(section, key) + ": expected one of " + joined(options) +
                           ", found '" + value + "'");
  return false;
}

Result<YAML::Node> loadYamlFile(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return fileError(path, 0, "cannot open the " + what);
  } catch (const YAML::Exception& e) {
    return fileError(path, e.mark.is_null() ? 0 : e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
}

}  // namespace tandem::config::detail
