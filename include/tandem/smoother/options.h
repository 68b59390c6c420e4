#pragma once
// Options of the batch and sliding-window smoothers (SI units): the measurement model
// they share with the filter (ins::MeasurementOptions, the base of ekf::EkfOptions too),
// so that the only difference between `rts` and `batch` is the estimator, and their own.
#include <Eigen/Core>
#include <optional>

#include "tandem/core/time.h"
#include "tandem/ins/measurement_options.h"
#include "tandem/preint/preintegration.h"

namespace tandem::smoother {

enum class RobustLoss { kNone, kHuber, kCauchy };
enum class OutlierAction { kDrop, kReweight };
enum class CovarianceMethod { kCeres, kChain, kNone };
enum class BatchInitializer { kFilter, kDeadReckoning };

// Batch self-calibration (issue 12): the IMU-GNSS time offset and the lever
// arm as parameter blocks shared by every GNSS factor, the mounting by every
// NHC factor, each with a Gaussian prior at the configured value
// (core/antenna_model.h, docs/smoother.md).
// The window ignores it (ChainGraph asserts the batch).
struct CalibrationOptions {
  bool time_offset = false;
  bool lever_arm = false;
  double time_offset0 = 0.0;      // imu.time_offset_s the IMU stamps and GNSS epochs agree on [s]
  double time_offset_prior = 0.0; // the prior's mean (the config's imu.time_offset_s) [s]
  double time_offset_std = 0.2;   // prior 1-sigma [s]
  // runBatch re-solves with the GNSS epochs moved by the estimate while it is
  // further than this from the offset they agree on, at most
  // max_relinearizations times. At 2 ms the first-order shift's errors are
  // a delta^2 / 2 < 0.01 mm (5 m/s^2) in position and the lever arm's
  // C (dw/dt x l) delta ~ 2 mm/s (0.5 rad/s^2, 2 m) in velocity; at 10 ms the
  // latter (1 cm/s, the simulated velocity std) moved the weakly observed
  // vertical lever arm by 1.3 sigma between a run and its rerun.
  double relinearize_above_s = 0.002;
  int max_relinearizations = 4;
  double lever_arm_std = 1.0;     // prior 1-sigma per axis [m] (the prior mean is p_b_a_b)
  // The IMU's mounting in the vehicle frame the NHC holds in (needs nhc): a block mu shared by
  // every NHC factor, R_v_b = nhc_R_v_b Exp(-mu) (factors/nhc_factor.h), prior N(0, mounting_std^2 I).
  bool mounting = false;
  double mounting_std = 5.0 * 0.017453292519943295;  // prior 1-sigma per axis of mu [rad]
  // The priors' means when the solve starts elsewhere (runBatch's later passes start from the
  // previous pass's lever arm and mounting; the priors stay at the config's): unset = the
  // options' p_b_a_b and nhc_R_v_b, the start values.
  std::optional<Eigen::Vector3d> lever_arm_prior;       // [m]
  std::optional<Eigen::Matrix3d> mounting_prior_R_v_b;  // the prior's R_v_b
  bool any() const { return time_offset || lever_arm || mounting; }
};

// The shared measurement model (ins/measurement_options.h: noise, lever arm, GNSS quality scaling,
// NHC, ZUPT/ZARU; the smoothers apply ekf.nhc*'s rate as information per second and test each static
// epoch's zero velocity against gate_probability) and the smoothers' own choices.
struct SmootherOptions : ins::MeasurementOptions {
  CalibrationOptions calibrate;  // batch only

  // Nodes: at every GNSS epoch; while GNSS is missing, one every outage_node_spacing_s.
  double outage_node_spacing_s = 1.0;

  // Robust GNSS: a loss on every GNSS factor, `loss_scale` in units of the
  // whitened residual (sigma); after a first solve a chi-square test with
  // probability chi2_probability (0 disables) on each GNSS factor's unrobustified
  // residual drops the epoch or re-weights it (so that it sits on the gate).
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 3.0;
  double chi2_probability = 0.9999;
  OutlierAction outlier_action = OutlierAction::kDrop;
  // Window only: a new node's GNSS is first tested against its predicted
  // covariance (innovation NIS at chi2_probability, the filter's gate); after
  // gate_reopen_after consecutive rejected epochs the next one is accepted.

  // Solver.
  int max_iterations = 30;  // per solve (batch); the window uses window_max_iterations
  double function_tolerance = 1e-8;
  // Levenberg-Marquardt's first radius: the problem is nearly linear from the
  // initial values (filter or prediction), so start as Gauss-Newton (the damping
  // 1/radius x diag(J^T J) is below round-off); a step that fails still shrinks it.
  // At 1e7 the damping held back the weakly observed directions (their eigenvalues are
  // ~1e-7 of their diagonal): the window's solves took 2-6 steps of linear convergence
  // where one Gauss-Newton step lands (docs/smoother.md, speed).
  double initial_trust_region_radius = 1e13;
  int num_threads = 1;
  preint::ReintegrationThresholds reintegration;
  int max_reintegration_rounds = 3;

  // Batch: node covariance by ceres::Covariance (kCeres, ~4 s for 600 nodes),
  // by the chain's block-tridiagonal information (kChain, the same numbers in
  // ~0.05 s; also the fallback when Ceres fails), or none.
  CovarianceMethod covariance = CovarianceMethod::kChain;
  // Batch initial values: the filter's forward pass at the node times (kFilter),
  // or dead reckoning with GNSS position/velocity resets (kDeadReckoning; fails
  // to converge for consumer-grade IMUs whose attitude drifts between resets).
  BatchInitializer initializer = BatchInitializer::kFilter;

  // Sliding window.
  double window_s = 30.0;
  int window_max_iterations = 6;
  // Relative cost change at which a window solve stops. 1e-4 of a cost of
  // ~500 (a 30 s window) is a chi-square change of ~0.1: statistically nothing,
  // and on the simulated drives the outputs equal those at 1e-6 to 4 digits
  // while the window is 25 % faster (docs/smoother.md, bench_window_profile); on
  // drive_0708 1e-4 / 1e-6 / 1e-8 give window 1.100 / 1.101 / 1.101 m and window_rt
  // 16.554 / 16.570 / 16.554 m (40:30:90). The run config's default too (config/smoother_config.h).
  double window_function_tolerance = 1e-4;
  // Window only: solve once per this many new nodes. A node not solved keeps the filter's
  // update of its prediction by its GNSS factors (ChainGraph::updateNewest), its causal output
  // and initial value until the next solve; nodes leave the window on time all the same. Since
  // the solves start as Gauss-Newton and end by the Newton decrement test (one step for most), 4
  // leaves the outputs of the simulated drives (four grades) unchanged to the printed mm and those of
  // drive_0708 within 0.1 %, at a quarter of the solves of 1 (2 until 2026-12-24; docs/smoother.md,
  // speed). Nodes whose only measurement is an NHC or ZUPT/ZARU, the first after a gap and those
  // after a solve at the iteration limit are solved all the same (sliding_window.cpp, newestMayWait).
  int window_solve_every = 4;
  // Window only: stop a solve after a successful step whose cost decrease the quadratic model
  // predicted to within window_function_tolerance x cost (ChainGraph::solve) instead of computing
  // one more step to see its decrease below the tolerance. -20 % solver cost and the same
  // outputs on the simulated drives, but not a safe bound on what the next step gains (slow
  // directions): on drive_0708 it moves window_rt, sensitive to the newest node's convergence.
  bool window_model_stop = false;
  // Window only: end a solve after a successful step when the Gauss-Newton step from there
  // predicts a cost decrease below window_function_tolerance x cost (its Newton decrement, from
  // the chain linearization the window takes after each solve anyway; ChainGraph::solve) instead
  // of computing that step to see it (docs/smoother.md, speed).
  bool window_newton_stop = true;
  // Window only: its re-integration limits hold for 1 s intervals and widen for shorter ones
  // (preint::ReintegrationThresholds::reference_duration_s; the same second-order error
  // bound). At 4 Hz GNSS the fixed limits re-integrated ~1.1 IMU factors per node, each
  // followed by a re-solve of the window. 0: the fixed limits, as the batch.
  double window_reintegration_reference_s = 1.0;

  // Window only, set by the caller (not a config key): the window started before its heading was
  // known (a levelled static start, yaw open). Nothing is marginalized before `t`; at the first node
  // at or after it every node is turned about the vertical (antenna positions kept) so that that
  // node's yaw is `yaw` (the heading estimator's, found from the data up to t), the initial prior
  // is re-centred there, and the window solves; no row is written for an instant before `t`
  // (docs/smoother.md#starting-before-the-heading).
  struct HeadingFix {
    Timestamp t;
    double yaw = 0.0;  // [rad]
  };
  std::optional<HeadingFix> window_heading_fix;
};

}  // namespace tandem::smoother
