#include "tandem/smoother/chain_graph.h"

#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>

#include "tandem/core/antenna_model.h"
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

void ChainGraph::addInitialPrior(const ins::StateMatrix& P0) {
  ChainNode& n = nodes_.front();
  if (n.prior_id != nullptr) problem_->RemoveResidualBlock(n.prior_id);  // re-centred: the old one goes
  n.prior.reset(factors::LinearPrior::fromCovariance(n.nav.data(), n.sensors.data(), P0));
  n.prior_id = addResidual(n.prior.get(), nullptr, n.nav.data(), n.sensors.data());
}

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

}  // namespace

ceres::Solver::Summary ChainGraph::solve(int max_iterations, double function_tolerance,
                                         double model_tolerance) {
  ceres::Solver::Options o;
  ModelAgreementStop stop(model_tolerance);
  if (model_tolerance > 0.0) o.callbacks.push_back(&stop);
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
  if (summary.termination_type == ceres::FAILURE && summary.iterations.empty()) {
    // ("Residual and Jacobian evaluation failed." for a non-finite residual or Jacobian)
    summary.message = "the solve failed at the initial values (Ceres: " + summary.message + ")";
    return summary;
  }
  if (summary.IsSolutionUsable() && !(std::isfinite(summary.initial_cost) && std::isfinite(summary.final_cost))) {
    summary.termination_type = ceres::FAILURE;
    summary.message = "the cost is not finite (initial " + std::to_string(summary.initial_cost) + ", final " +
                      std::to_string(summary.final_cost) + ")";
    return summary;
  }
  if (const std::string bad = nonFiniteNode(); !bad.empty()) {
    summary.termination_type = ceres::FAILURE;
    summary.message = bad + " after the solve";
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
