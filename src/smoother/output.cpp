#include "tandem/smoother/output.h"

#include "tandem/imu/sensor_errors.h"

namespace tandem::smoother {

NavState propagateInterval(ins::Strapdown& mech, const ins::FullState& from,
                           const IntervalData& interval, bool include_end,
                           const std::function<void(const NavState&)>& at_output) {
  mech.correctState(from.nav);
  const std::size_t n = interval.pieces.size();
  for (std::size_t k = 0; k < n; ++k) {
    mech.update(imu::compensate(interval.pieces[k], from.sensors));
    if (interval.output_at_end[k] && (include_end || k + 1 < n) && at_output)
      at_output(mech.state());
  }
  return mech.state();
}

void emitNodeRows(ins::Strapdown& mech, const NodeEstimate& node, const NodeEstimate* next,
                  const IntervalData& interval, bool node_row, bool is_tail,
                  const OutputSink& sink) {
  if (node_row) sink(node.state, node.P);
  ins::FullState row;
  row.sensors = node.state.sensors;
  ins::StateMatrix P = node.P;
  const double span = next != nullptr ? secondsBetween(node.t, next->t) : 0.0;
  propagateInterval(mech, node.state, interval, is_tail, [&](const NavState& s) {
    row.nav = s;
    if (next != nullptr && span > 0.0) {
      const double a = secondsBetween(node.t, s.t) / span;
      P = (1.0 - a) * node.P + a * next->P;
    }
    sink(row, P);
  });
}

}  // namespace tandem::smoother
