#pragma once
// Internal to the config module: a config section as one table of keys, walked by its parser
// (checkMap's allowed list, each key's unit, sign and range) and by its writer (the keys that
// differ from the defaults, in the key's unit), so a key is listed once.
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "config_sections.h"

namespace tandem::config::detail {

template <typename Config>
struct SectionKey {
  using Member = std::variant<double Config::*, int Config::*, bool Config::*, Eigen::Vector2d Config::*,
                              Eigen::Vector3d Config::*, std::string Config::*>;
  SectionKey(const char* key, Member m) : name(key), member(m) {}
  const char* name;
  Member member;
  double si_per_unit = 1.0;          // numbers and vectors: SI per unit of the key
  Sign sign = Sign::kAny;            // numbers and vectors
  bool allow_scalar = false;         // vectors: one number for every axis
  std::vector<std::string> choices;  // strings: the allowed values
  double min = 0.0, max = 1e9;       // whole numbers: the range
};

// The table's rows.
template <typename C>
SectionKey<C> numberKey(const char* name, double C::*m, Sign sign, double si_per_unit = 1.0) {
  SectionKey<C> k(name, m);
  k.sign = sign;
  k.si_per_unit = si_per_unit;
  return k;
}
template <typename C>
SectionKey<C> wholeKey(const char* name, int C::*m, double min, double max = 1e9) {
  SectionKey<C> k(name, m);
  k.min = min;
  k.max = max;
  return k;
}
template <typename C>
SectionKey<C> flagKey(const char* name, bool C::*m) {
  return SectionKey<C>(name, m);
}
template <typename C, typename Vector>
SectionKey<C> vectorKey(const char* name, Vector C::*m, Sign sign, bool allow_scalar, double si_per_unit = 1.0) {
  SectionKey<C> k(name, m);
  k.sign = sign;
  k.allow_scalar = allow_scalar;
  k.si_per_unit = si_per_unit;
  return k;
}
template <typename C>
SectionKey<C> choiceKey(const char* name, std::string C::*m, std::vector<std::string> choices) {
  SectionKey<C> k(name, m);
  k.choices = std::move(choices);
  return k;
}

template <typename Config>
void parseKeys(const std::vector<SectionKey<Config>>& keys, const YAML::Node& node, const std::string& section,
               YamlFields& f, Config& out) {
  std::vector<std::string> names;
  for (const SectionKey<Config>& k : keys) names.emplace_back(k.name);
  if (!f.checkMap(node, section, names)) return;
  for (const SectionKey<Config>& k : keys) {
    if (!f.ok()) return;
    if (const auto* p = std::get_if<double Config::*>(&k.member)) {
      f.number(node, section, k.name, k.si_per_unit, k.sign, Need::kOptional, out.**p);
    } else if (const auto* p = std::get_if<int Config::*>(&k.member)) {
      double value = out.**p;
      if (!f.number(node, section, k.name, 1.0, Sign::kAny, Need::kOptional, value)) continue;
      // Bounded before the int cast.
      if (!(value >= k.min && value <= k.max) || value != std::floor(value)) {
        char range[64];
        std::snprintf(range, sizeof range, "[%.0f, %.0f]", k.min, k.max);
        f.fail(node[k.name], section + "." + k.name + " must be a whole number in " + range);
        return;
      }
      out.**p = static_cast<int>(value);
    } else if (const auto* p = std::get_if<bool Config::*>(&k.member)) {
      f.boolean(node, section, k.name, out.**p);
    } else if (const auto* p = std::get_if<Eigen::Vector2d Config::*>(&k.member)) {
      f.vector2(node, section, k.name, k.si_per_unit, k.sign, k.allow_scalar, out.**p);
    } else if (const auto* p = std::get_if<Eigen::Vector3d Config::*>(&k.member)) {
      f.vector3(node, section, k.name, k.si_per_unit, k.sign, k.allow_scalar, out.**p);
    } else if (const auto* p = std::get_if<std::string Config::*>(&k.member)) {
      if (k.choices.empty()) {
        f.text(node, section, k.name, Need::kOptional, out.**p);
      } else {
        f.choice(node, section, k.name, k.choices, out.**p);
      }
    }
  }
}

template <typename Config>
void emitKeys(const std::vector<SectionKey<Config>>& keys, YAML::Emitter& out, const std::string& section,
              const Config& c) {
  const Config d;
  SectionEmitter e(out, section);
  for (const SectionKey<Config>& k : keys) {
    if (const auto* p = std::get_if<double Config::*>(&k.member)) {
      e.number(k.name, c.**p, d.**p, k.si_per_unit);
    } else if (const auto* p = std::get_if<int Config::*>(&k.member)) {
      e.number(k.name, c.**p, d.**p);
    } else if (const auto* p = std::get_if<bool Config::*>(&k.member)) {
      e.boolean(k.name, c.**p, d.**p);
    } else if (const auto* p = std::get_if<Eigen::Vector2d Config::*>(&k.member)) {
      e.vector2(k.name, c.**p, d.**p);
    } else if (const auto* p = std::get_if<Eigen::Vector3d Config::*>(&k.member)) {
      e.vector3(k.name, c.**p, d.**p, k.si_per_unit);
    } else if (const auto* p = std::get_if<std::string Config::*>(&k.member)) {
      e.text(k.name, c.**p, d.**p);
    }
  }
}

}  // namespace tandem::config::detail
