// ChainGraph: the GNSS factors of a node (created, activated, tested by chi-square) (chain_graph.h).
#include "tandem/smoother/chain_graph.h"

#include <algorithm>

#include "tandem/core/antenna_model.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::smoother {

void ChainGraph::addGnssFactors(ChainNode& n, const NodeSpec& spec) {
  createGnssFactors(n, spec);
  if (n.gnss_position.cost) activate(n.gnss_position, n.nav.data(), nullptr);
  if (n.gnss_velocity.cost) activate(n.gnss_velocity, n.nav.data(), n.sensors.data());
}

void ChainGraph::createGnssFactors(ChainNode& n, const NodeSpec& spec) {
  if (spec.gnss_index < 0) return;
  const GnssEpoch& e = gnss_[static_cast<std::size_t>(spec.gnss_index)];
  const double scale = options_.qualityStdScale(e.quality);
  const Eigen::Vector3d pos_std = (scale * e.pos_std_n).cwiseMax(1e-6);
  if (calibrating()) {
    createCalibratedGnssFactors(n, spec, e, scale);
    return;
  }
  n.gnss_position.cost =
      std::make_unique<factors::GnssPositionFactor>(e.p_llh, pos_std, options_.p_b_a_b);
  if (options_.use_velocity && e.has_velocity) {
    const Eigen::Vector3d w_var =
        spec.rate_window_s > 0.0
            ? Eigen::Vector3d(options_.noise.arw.cwiseAbs2() / spec.rate_window_s)
            : Eigen::Vector3d::Zero();
    const Eigen::Vector3d vel_std = (scale * e.vel_std_n).cwiseMax(1e-6);
    const NavState nav = factors::navFromBlock(n.nav.data());
    n.gnss_velocity.cost = std::make_unique<factors::GnssVelocityFactor>(
        e.v_n, vel_std, spec.w_raw_b, w_var, options_.p_b_a_b, nav.q_n_b);
  }
}

void ChainGraph::createCalibratedGnssFactors(ChainNode& n, const NodeSpec& spec, const GnssEpoch& e,
                                             double scale) {
  const double tau0 = options_.calibrate.time_offset0;
  const Eigen::Vector3d pos_std = (scale * e.pos_std_n).cwiseMax(1e-6);
  n.gnss_position.cost =
      std::make_unique<factors::GnssPositionCalibFactor>(e.p_llh, pos_std, spec.w_raw_b, tau0);
  if (!options_.use_velocity || !e.has_velocity) return;
  const Eigen::Vector3d w_var =
      spec.rate_window_s > 0.0
          ? Eigen::Vector3d(options_.noise.arw.cwiseAbs2() / spec.rate_window_s)
          : Eigen::Vector3d::Zero();
  const Eigen::Vector3d vel_std = (scale * e.vel_std_n).cwiseMax(1e-6);
  const ins::FullState s = n.state();
  const Eigen::Vector3d f_b = spec.f_raw_b - s.sensors.accel_bias;
  const Eigen::Vector3d& p = s.nav.p_llh;
  // The first node has no IMU data before it: its acceleration is unknown and its velocity gives no
  // information on the time offset (a_n = 0, as the filter's), rather than the -g of a zero force.
  const Eigen::Vector3d a_n =
      spec.rate_window_s > 0.0
          ? antenna::accelerationN(s.nav.q_n_b.toRotationMatrix(), f_b, geodesy::normalGravityNed(p.x(), p.z()),
                                   geodesy::earthRateNed(p.x()), geodesy::transportRateNed(p, s.nav.v_eb_n),
                                   s.nav.v_eb_n)
          : Eigen::Vector3d::Zero();
  n.gnss_velocity.cost = std::make_unique<factors::GnssVelocityCalibFactor>(
      e.v_n, vel_std, spec.w_raw_b, w_var, options_.p_b_a_b, s.nav.q_n_b, a_n, tau0);
}

std::vector<double*> ChainGraph::gnssParameters(ChainNode& n, bool velocity) {
  std::vector<double*> p = {n.nav.data()};
  if (velocity) p.push_back(n.sensors.data());
  if (calibrating()) {
    p.push_back(lever_.data());
    p.push_back(time_offset_.data());
  }
  return p;
}

void ChainGraph::activate(GnssFactorState& g, double* nav, double* sensors) {
  ceres::LossFunction* loss = lossOf(g);
  if (calibrating()) {
    std::vector<double*> p = {nav};
    if (sensors != nullptr) p.push_back(sensors);
    p.push_back(lever_.data());
    p.push_back(time_offset_.data());
    g.id = addResidual(g.cost.get(), loss, p);
    g.active = true;
    return;
  }
  if (sensors == nullptr) {
    g.id = addResidual(g.cost.get(), loss, nav);
  } else {
    g.id = addResidual(g.cost.get(), loss, nav, sensors);
  }
  g.active = true;
}

void ChainGraph::deactivate(GnssFactorState& g) {
  if (!g.active) return;
  problem_->RemoveResidualBlock(g.id);
  g.id = nullptr;
  g.active = false;
}

OutlierCounts ChainGraph::testGnss(std::size_t first, std::size_t end) {
  OutlierCounts c;
  if (gate_position_ <= 0.0) return c;
  end = std::min(end, nodes_.size());
  const auto test = [&](GnssFactorState& g, ChainNode& n, bool with_sensors, std::size_t& tested,
                        std::size_t& dropped, std::size_t& reweighted) {
    if (!g.cost || g.dropped) return;
    ++tested;
    const std::vector<double*> params = gnssParameters(n, with_sensors);
    Eigen::Vector3d r;
    g.cost->Evaluate(params.data(), r.data(), nullptr);
    const double s = r.squaredNorm();
    const double gate = with_sensors ? gate_velocity_ : gate_position_;
    if (s <= gate) return;
    deactivate(g);
    if (options_.outlier_action == OutlierAction::kDrop) {
      g.dropped = true;
      ++dropped;
      return;
    }
    g.scaled_loss =
        std::make_unique<ceres::ScaledLoss>(nullptr, gate / s, ceres::DO_NOT_TAKE_OWNERSHIP);
    if (!g.reweighted) ++reweighted;
    g.reweighted = true;
    activate(g, n.nav.data(), with_sensors ? n.sensors.data() : nullptr);
  };
  for (std::size_t k = first; k < end; ++k) {
    ChainNode& n = nodes_[k];
    test(n.gnss_position, n, false, c.position_tested, c.position_dropped, c.position_reweighted);
    test(n.gnss_velocity, n, true, c.velocity_tested, c.velocity_dropped, c.velocity_reweighted);
  }
  return c;
}

}  // namespace tandem::smoother
