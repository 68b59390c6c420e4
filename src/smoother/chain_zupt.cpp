// The filter's zero-velocity / zero-rate epochs in the chain: the same detector
// and clock as ekf::runFilter (ins::StaticDetector, ins::StaticUpdateClock), the
// same 6-dim measurement and R (factors::ZeroMotionFactor, the filter's ekf::staticMeasurement whitened).
#include <cmath>

#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"
#include "tandem/preint/sensor_model.h"
#include "tandem/smoother/chain_graph.h"

namespace tandem::smoother {

// The filter's detector sees every propagation step compensated with its current sensor estimate: here
// every piece, compensated with the previous node's (the linearization point of the interval). At each
// IMU log epoch at which the clock is due, the pair goes at the instant (node i's blocks) or, at the
// interval's end, at the new node; the raw rate of the factor is the window mean of the raw pieces,
// compensated in the factor with the node's sensors.
void ChainGraph::addZuptFactors(ChainNode& prev, ChainNode& n, const IntervalData* interval) {
  const Eigen::Map<const preint::SensorVector> s_prev(prev.sensors.data());
  const NavState nav_prev = factors::navFromBlock(prev.nav.data());
  const Eigen::Vector3d g_n = geodesy::normalGravityNed(nav_prev.p_llh.x(), nav_prev.p_llh.z());
  preint::Preintegration partial(prev.t, s_prev, options_.noise,
                                 interval->has_previous ? &interval->previous : nullptr);
  const std::size_t count = interval->pieces.size();
  for (std::size_t k = 0; k < count; ++k) {
    const imu::ImuSample& piece = interval->pieces[k];
    partial.integrate(piece);
    zupt_detector_.add(preint::compensate(piece, s_prev));
    zupt_raw_.add(piece);
    if (!interval->output_at_end[k] || !zupt_clock_->due(piece.t, zupt_detector_.isStatic())) continue;
    const bool at_node = k + 1 == count;
    factors::ZeroMotion m;
    m.w_raw_b = zupt_raw_.meanRate();
    m.zupt_std = options_.zupt_std;
    m.zaru_std = ins::zeroRateStd(options_.zaru_std, options_.noise, zupt_detector_.windowDuration());
    if (at_node) {
      m.w_ie_n = geodesy::earthRateNed(factors::navFromBlock(n.nav.data()).p_llh.x());
      auto cost = std::make_unique<factors::ZeroMotionFactor>(m);
      if (!passesZuptTest(*cost, n.nav.data(), n.sensors.data())) continue;
      n.zupt = std::move(cost);
      n.zupt_id = addResidual(n.zupt.get(), nullptr, n.nav.data(), n.sensors.data());
      continue;
    }
    m.w_ie_n = geodesy::earthRateNed(nav_prev.p_llh.x());
    ZuptInstant instant;
    instant.pieces = k + 1;
    instant.cost = std::make_unique<factors::IntervalZeroMotionFactor>(partial, g_n, m);
    if (!passesZuptTest(*instant.cost, prev.nav.data(), prev.sensors.data())) continue;
    instant.id = addResidual(instant.cost.get(), nullptr, prev.nav.data(), prev.sensors.data());
    prev.zupt_between.push_back(std::move(instant));
  }
}

// The zero-velocity rows' chi-square test at the current (initial) values; counts the outcome.
bool ChainGraph::passesZuptTest(const ceres::CostFunction& cost, const double* nav, const double* sensors) {
  const double* params[2] = {nav, sensors};
  Eigen::Matrix<double, 6, 1> e;
  cost.Evaluate(params, e.data(), nullptr);
  if (zupt_gate_ > 0.0 && !(e.head<3>().squaredNorm() <= zupt_gate_)) {
    ++zupt_dropped_;
    return false;
  }
  ++zupt_factors_;
  return true;
}

}  // namespace tandem::smoother
