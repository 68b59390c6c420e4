#include "tandem/smoother/cached_cost.h"

#include <algorithm>
#include <cstring>

namespace tandem::smoother {

CachedCost::CachedCost(const ceres::CostFunction* cost, bool enabled)
    : cost_(cost), enabled_(enabled) {
  set_num_residuals(cost->num_residuals());
  *mutable_parameter_block_sizes() = cost->parameter_block_sizes();
  for (const int size : parameter_block_sizes()) parameter_size_ += size;
}

bool CachedCost::matches(double const* const* parameters) const {
  const double* stored = parameters_.data();
  for (const int size : parameter_block_sizes()) {
    if (std::memcmp(stored, *parameters++, sizeof(double) * static_cast<std::size_t>(size)) != 0)
      return false;
    stored += size;
  }
  return true;
}

void CachedCost::store(double const* const* parameters, const double* residuals,
                       double const* const* jacobians) const {
  const int m = num_residuals();
  parameters_.resize(static_cast<std::size_t>(parameter_size_));
  residuals_.assign(residuals, residuals + m);
  jacobians_.resize(static_cast<std::size_t>(m) * static_cast<std::size_t>(parameter_size_));
  double* p = parameters_.data();
  double* J = jacobians_.data();
  const std::vector<int>& sizes = parameter_block_sizes();
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    p = std::copy(parameters[b], parameters[b] + sizes[b], p);
    J = std::copy(jacobians[b], jacobians[b] + m * sizes[b], J);
  }
  valid_ = true;
}

bool CachedCost::Evaluate(double const* const* parameters, double* residuals,
                          double** jacobians) const {
  const int m = num_residuals();
  const std::vector<int>& sizes = parameter_block_sizes();
  if (valid_ && matches(parameters)) {
    std::copy(residuals_.begin(), residuals_.end(), residuals);
    if (jacobians == nullptr) return true;
    const double* J = jacobians_.data();
    for (std::size_t b = 0; b < sizes.size(); ++b) {
      if (jacobians[b] != nullptr) std::copy(J, J + m * sizes[b], jacobians[b]);
      J += m * sizes[b];
    }
    return true;
  }
  if (!cost_->Evaluate(parameters, residuals, jacobians)) return false;
  if (!enabled_ || jacobians == nullptr) return true;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    if (jacobians[b] == nullptr) return true;  // a partial evaluation is not kept
  }
  store(parameters, residuals, jacobians);
  return true;
}

}  // namespace tandem::smoother
