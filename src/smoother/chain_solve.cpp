// ChainGraph::solve: the Ceres solve of the chain and its health guards (chain_graph.h).
#include "tandem/smoother/chain_graph.h"

#include <cmath>
#include <optional>
#include <string>

namespace tandem::smoother {

namespace {

// Stops a solve after a successful step whose cost decrease the quadratic model predicted to
// within `tolerance` x cost, instead of computing (and factorizing for) one more step that Ceres
// would discard when its decrease is below function_tolerance. A heuristic: the model's error
// along the step is O(s^3) and the next step's gain O(s^4) only where Gauss-Newton converges
// quadratically; in slow directions (weakly observed states, robust losses) it converges
// linearly and the next step can gain more (docs/smoother.md, speed). Not after a rejected step
// (a step shortened by the trust region agrees with its model too), nor after a step that removed
// more cost than is left (the first epoch after an outage: its Jacobians were taken far away).
class ModelAgreementStop final : public ceres::IterationCallback {
 public:
  explicit ModelAgreementStop(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0) return ceres::SOLVER_CONTINUE;
    if (!s.step_is_successful) rejected_ = true;
    if (rejected_ || !s.step_is_successful || s.relative_decrease <= 0.0) return ceres::SOLVER_CONTINUE;
    if (s.cost_change > s.cost) return ceres::SOLVER_CONTINUE;
    const double model_decrease = s.cost_change / s.relative_decrease;
    return std::abs(s.cost_change - model_decrease) < tolerance_ * s.cost
               ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
               : ceres::SOLVER_CONTINUE;
  }

 private:
  double tolerance_;
  bool rejected_ = false;
};

// ChainGraph::solve's Newton decrement test. Ceres ends a solve when a step's cost decrease falls
// below function_tolerance x cost, but it learns that only by computing the step (J^T J and a
// factorization) and evaluating it, and then discards it: in a window solve from the prediction
// that is one of the two factorizations of most solves. After every successful step this
// linearizes the chain at the new values (the linearization the window needs after the solve
// anyway) and stops when the Gauss-Newton step from there predicts less than that decrease:
// (1/2) b^T H^-1 b < function_tolerance x cost (Boyd & Vandenberghe, Convex Optimization, 9.5.1:
// the Newton decrement as the stopping test). Where the model holds (the steps agree with it) the
// two tests stop at the same values; the state needs update_state_every_iteration.
class NewtonDecrementStop final : public ceres::IterationCallback {
 public:
  NewtonDecrementStop(const ChainGraph& graph, double tolerance, ChainGraph::NewtonCheck& check)
      : graph_(graph), tolerance_(tolerance), check_(check) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0 || !s.step_is_successful) return ceres::SOLVER_CONTINUE;  // values unchanged
    check_.info = graph_.linearize();
    check_.sweep = forwardSweep(check_.info);
    check_.valid = true;
    check_.stopped = 0.5 * check_.sweep.decrement < tolerance_ * s.cost;
    return check_.stopped ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const ChainGraph& graph_;
  double tolerance_;
  ChainGraph::NewtonCheck& check_;
};

}  // namespace

ceres::Solver::Summary ChainGraph::solve(int max_iterations, double function_tolerance,
                                         double model_tolerance, NewtonCheck* newton) {
  ceres::Solver::Options o;
  ModelAgreementStop stop(model_tolerance);
  if (model_tolerance > 0.0) o.callbacks.push_back(&stop);
  std::optional<NewtonDecrementStop> newton_stop;
  if (newton != nullptr) {
    newton->valid = false;
    newton->stopped = false;
    o.callbacks.push_back(&newton_stop.emplace(*this, function_tolerance, *newton));
    o.update_state_every_iteration = true;  // the callback linearizes the nodes' values
  }
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = function_tolerance;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-10;
  o.num_threads = options_.num_threads;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.initial_trust_region_radius = options_.initial_trust_region_radius;
  // The window's chains (10-120 nodes): Eigen's simplicial LDL^T is cheaper than CHOLMOD's
  // simplicial factorization and its per-solve analysis (callgrind runWindow: -2.4 % on the 1 Hz
  // drive, -2.6 % on drive_0708; docs/smoother.md, speed).
  if (sparse_library_ == ceres::EIGEN_SPARSE && ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE))
    o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  ceres::Solver::Summary summary;
  // Health guard: Ceres CHECK-fails (aborts) on non-finite parameters, so they never reach it.
  if (const std::string bad = nonFiniteNode(); !bad.empty()) {
    summary.termination_type = ceres::FAILURE;
    summary.message = bad + " before the solve";
    return summary;
  }
  // A non-finite residual or Jacobian at the initial values is Ceres' own FAILURE before any
  // iteration (residual_block.cc checks every evaluation; tests CeresInitialEvaluation.*): no extra
  // evaluation of the whole problem before the solve. Finite residuals whose cost overflows
  // Ceres reports as usable with an infinite cost: made a FAILURE here.
  ceres::Solve(o, problem_.get(), &summary);
  // The callback linearized at every successful step, so at the values the solve ends on (steps
  // rejected after it leave them); a failed solve leaves nothing to reuse.
  if (newton != nullptr && !summary.IsSolutionUsable()) newton->valid = false;
  if (summary.termination_type == ceres::FAILURE && summary.iterations.empty()) {
    // ("Residual and Jacobian evaluation failed." for a non-finite residual or Jacobian)
    summary.message = "the solve failed at the initial values (Ceres: " + summary.message + ")";
    return summary;
  }
  if (summary.IsSolutionUsable() && !(std::isfinite(summary.initial_cost) && std::isfinite(summary.final_cost))) {
    summary.termination_type = ceres::FAILURE;
    if (newton != nullptr) newton->valid = false;
    summary.message = "the cost is not finite (initial " + std::to_string(summary.initial_cost) + ", final " +
                      std::to_string(summary.final_cost) + ")";
    return summary;
  }
  if (const std::string bad = nonFiniteNode(); !bad.empty()) {
    summary.termination_type = ceres::FAILURE;
    summary.message = bad + " after the solve";
    if (newton != nullptr) newton->valid = false;
  }
  return summary;
}

std::string ChainGraph::nonFiniteNode() const {
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const ChainNode& n = nodes_[k];
    const auto finite = [](const auto& a) {
      for (const double v : a) {
        if (!std::isfinite(v)) return false;
      }
      return true;
    };
    if (!finite(n.nav) || !finite(n.sensors)) {
      return "node " + std::to_string(k) + " (t = " + std::to_string(n.t.seconds()) + " s) is not finite";
    }
  }
  return "";
}

}  // namespace tandem::smoother
