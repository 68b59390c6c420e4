// The `smoother:` section of a Tandem run config (keys: tandem/io/smoother_config.h).
#include <cmath>

#include "config_sections.h"

namespace tandem::io::detail {
namespace {

// A whole number >= minimum from a YAML number (yaml_fields reads doubles).
bool wholeNumber(YamlFields& f, const YAML::Node& section, const char* key, double minimum,
                 int& out) {
  double value = out;
  if (!f.number(section, "smoother", key, 1.0, Sign::kAny, Need::kOptional, value))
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

void parseSmootherSection(const YAML::Node& sm, YamlFields& f, SmootherConfig& out) {
  const std::string s = "smoother";
  f.checkMap(sm, s,
             {"window_s", "window_max_iterations", "window_function_tolerance", "window_solve_every",
              "window_model_stop",
              "outage_node_spacing_s", "robust_loss", "loss_scale", "chi2_probability",
              "outlier_action", "max_iterations", "function_tolerance", "covariance", "initializer",
              "float_std_factor", "single_std_factor", "lever_rate_window_s", "num_threads"});
  f.number(sm, s, "window_s", 1.0, Sign::kPositive, Need::kOptional, out.window_s);
  wholeNumber(f, sm, "window_max_iterations", 1.0, out.window_max_iterations);
  f.number(sm, s, "window_function_tolerance", 1.0, Sign::kPositive, Need::kOptional,
           out.window_function_tolerance);
  wholeNumber(f, sm, "window_solve_every", 1.0, out.window_solve_every);
  f.boolean(sm, s, "window_model_stop", out.window_model_stop);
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
  if (f.ok() && out.chi2_probability >= 1.0) {
    f.fail(sm["chi2_probability"],
           "smoother.chi2_probability must be below 1 (0 disables the test)");
  }
}

void emitSmootherSection(YAML::Emitter& out, const SmootherConfig& c) {
  const SmootherConfig d;
  SectionEmitter e(out, "smoother");
  e.number("window_s", c.window_s, d.window_s);
  e.number("window_max_iterations", c.window_max_iterations, d.window_max_iterations);
  e.number("window_function_tolerance", c.window_function_tolerance, d.window_function_tolerance);
  e.number("window_solve_every", c.window_solve_every, d.window_solve_every);
  e.boolean("window_model_stop", c.window_model_stop, d.window_model_stop);
  e.number("outage_node_spacing_s", c.outage_node_spacing_s, d.outage_node_spacing_s);
  e.text("robust_loss", c.robust_loss, d.robust_loss);
  e.number("loss_scale", c.loss_scale, d.loss_scale);
  e.number("chi2_probability", c.chi2_probability, d.chi2_probability);
  e.text("outlier_action", c.outlier_action, d.outlier_action);
  e.number("max_iterations", c.max_iterations, d.max_iterations);
  e.number("function_tolerance", c.function_tolerance, d.function_tolerance);
  e.text("covariance", c.covariance, d.covariance);
  e.text("initializer", c.initializer, d.initializer);
  e.number("float_std_factor", c.float_std_factor, d.float_std_factor);
  e.number("single_std_factor", c.single_std_factor, d.single_std_factor);
  e.number("lever_rate_window_s", c.lever_rate_window_s, d.lever_rate_window_s);
  e.number("num_threads", c.num_threads, d.num_threads);
}

}  // namespace tandem::io::detail
