#include "tandem/smoother/chain_graph.h"

#include <cmath>
#include <string>

#include "tandem/core/assert.h"
#include "tandem/core/chi2.h"
#include "tandem/core/rotation.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"
#include "tandem/ins/recent_increments.h"
#include "tandem/preint/imu_residual.h"

namespace tandem::smoother {

using factors::kNavAmbient;
using factors::kNavTangent;
using factors::kNodeDim;
using factors::kSensorDim;
using factors::NodeMatrix;
using factors::NodeVector;

ins::FullState ChainNode::state() const {
  ins::FullState s;
  s.nav = factors::navFromBlock(nav.data(), t);
  s.sensors = imu::sensorErrorsFromVector(Eigen::Map<const imu::SensorVector>(sensors.data()));
  return s;
}

void ChainNode::setState(const ins::FullState& s) {
  factors::navToBlock(s.nav, nav.data());
  Eigen::Map<imu::SensorVector>(sensors.data()) = imu::toVector(s.sensors);
}

ChainGraph::ChainGraph(const SmootherOptions& options, const std::vector<GnssEpoch>& gnss,
                       bool cache_evaluations)
    : options_(options),
      cache_evaluations_(cache_evaluations),
      gnss_(gnss),
      zupt_detector_(options.static_detector),
      zupt_raw_(options.static_detector) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;  // the CachedCost wrappers (addResidual)
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;
  problem_ = std::make_unique<ceres::Problem>(po);
  if (options.loss == RobustLoss::kHuber)
    loss_ = std::make_unique<ceres::HuberLoss>(options.loss_scale);
  if (options.loss == RobustLoss::kCauchy)
    loss_ = std::make_unique<ceres::CauchyLoss>(options.loss_scale);
  if (options.chi2_probability > 0.0 && options.chi2_probability < 1.0) {
    gate_position_ = chi2Quantile(options.chi2_probability, 3.0);
    gate_velocity_ = gate_position_;
  }
  if (options.gate_probability > 0.0 && options.gate_probability < 1.0)
    zupt_gate_ = chi2Quantile(options.gate_probability, 3.0);
  if (calibrating()) addCalibrationBlocks();
}

void ChainGraph::addCalibrationBlocks() {
  const CalibrationOptions& c = options_.calibrate;
  TANDEM_ASSERT(c.time_offset_std > 0.0 && c.lever_arm_std > 0.0,
                "ChainGraph: calibration prior std must be positive");
  Eigen::Map<Eigen::Vector3d>{lever_.data()} = options_.p_b_a_b;
  time_offset_[0] = c.time_offset0;
  problem_->AddParameterBlock(lever_.data(), factors::kLeverDim);
  problem_->AddParameterBlock(time_offset_.data(), factors::kTimeOffsetDim);
  if (c.lever_arm) {
    lever_prior_ = std::make_unique<factors::EuclideanPrior>(
        c.lever_arm_prior.value_or(options_.p_b_a_b), Eigen::Vector3d::Constant(c.lever_arm_std));
    addResidual(lever_prior_.get(), nullptr, lever_.data());
  } else {
    problem_->SetParameterBlockConstant(lever_.data());
  }
  if (c.time_offset) {
    time_offset_prior_ = std::make_unique<factors::EuclideanPrior>(
        Eigen::VectorXd::Constant(1, c.time_offset_prior),
        Eigen::VectorXd::Constant(1, c.time_offset_std));
    addResidual(time_offset_prior_.get(), nullptr, time_offset_.data());
  } else {
    problem_->SetParameterBlockConstant(time_offset_.data());
  }
  if (c.mounting) {
    TANDEM_ASSERT(options_.nhc && c.mounting_std > 0.0,
                  "ChainGraph: the mounting is seen through the NHC (nhc on, positive prior std)");
    problem_->AddParameterBlock(mounting_.data(), factors::kMountingDim);
    // The prior's frame R_p as mu about the start's R_v_b: R_v_b Exp(-mu_p) = R_p (zero when they agree).
    const Eigen::Vector3d mu_p =
        c.mounting_prior_R_v_b ? Eigen::Vector3d(-rotLog(options_.nhc_R_v_b.transpose() * *c.mounting_prior_R_v_b))
                               : Eigen::Vector3d::Zero();
    mounting_prior_ = std::make_unique<factors::EuclideanPrior>(mu_p, Eigen::Vector3d::Constant(c.mounting_std));
    addResidual(mounting_prior_.get(), nullptr, mounting_.data());
  }
}

void ChainGraph::addNode(const NodeSpec& spec, const ins::FullState& initial,
                         const IntervalData* interval, bool with_gnss) {
  nodes_.emplace_back();
  ChainNode& n = nodes_.back();
  n.t = spec.t;
  n.setState(initial);
  // The sensor process's mean is the prior (the first node's initial sensors), as the filter's.
  if (nodes_.size() == 1) process_mean_ = Eigen::Map<const preint::SensorVector>(n.sensors.data());
  problem_->AddParameterBlock(n.nav.data(), kNavAmbient, &nav_manifold_);
  problem_->AddParameterBlock(n.sensors.data(), kSensorDim);
  if (nodes_.size() > 1) {
    TANDEM_ASSERT(interval != nullptr && !interval->pieces.empty(),
                  "ChainGraph::addNode: no IMU data to link");
    ChainNode& prev = nodes_[nodes_.size() - 2];
    const Eigen::Map<const preint::SensorVector> s_prev(prev.sensors.data());
    preint::Preintegration pre(prev.t, s_prev, options_.noise,
                               interval->has_previous ? &interval->previous : nullptr);
    pre.releaseSamples();  // re-integration reads interval->pieces, which the graph keeps (prev.interval)
    for (const imu::ImuSample& piece : interval->pieces) pre.integrate(piece);
    const preint::GravityLinearization g =
        preint::midpointGravity(initial.nav.p_llh, factors::navFromBlock(prev.nav.data()).p_llh);
    const double dt = pre.duration();
    prev.imu = std::make_unique<factors::ImuFactor>(std::move(pre), g);
    prev.process = std::make_unique<factors::SensorProcessFactor>(dt, options_.noise, process_mean_);
    prev.imu_id = addResidual(prev.imu.get(), nullptr, prev.nav.data(), n.nav.data(), prev.sensors.data());
    prev.interval = interval;
    prev.process_id = addResidual(prev.process.get(), nullptr, prev.sensors.data(), n.sensors.data());
  }
  if (options_.nhc && nodes_.size() == 1) {
    nhc_clock_.emplace(options_.nhc_rate_hz, n.t);  // the filter's clock
  } else if (options_.nhc) {
    addNhcFactors(nodes_[nodes_.size() - 2], n, interval);
  }
  if (options_.zupt && nodes_.size() == 1) {
    zupt_clock_.emplace(options_.zupt_rate_hz, n.t);  // the filter's first static epoch: the start
  } else if (options_.zupt) {
    addZuptFactors(nodes_[nodes_.size() - 2], n, interval);
  }
  if (with_gnss) addGnssFactors(n, spec);
}

// The filter applies the NHC after the IMU sample at which its period has
// elapsed (ekf::runFilter): the same epochs here, each with the filter's std.
void ChainGraph::addNhcFactors(ChainNode& prev, ChainNode& n, const IntervalData* interval) {
  const Eigen::Map<const preint::SensorVector> s_prev(prev.sensors.data());
  const NavState nav_prev = factors::navFromBlock(prev.nav.data());
  const Eigen::Vector3d g_n = geodesy::normalGravityNed(nav_prev.p_llh.x(), nav_prev.p_llh.z());
  const Eigen::Vector3d w_ie = geodesy::earthRateNed(nav_prev.p_llh.x());
  preint::Preintegration partial(prev.t, s_prev, options_.noise,
                                 interval->has_previous ? &interval->previous : nullptr);
  const std::size_t count = interval->pieces.size();
  // A factor's blocks: the node's nav and sensors, and the mounting when it is estimated.
  const auto blocks = [this](ChainNode& at) {
    std::vector<double*> p = {at.nav.data(), at.sensors.data()};
    if (mountingEstimated()) p.push_back(mounting_.data());
    return p;
  };
  for (std::size_t k = 0; k < count; ++k) {
    const imu::ImuSample& piece = interval->pieces[k];
    partial.integrate(piece);
    if (!interval->output_at_end[k] || !nhc_clock_->due(piece.t)) continue;
    if (k + 1 == count) {
      n.nhc = std::make_unique<factors::NonHolonomicFactor>(nhcLever(*interval, k), mountingEstimated());
      n.nhc_id = addResidual(n.nhc.get(), nullptr, blocks(n));
      continue;
    }
    NhcInstant instant;
    instant.pieces = k + 1;
    instant.cost = std::make_unique<factors::IntervalNhcFactor>(partial, g_n, w_ie, nhcLever(*interval, k),
                                                                mountingEstimated());
    instant.id = addResidual(instant.cost.get(), nullptr, blocks(prev));
    prev.nhc_between.push_back(std::move(instant));
  }
}

// The raw body rate averaged over the lever_rate_window_s that ends with pieces[k], as the filter's
// ring buffer does (reaching back at most to the piece before the interval).
factors::NhcLever ChainGraph::nhcLever(const IntervalData& interval, std::size_t k) const {
  ins::NewestFirstWindow window(options_.lever_rate_window_s);  // ins/recent_increments.h's window
  for (std::size_t i = k + 1; i-- > 0;) {
    if (window.add(interval.pieces[i].dtheta_b, interval.pieces[i].dt)) break;
  }
  if (interval.has_previous) window.add(interval.previous.dtheta_b, interval.previous.dt);
  const ins::WindowMean w = window.mean();
  if (w.duration <= 0.0) {
    return factors::NhcLever(options_.nhc_std, options_.nhc_p_b_c_b, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                             options_.nhc_R_v_b);
  }
  return factors::NhcLever(options_.nhc_std, options_.nhc_p_b_c_b, w.mean,
                           options_.noise.arw.cwiseAbs2() / w.duration, options_.nhc_R_v_b);
}

void ChainGraph::reintegrateInstants(ChainNode& n, const preint::SensorVector& sensors) {
  if ((n.nhc_between.empty() && n.zupt_between.empty()) || n.interval == nullptr) return;
  const IntervalData& interval = *n.interval;
  preint::Preintegration partial(n.t, sensors, options_.noise,
                                 interval.has_previous ? &interval.previous : nullptr);
  // Both lists are in time order: one pass over the pieces, each instant at its own end.
  std::size_t done = 0, a = 0, b = 0;
  while (a < n.nhc_between.size() || b < n.zupt_between.size()) {
    const bool nhc_next = b == n.zupt_between.size() ||
                          (a < n.nhc_between.size() && n.nhc_between[a].pieces <= n.zupt_between[b].pieces);
    const std::size_t pieces = nhc_next ? n.nhc_between[a].pieces : n.zupt_between[b].pieces;
    while (done < pieces) partial.integrate(interval.pieces[done++]);
    if (nhc_next) {
      evaluatorOf(n.nhc_between[a].id).invalidate();
      n.nhc_between[a++].cost->setIncrements(partial);
    } else {
      evaluatorOf(n.zupt_between[b].id).invalidate();
      n.zupt_between[b++].cost->setIncrements(partial);
    }
  }
}


void ChainGraph::addInitialPrior(const ins::StateMatrix& P0) {
  ChainNode& n = nodes_.front();
  if (n.prior_id != nullptr) problem_->RemoveResidualBlock(n.prior_id);  // re-centred: the old one goes
  n.prior.reset(factors::LinearPrior::fromCovariance(n.nav.data(), n.sensors.data(), P0));
  n.prior_id = addResidual(n.prior.get(), nullptr, n.nav.data(), n.sensors.data());
}


std::size_t ChainGraph::reintegrateWhereNeeded() {
  std::size_t count = 0;
  for (ChainNode& n : nodes_) {
    if (!n.imu) continue;
    const Eigen::Map<const preint::SensorVector> s(n.sensors.data());
    if (n.imu->preintegration().needsReintegration(s, options_.reintegration)) {
      n.imu->reintegrate(s, n.interval->pieces);
      evaluatorOf(n.imu_id).invalidate();
      reintegrateInstants(n, s);
      ++count;
    }
  }
  return count;
}


}  // namespace tandem::smoother
