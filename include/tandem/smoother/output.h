#pragma once
// IMU-rate output from optimized nodes: the shared mechanization (ins::Strapdown)
// is re-run from each node, on the raw increments compensated with that node's
// sensor estimate (the filter's imu::compensate), through the interval's pieces;
// at the next node the optimized state takes over (correctState keeps the
// coning/sculling history). Rows are written at the filter's output epochs.
// Covariance between nodes: linear interpolation of the two nodes' marginal
// covariances (batch) or the earlier node's (window), an approximation stated
// in docs/smoother.md; at the nodes it is the smoother's own marginal.
#include <functional>

#include "tandem/ins/error_state.h"
#include "tandem/ins/strapdown.h"
#include "tandem/smoother/node_schedule.h"

namespace tandem::smoother {

struct NodeEstimate {
  Timestamp t;
  ins::FullState state;
  ins::StateMatrix P = ins::StateMatrix::Zero();
  bool has_covariance = false;
};

using OutputSink = std::function<void(const ins::FullState&, const ins::StateMatrix&)>;

// Runs `mech` from `from` over `interval`; calls at_output(state) at every
// output epoch before the interval's end (the end belongs to the next node) —
// or at all of them when `include_end` (the tail after the last node).
// Returns the state at the end of the interval.
NavState propagateInterval(ins::Strapdown& mech, const ins::FullState& from,
                           const IntervalData& interval, bool include_end,
                           const std::function<void(const NavState&)>& at_output);

// The rows of one node: its own (when `node_row`) and those propagated up to the
// next node; P interpolated towards `next` when given.
void emitNodeRows(ins::Strapdown& mech, const NodeEstimate& node, const NodeEstimate* next,
                  const IntervalData& interval, bool node_row, bool is_tail,
                  const OutputSink& sink);

}  // namespace tandem::smoother
