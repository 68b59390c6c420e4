#include "window_heading.h"

#include "tandem/core/rotation.h"
#include "tandem/geodesy/antenna.h"

namespace tandem::smoother::detail {

void turnAboutVertical(ChainGraph& graph, double yaw, const Eigen::Vector3d& p_b_a_b) {
  const double yaw_now = eulerFromQuat(graph.node(graph.size() - 1).state().nav.q_n_b).z();
  const Eigen::Quaterniond R_z = quatExp(Eigen::Vector3d(0.0, 0.0, wrapPi(yaw - yaw_now)));
  for (std::size_t k = 0; k < graph.size(); ++k) {
    ins::FullState s = graph.node(k).state();
    const Eigen::Vector3d p_antenna = geodesy::antennaPositionLlh(s.nav.p_llh, s.nav.q_n_b.toRotationMatrix(), p_b_a_b);
    s.nav.q_n_b = (R_z * s.nav.q_n_b).normalized();
    s.nav.v_eb_n = R_z * s.nav.v_eb_n;
    s.nav.p_llh = geodesy::imuPositionFromAntennaLlh(p_antenna, s.nav.q_n_b.toRotationMatrix(), p_b_a_b);
    graph.node(k).setState(s);
  }
}

OutputSink rowsFrom(const OutputSink& sink, std::optional<Timestamp> t0) {
  if (!t0) return sink;
  return [&sink, t = *t0](const ins::FullState& s, const ins::StateMatrix& P) {
    if (s.nav.t >= t) sink(s, P);
  };
}

}  // namespace tandem::smoother::detail
