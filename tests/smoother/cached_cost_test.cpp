// CachedCost answers a repeated evaluation at bit-identical parameters from its last
// evaluation with all Jacobians, and only then.
#include "tandem/smoother/cached_cost.h"

#include <gtest/gtest.h>

#include <ceres/sized_cost_function.h>

namespace tandem::smoother {
namespace {

// r = [x0 * y0, x1 + y0], counting its evaluations.
class CountingCost final : public ceres::SizedCostFunction<2, 2, 1> {
 public:
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    ++calls;
    r[0] = p[0][0] * p[1][0];
    r[1] = p[0][1] + p[1][0];
    if (J != nullptr && J[0] != nullptr) {
      J[0][0] = p[1][0], J[0][1] = 0.0, J[0][2] = 0.0, J[0][3] = 1.0;
    }
    if (J != nullptr && J[1] != nullptr) J[1][0] = p[0][0], J[1][1] = 1.0;
    return true;
  }
  mutable int calls = 0;
};

struct Evaluation {
  double r[2] = {};
  double J0[4] = {};
  double J1[2] = {};
};

Evaluation evaluate(const ceres::CostFunction& cost, const double* x, const double* y,
                    bool jacobians = true) {
  Evaluation e;
  const double* p[2] = {x, y};
  double* J[2] = {e.J0, e.J1};
  EXPECT_TRUE(cost.Evaluate(p, e.r, jacobians ? J : nullptr));
  return e;
}

void expectEqual(const Evaluation& a, const Evaluation& b, bool jacobians = true) {
  for (int k = 0; k < 2; ++k) EXPECT_EQ(a.r[k], b.r[k]);
  if (!jacobians) return;
  for (int k = 0; k < 4; ++k) EXPECT_EQ(a.J0[k], b.J0[k]);
  for (int k = 0; k < 2; ++k) EXPECT_EQ(a.J1[k], b.J1[k]);
}

TEST(CachedCost, RepeatsFromTheLastFullEvaluationAtTheSameParameters) {
  CountingCost inner;
  const CachedCost cached(&inner, true);
  EXPECT_EQ(cached.num_residuals(), 2);
  EXPECT_EQ(cached.parameter_block_sizes(), inner.parameter_block_sizes());
  double x[2] = {1.5, -2.0}, y[1] = {3.0};
  const Evaluation first = evaluate(cached, x, y);
  EXPECT_EQ(inner.calls, 1);
  expectEqual(evaluate(cached, x, y), first);          // from the cache
  expectEqual(evaluate(cached, x, y, false), first, false);  // residuals only, from the cache
  EXPECT_EQ(inner.calls, 1);
  y[0] = 3.0 + 1e-15;  // any change of a parameter bit: evaluated again
  expectEqual(evaluate(cached, x, y), evaluate(inner, x, y));
  EXPECT_EQ(inner.calls, 3);
  cached.invalidate();  // the factor changed: evaluated again
  evaluate(cached, x, y);
  EXPECT_EQ(inner.calls, 4);
}

TEST(CachedCost, KeepsNoPartialEvaluationAndForwardsWhenDisabled) {
  CountingCost inner;
  const CachedCost cached(&inner, true);
  double x[2] = {1.0, 2.0}, y[1] = {-1.0};
  Evaluation e;
  const double* p[2] = {x, y};
  double* partial[2] = {e.J0, nullptr};  // a constant block
  EXPECT_TRUE(cached.Evaluate(p, e.r, partial));
  evaluate(cached, x, y, false);
  EXPECT_EQ(inner.calls, 2);
  CountingCost inner2;
  const CachedCost plain(&inner2, false);
  evaluate(plain, x, y);
  evaluate(plain, x, y);
  EXPECT_EQ(inner2.calls, 2);
}

}  // namespace
}  // namespace tandem::smoother
