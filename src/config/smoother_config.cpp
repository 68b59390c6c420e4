// The `smoother:` section of a Tandem run config (keys: tandem/config/smoother_config.h), one key
// table for the parser and the writer.
#include "section_keys.h"

namespace tandem::config::detail {
namespace {

using S = SmootherConfig;

const std::vector<SectionKey<S>>& smootherKeys() {
  static const std::vector<SectionKey<S>> keys = {
      numberKey<S>("window_s", &S::window_s, Sign::kPositive),
      wholeKey<S>("window_max_iterations", &S::window_max_iterations, 1.0),
      numberKey<S>("window_function_tolerance", &S::window_function_tolerance, Sign::kPositive),
      wholeKey<S>("window_solve_every", &S::window_solve_every, 1.0),
      flagKey<S>("window_model_stop", &S::window_model_stop),
      flagKey<S>("window_newton_stop", &S::window_newton_stop),
      numberKey<S>("outage_node_spacing_s", &S::outage_node_spacing_s, Sign::kPositive),
      choiceKey<S>("robust_loss", &S::robust_loss, {"huber", "cauchy", "none"}),
      numberKey<S>("loss_scale", &S::loss_scale, Sign::kPositive),
      numberKey<S>("chi2_probability", &S::chi2_probability, Sign::kNonNegative),
      choiceKey<S>("outlier_action", &S::outlier_action, {"drop", "reweight"}),
      wholeKey<S>("max_iterations", &S::max_iterations, 1.0),
      numberKey<S>("function_tolerance", &S::function_tolerance, Sign::kPositive),
      choiceKey<S>("covariance", &S::covariance, {"chain", "ceres", "none"}),
      choiceKey<S>("initializer", &S::initializer, {"filter", "dead_reckoning"}),
      wholeKey<S>("num_threads", &S::num_threads, 1.0),
  };
  return keys;
}

}  // namespace

void parseSmootherSection(const YAML::Node& sm, YamlFields& f, SmootherConfig& out) {
  // Keys of the shared measurement model that had a smoother twin: one value for every estimator.
  if (sm.IsMap()) {
    for (const char* moved : {"float_std_factor", "single_std_factor", "lever_rate_window_s"}) {
      if (sm[moved]) {
        f.fail(sm[moved], std::string("smoother.") + moved +
                              " is the measurement model every estimator shares: set ekf." + moved + " instead");
        return;
      }
    }
  }
  parseKeys(smootherKeys(), sm, "smoother", f, out);
  if (f.ok() && out.chi2_probability >= 1.0) {
    f.fail(sm["chi2_probability"], "smoother.chi2_probability must be below 1 (0 disables the test)");
  }
}

void emitSmootherSection(YAML::Emitter& out, const SmootherConfig& c) {
  emitKeys(smootherKeys(), out, "smoother", c);
}

}  // namespace tandem::config::detail
