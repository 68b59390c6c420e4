#pragma once
// A cost function that remembers its last evaluation with all Jacobians and
// answers a later evaluation at the same parameter values (bit for bit) from
// it, so that each factor is evaluated once per linearization point.
//
// Why: a window solve evaluates every factor with Jacobians at the start
// (Ceres' iteration 0) and the chain linearization after it evaluates them
// again; but between two solves only the new node's factors and the new
// marginalization prior change, and the solve ends at the point of Ceres' last
// Jacobian evaluation (its minimum-cost point, trust_region_minimizer.cc). The
// answers are the wrapped factor's own numbers, so results are unchanged.
//
// The wrapped cost is not owned and must outlive the wrapper. A factor whose
// model changes at fixed parameters (re-integration, new increments) must be
// invalidate()d. One wrapper per residual block: Ceres evaluates a block on
// one thread at a time, so the cache needs no lock.
#include <ceres/cost_function.h>

#include <vector>

namespace tandem::smoother {

class CachedCost final : public ceres::CostFunction {
 public:
  // `enabled` false: a plain forwarder (no memory kept; the batch's choice).
  CachedCost(const ceres::CostFunction* cost, bool enabled);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  // Forgets the stored evaluation (the wrapped factor changed).
  void invalidate() const { valid_ = false; }

 private:
  bool matches(double const* const* parameters) const;
  void store(double const* const* parameters, const double* residuals,
             double const* const* jacobians) const;

  const ceres::CostFunction* cost_;
  bool enabled_;
  int parameter_size_ = 0;  // sum of the block sizes
  mutable bool valid_ = false;
  mutable std::vector<double> parameters_;  // the blocks, concatenated
  mutable std::vector<double> residuals_;
  mutable std::vector<double> jacobians_;  // block after block, each row-major (residuals x size)
};

}  // namespace tandem::smoother
