#pragma once
// The factor graph of a run (or of a window): a chain of nodes, each with a
// navigation block (10, NavStateManifold) and a sensor block (12), linked by an
// IMU preintegration factor and a sensor Gauss-Markov factor; GNSS position and
// velocity factors on the nodes at GNSS epochs; a LinearPrior on the first node
// (initial state, or the marginalization prior in a window).
//
// The graph owns every cost function, loss and manifold (the ceres::Problem
// is told not to), so factors can be removed and re-added (outlier handling,
// marginalization) and the IMU factors re-integrated between solves.
//
// Linearization: because the graph is a chain, its Gauss-Newton information
// H = J^T J is block-tridiagonal in the 21-dim node tangent (the filter's error
// state). linearize() builds those blocks from the factors' Jacobians (robust
// weights applied as sqrt(rho')), and the marginal covariances follow by the
// forward/backward block recursion (chainCovariances): the information-matrix
// route to the per-node covariance, used by the window and as the batch's
// fallback and cross-check of ceres::Covariance.
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/ins/error_state.h"
#include "tandem/factors/gnss_calibration_factors.h"
#include "tandem/factors/gnss_factors.h"
#include "tandem/factors/imu_factor.h"
#include "tandem/factors/linear_prior.h"
#include "tandem/factors/manifolds.h"
#include "tandem/factors/nhc_factor.h"
#include "tandem/factors/sensor_process_factor.h"
#include "tandem/factors/zero_motion_factor.h"
#include "tandem/ins/static_detector.h"
#include "tandem/smoother/cached_cost.h"
#include "tandem/smoother/node_schedule.h"
#include "tandem/smoother/options.h"

namespace tandem::smoother {

struct GnssFactorState {
  std::unique_ptr<ceres::CostFunction> cost;
  std::unique_ptr<ceres::LossFunction> loss;  // own loss (scale widened by the prediction), if any
  std::unique_ptr<ceres::LossFunction> scaled_loss;  // when re-weighted
  ceres::ResidualBlockId id = nullptr;
  bool active = false;
  bool dropped = false;
  bool reweighted = false;
};

// A pseudo-measurement at an instant inside the interval after a node (the
// filter's NHC or ZUPT/ZARU epochs between the nodes), on that node's blocks.
template <class Cost>
struct InstantFactor {
  std::size_t pieces = 0;  // the instant is the end of the interval's first `pieces` pieces
  std::unique_ptr<Cost> cost;
  ceres::ResidualBlockId id = nullptr;
};
using NhcInstant = InstantFactor<factors::IntervalNhcFactor>;
using ZuptInstant = InstantFactor<factors::IntervalZeroMotionFactor>;

struct ChainNode {
  Timestamp t;
  int schedule_index = -1;
  std::array<double, factors::kNavAmbient> nav{};
  std::array<double, factors::kSensorDim> sensors{};
  GnssFactorState gnss_position;
  GnssFactorState gnss_velocity;
  // options.nhc, at the filter's NHC epochs (every 1/nhc_rate_hz at IMU epochs):
  std::unique_ptr<factors::NonHolonomicFactor> nhc;  // an epoch at this node
  ceres::ResidualBlockId nhc_id = nullptr;
  std::vector<NhcInstant> nhc_between;  // epochs inside the interval to the next node
  // options.zupt, at the filter's static epochs (ins::StaticUpdateClock):
  std::unique_ptr<factors::ZeroMotionFactor> zupt;  // an epoch at this node
  ceres::ResidualBlockId zupt_id = nullptr;
  std::vector<ZuptInstant> zupt_between;  // epochs inside the interval to the next node
  std::unique_ptr<factors::LinearPrior> prior;  // on this node
  ceres::ResidualBlockId prior_id = nullptr;
  // The link to the next node.
  std::unique_ptr<factors::ImuFactor> imu;
  std::unique_ptr<factors::SensorProcessFactor> process;
  const IntervalData* interval = nullptr;  // its IMU data (outlives the graph)
  ceres::ResidualBlockId imu_id = nullptr;
  ceres::ResidualBlockId process_id = nullptr;

  ins::FullState state() const;
  void setState(const ins::FullState& s);
};

struct OutlierCounts {
  std::size_t position_tested = 0, position_dropped = 0, position_reweighted = 0;
  std::size_t velocity_tested = 0, velocity_dropped = 0, velocity_reweighted = 0;
  std::size_t position_gated = 0,
              velocity_gated = 0;  // rejected before the solve (innovation test)
};

// The innovation test of a new node's GNSS factors against its predicted covariance.
struct GnssGate {
  double nis_position = 0.0, nis_velocity = 0.0;
  bool position_rejected = false, velocity_rejected = false;
};

// Block-tridiagonal information of the chain in node-tangent coordinates.
struct ChainInformation {
  std::vector<factors::NodeMatrix> diagonal;  // H_kk
  std::vector<factors::NodeMatrix> upper;     // H_k,k+1
  std::vector<factors::NodeVector> gradient;  // b_k = J_k^T r
  // firstNodeCovariance's backward sweep, kept for the nodes after the first: backward[k - 1] is
  // R_k, node k's information with the nodes after it eliminated (R_{n-1} = H_{n-1,n-1},
  // R_k = H_kk - H_k,k+1 R_{k+1}^-1 H_k+1,k), backward_ok[k - 1] whether those eliminations were
  // positive definite. Empty until the first call; eliminateFirstNode drops its front (it changes
  // only H_11, which R_1 does not read), so each leaving node costs one step, not a sweep.
  std::vector<factors::NodeMatrix> backward;
  std::vector<bool> backward_ok;
};

// The forward sweep with the gradient: S_last, the last node's information with the nodes before
// it eliminated (lastNodeCovariance = covarianceOf = S_last^-1), and the Newton
// decrement b^T H^-1 b of the chain (block LDL^T of H: the sum over k of y_k^T S_k^-1 y_k with
// y = L^-1 b), twice the cost decrease a Gauss-Newton step from there predicts.
struct ForwardSweep {
  factors::NodeMatrix S_last;
  double decrement = 0.0;
  bool ok = true;  // every elimination positive definite
};

class ChainGraph {
 public:
  // `cache_evaluations`: every factor answers a repeated evaluation at the same
  // parameters from its last one (cached_cost.h; the window's choice, memory per factor).
  ChainGraph(const SmootherOptions& options, const std::vector<GnssEpoch>& gnss,
             bool cache_evaluations = false);

  std::size_t size() const { return nodes_.size(); }
  ChainNode& node(std::size_t k) { return nodes_[k]; }
  const ChainNode& node(std::size_t k) const { return nodes_[k]; }
  ceres::Problem& problem() { return *problem_; }

  // options.calibrate (batch): the lever arm (3, body FRD [m]) and the time
  // offset (1, imu.time_offset_s [s]), shared by every GNSS factor, each with
  // its prior; a block not estimated is held constant at the configured value.
  // With calibrate.mounting (and nhc) the mounting mu (3 [rad], factors/nhc_factor.h)
  // is shared by every NHC factor, with its prior at zero.
  bool calibrating() const { return options_.calibrate.any(); }
  bool mountingEstimated() const { return options_.calibrate.mounting; }  // needs nhc (asserted)
  double* mountingBlock() { return mounting_.data(); }
  const std::array<double, 3>& mounting() const { return mounting_; }
  double* leverBlock() { return lever_.data(); }
  double* timeOffsetBlock() { return time_offset_.data(); }
  const std::array<double, 3>& lever() const { return lever_; }
  double timeOffset() const { return time_offset_[0]; }
  // The parameter blocks of a node's GNSS position (velocity = false) or velocity factor.
  std::vector<double*> gnssParameters(ChainNode& n, bool velocity);

  // Appends a node at `spec` with `initial` values; from the second node on it
  // is linked to the previous one through `interval` (preintegrated about the
  // previous node's current sensor estimate). Adds its GNSS factors.
  void addNode(const NodeSpec& spec, const ins::FullState& initial, const IntervalData* interval,
               bool with_gnss = true);
  // The newest node's predicted covariance from the previous node's (P_prev):
  // the filter's prediction through the IMU and process factors' Jacobians,
  //   x_j = -J_j^-1 (J_i x_i + J_s s_i + n),  s_j = Phi s_i + w.
  factors::NodeMatrix predictNewest(const factors::NodeMatrix& P_prev) const;
  // GNSS factors of the newest node after an innovation test against P_pred:
  // NIS = e^T (I + J P J^T)^-1 e on the sigma-whitened residual e, rejected above
  // the chi-square gate unless `force`; the loss scale is widened by
  // sqrt(lambda_max(I + J P J^T)), so a consistent but large innovation (after an
  // outage) is not down-weighted as an outlier.
  GnssGate addGnssFactorsPredicted(const NodeSpec& spec, const factors::NodeMatrix& P_pred,
                                   bool force);
  // The filter's update of the newest node by its active GNSS factors from its prediction
  // (P_pred), linearized there: moves the node's values and sets the updated covariance; false
  // (nothing changed) when the update is not finite. The window's estimate at a node it does
  // not solve.
  bool updateNewest(const factors::NodeMatrix& P_pred, factors::NodeMatrix* P_updated);
  // The initial-state prior on the first node: P0 in the filter's error coordinates, about the
  // node's current values (replacing a prior it has).
  void addInitialPrior(const ins::StateMatrix& P0);

  // Returns termination FAILURE (with the reason in message) instead of solving when a
  // node is not finite, when the initial evaluation fails (a non-finite residual), when the
  // cost is not finite, and when the solve leaves a node non-finite.
  // model_tolerance > 0: also stops (USER_SUCCESS) after a successful step whose actual cost
  // decrease the quadratic model predicted to within model_tolerance x cost (chain_solve.cpp).
  // newton != nullptr: after every successful step the chain is linearized at the new values and
  // the solve stops (USER_SUCCESS) when the Gauss-Newton step from there predicts a cost decrease
  // below function_tolerance x cost (the Newton decrement, ForwardSweep), instead of computing
  // that step (a factorization) to find its decrease below the tolerance, as Ceres' own test
  // does before it discards the step. `newton` keeps the linearization at the values the solve
  // ended on (valid), for the caller's covariances.
  struct NewtonCheck {
    bool valid = false;    // info and sweep are those at the solve's final values
    bool stopped = false;  // the test ended the solve
    ChainInformation info;
    ForwardSweep sweep;
  };
  ceres::Solver::Summary solve(int max_iterations, double function_tolerance,
                               double model_tolerance = 0.0, NewtonCheck* newton = nullptr);
  // The sparse Cholesky of solve() (ceres SPARSE_NORMAL_CHOLESKY): SUITE_SPARSE (the batch's)
  // or EIGEN_SPARSE (the window's; used only where this Ceres has it).
  void setSparseLibrary(ceres::SparseLinearAlgebraLibraryType library) { sparse_library_ = library; }
  // "node k (t = ... s) is not finite" for the first such node, else empty.
  std::string nonFiniteNode() const;
  // Re-integrates the IMU factors whose start node's sensors moved beyond the thresholds.
  std::size_t reintegrateWhereNeeded();
  // Chi-square test of the GNSS factors of nodes [first, end) without their loss.
  OutlierCounts testGnss(std::size_t first, std::size_t end);

  // options.zupt: static epochs with a factor, and those whose zero-velocity test failed (none added).
  std::size_t zuptFactors() const { return zupt_factors_; }
  std::size_t zuptDropped() const { return zupt_dropped_; }

  ChainInformation linearize() const;
  // Removes the oldest node, keeping its information as a LinearPrior on the
  // next one (Schur complement at the current estimate, fixed there).
  void marginalizeOldest();

 private:
  void addGnssFactors(ChainNode& n, const NodeSpec& spec);
  // The NHC epochs in (prev.t, n.t]: node factor at n.t, interval factors before.
  void addNhcFactors(ChainNode& prev, ChainNode& n, const IntervalData* interval);
  factors::NhcLever nhcLever(const IntervalData& interval, std::size_t k) const;
  void reintegrateInstants(ChainNode& n, const preint::SensorVector& sensors);
  // The static epochs in (prev.t, n.t] (chain_zupt.cpp).
  void addZuptFactors(ChainNode& prev, ChainNode& n, const IntervalData* interval);
  bool passesZuptTest(const ceres::CostFunction& cost, const double* nav, const double* sensors);
  void createGnssFactors(ChainNode& n, const NodeSpec& spec);
  void activate(GnssFactorState& g, double* nav, double* sensors);
  void addCalibrationBlocks();
  void createCalibratedGnssFactors(ChainNode& n, const NodeSpec& spec, const GnssEpoch& e,
                                   double scale);

  void deactivate(GnssFactorState& g);
  // Removes every factor of node n, one by one in a fixed order (marginalizeOldest, before its blocks).
  void removeFactorsOf(ChainNode& n);
  // Every factor enters the problem through a CachedCost (owned by the problem; the factor by the graph).
  template <class... Blocks>
  ceres::ResidualBlockId addResidual(const ceres::CostFunction* cost, ceres::LossFunction* loss,
                                     Blocks... blocks) {
    return problem_->AddResidualBlock(new CachedCost(cost, cache_evaluations_), loss, blocks...);
  }
  // The evaluator Ceres sees for a residual block: the chain linearization goes through it too.
  const CachedCost& evaluatorOf(ceres::ResidualBlockId id) const {
    return static_cast<const CachedCost&>(*problem_->GetCostFunctionForResidualBlock(id));
  }
  ceres::LossFunction* lossOf(const GnssFactorState& g) const {
    return g.reweighted ? g.scaled_loss.get() : (g.loss ? g.loss.get() : loss_.get());
  }

  SmootherOptions options_;
  bool cache_evaluations_ = false;
  ceres::SparseLinearAlgebraLibraryType sparse_library_ = ceres::SUITE_SPARSE;
  const std::vector<GnssEpoch>& gnss_;
  std::unique_ptr<ceres::Problem> problem_;
  std::unique_ptr<ceres::LossFunction> loss_;
  factors::NavStateManifold nav_manifold_;
  std::deque<ChainNode> nodes_;
  std::optional<ins::NhcUpdateClock> nhc_clock_;  // the filter's NHC epochs
  // options.zupt: the filter's detector (compensated increments), the raw window mean, its clock.
  ins::StaticDetector zupt_detector_;
  ins::StaticDetector zupt_raw_;
  std::optional<ins::StaticUpdateClock> zupt_clock_;
  double zupt_gate_ = 0.0;
  std::size_t zupt_factors_ = 0;
  std::size_t zupt_dropped_ = 0;
  preint::SensorVector process_mean_ = preint::SensorVector::Zero();  // Gauss-Markov mean of the sensors
  double gate_position_ = 0.0;
  double gate_velocity_ = 0.0;
  std::array<double, 3> lever_{};
  std::array<double, 1> time_offset_{};
  std::unique_ptr<factors::EuclideanPrior> lever_prior_;
  std::unique_ptr<factors::EuclideanPrior> time_offset_prior_;
  std::array<double, 3> mounting_{};
  std::unique_ptr<factors::EuclideanPrior> mounting_prior_;
};

// Marginal covariances of the chain: all nodes (forward/backward recursion),
// or only the last / the first (one sweep). `ok` is false when a block was
// not positive definite (then pseudo-inverses are used).
std::vector<factors::NodeMatrix> chainCovariances(const ChainInformation& info, bool* ok = nullptr);
factors::NodeMatrix lastNodeCovariance(const ChainInformation& info, bool* ok = nullptr);
ForwardSweep forwardSweep(const ChainInformation& info);
factors::NodeMatrix covarianceOf(const ForwardSweep& sweep, bool* ok = nullptr);  // S_last^-1
factors::NodeMatrix firstNodeCovariance(const ChainInformation& info, bool* ok = nullptr);
// The same, its backward sweep kept in `info` (ChainInformation::backward) for the next nodes to
// leave: bit for bit the one-sweep result.
factors::NodeMatrix firstNodeCovarianceKeepingSweep(ChainInformation& info, bool* ok = nullptr);
// Removes the first node from `info` by its Schur complement (the information
// marginalizeOldest keeps, at the same linearization point).
void eliminateFirstNode(ChainInformation& info, bool* ok = nullptr);

}  // namespace tandem::smoother
