#pragma once
// Internal to the io module: the YAML emitter and helpers shared by the `tandem calib` report writers
// (calib_io.cpp: rate table, multi-position; calib_io_allan.cpp: Allan).
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/units.h"
#include "tandem/config/calib_io.h"
#include "tandem/io/text_writer.h"

namespace tandem::config::calib_yaml {

namespace u = tandem::units;
inline constexpr const char* kAxes[] = {"x", "y", "z"};
inline constexpr double kRadPerSecPerSqrtSecPerDegHourSqrtHour =
    u::kDegPerHourToRadPerSec / u::kSqrtSecondsPerHour;
inline constexpr double kMrad = 1e-3;
inline constexpr double kMilliG = u::kMilliGToMPerSec2;

inline std::string significant(double value, int digits) {
  char text[40];
  const auto r =
      std::to_chars(text, text + sizeof(text), value, std::chars_format::general, digits);
  return std::string(text, r.ptr);
}

// A YAML emitter that refuses non-finite numbers (the first one is reported).
class Yaml {
 public:
  YAML::Emitter out;
  std::string bad_key;

  void num(const std::string& key, double value_si, double si_per_unit, int digits = 6) {
    const double v = value_si / si_per_unit;
    if (!std::isfinite(v) && bad_key.empty()) bad_key = key;
    out << YAML::Key << key << YAML::Value << significant(std::isfinite(v) ? v : 0.0, digits);
  }
  void vec(const std::string& key, const Eigen::Vector3d& value_si, double si_per_unit,
           int digits = 6) {
    out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < 3; ++k) {
      const double v = value_si[k] / si_per_unit;
      if (!std::isfinite(v) && bad_key.empty()) bad_key = key;
      out << significant(std::isfinite(v) ? v : 0.0, digits);
    }
    out << YAML::EndSeq;
  }
  template <typename T>
  void put(const std::string& key, const T& value) {
    out << YAML::Key << key << YAML::Value << value;
  }
  void notes(const std::vector<std::string>& notes) {
    out << YAML::Key << "notes" << YAML::Value << YAML::BeginSeq;
    for (const std::string& n : notes) out << n;
    out << YAML::EndSeq;
  }
};

// One matrix row inside a sequence (no key).
inline void rowInSeq(Yaml& y, const Eigen::Vector3d& v, double si_per_unit) {
  y.out << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < 3; ++k) {
    const double x = v[k] / si_per_unit;
    if (!std::isfinite(x) && y.bad_key.empty()) y.bad_key = "matrix";
    y.out << significant(std::isfinite(x) ? x : 0.0, 6);
  }
  y.out << YAML::EndSeq;
}

inline void matrix(Yaml& y, const std::string& key, const Eigen::Matrix3d& m, double si_per_unit) {
  y.out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) rowInSeq(y, m.row(r).transpose(), si_per_unit);
  y.out << YAML::EndSeq;
}

inline void source(Yaml& y, const CalibSource& s) {
  y.out << YAML::Key << "source" << YAML::Value << YAML::BeginMap;
  y.put("file", s.file);
  y.put("format", s.format);
  y.num("rate_hz", s.rate_hz, 1.0);
  if (s.lat) {
    y.num("lat_deg", *s.lat, u::kDegToRad, 10);
    y.num("h_m", s.h, 1.0);
  }
  y.out << YAML::EndMap;
}

inline Status finish(const Yaml& y, const std::string& path, std::optional<io::detail::AtomicTextFile>& file) {
  if (!y.bad_key.empty()) {
    return fileError(path, 0, "internal: non-finite value for " + y.bad_key + " (not written)");
  }
  if (!y.out.good()) return fileError(path, 0, "internal: YAML emitter: " + y.out.GetLastError());
  auto opened = io::detail::AtomicTextFile::open(path);
  if (!opened) return opened.error();
  file.emplace(std::move(opened.value()));
  file->append(y.out.c_str());
  file->endLine();
  return Ok{};
}

inline const char* statusName(calib::FitStatus s) {
  return s == calib::FitStatus::kFit ? "fit" : "upper_bound";
}

}  // namespace tandem::config::calib_yaml
