#include "tandem/io/smoother_config.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "yaml_fields.h"

namespace tandem::io {
namespace {

// A whole number >= minimum from a YAML number (yaml_fields reads doubles).
bool wholeNumber(detail::YamlFields& f, const YAML::Node& section, const char* key, double minimum,
                 int& out) {
  double value = out;
  if (!f.number(section, "smoother", key, 1.0, detail::Sign::kAny, detail::Need::kOptional, value))
    return f.ok();
  if (!(std::fabs(value) <= 1e9) || value != std::floor(value) || value < minimum) {  // before the int cast
    f.fail(section[key], std::string("smoother.") + key + " must be a whole number >= " +
                             std::to_string(static_cast<int>(minimum)) + " (at most 1e9)");
    return false;
  }
  out = static_cast<int>(value);
  return true;
}

}  // namespace

Result<SmootherConfig> loadSmootherConfig(const RunConfig& config) {
  SmootherConfig out;
  if (config.reserved_sections.count("smoother") == 0) return out;
  const Result<YAML::Node> loaded = detail::loadYamlFile(config.source_path, "config file");
  if (!loaded) return loaded.error();
  const YAML::Node& root = loaded.value();
  const YAML::Node sm = root["smoother"];
  detail::YamlFields f(config.source_path);
  const std::string s = "smoother";
  using detail::Need;
  using detail::Sign;
  f.checkMap(sm, s,
             {"window_s", "window_max_iterations", "window_function_tolerance",
              "outage_node_spacing_s", "robust_loss", "loss_scale", "chi2_probability",
              "outlier_action", "max_iterations", "function_tolerance", "covariance", "initializer",
              "float_std_factor", "single_std_factor", "lever_rate_window_s", "num_threads"});
  f.number(sm, s, "window_s", 1.0, Sign::kPositive, Need::kOptional, out.window_s);
  wholeNumber(f, sm, "window_max_iterations", 1.0, out.window_max_iterations);
  f.number(sm, s, "window_function_tolerance", 1.0, Sign::kPositive, Need::kOptional,
           out.window_function_tolerance);
  f.number(sm, s, "outage_node_spacing_s", 1.0, Sign::kPositive, Need::kOptional,
           out.outage_node_spacing_s);
  f.choice(sm, s, "robust_loss", {"huber", "cauchy", "none"}, out.robust_loss);
  f.number(sm, s, "loss_scale", 1.0, Sign::kPositive, Need::kOptional, out.loss_scale);
  f.number(sm, s, "chi2_probability", 1.0, Sign::kNonNegative, Need::kOptional,
           out.chi2_probability);
  f.choice(sm, s, "outlier_action", {"drop", "reweight"}, out.outlier_action);
  wholeNumber(f, sm, "max_iterations", 1.0, out.max_iterations);
  f.number(sm, s, "function_tolerance", 1.0, Sign::kPositive, Need::kOptional,
           out.function_tolerance);
  f.choice(sm, s, "covariance", {"chain", "ceres", "none"}, out.covariance);
  f.choice(sm, s, "initializer", {"filter", "dead_reckoning"}, out.initializer);
  f.number(sm, s, "float_std_factor", 1.0, Sign::kPositive, Need::kOptional, out.float_std_factor);
  f.number(sm, s, "single_std_factor", 1.0, Sign::kPositive, Need::kOptional,
           out.single_std_factor);
  f.number(sm, s, "lever_rate_window_s", 1.0, Sign::kNonNegative, Need::kOptional,
           out.lever_rate_window_s);
  wholeNumber(f, sm, "num_threads", 1.0, out.num_threads);
  if (!f.ok()) return f.error();
  if (out.chi2_probability >= 1.0) {
    f.fail(sm["chi2_probability"],
           "smoother.chi2_probability must be below 1 (0 disables the test)");
    return f.error();
  }
  return out;
}

}  // namespace tandem::io
