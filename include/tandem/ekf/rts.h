#pragma once
// Fixed-interval RTS smoothing of an Ekf run (feedback or feed-forward), in
// memory that grows with the updates, not with the IMU samples, and with the
// IMU-rate output streamed in time order.
//
// Recording (RtsRecorder as the run's observer). Boundaries are the start, every
// accepted update (GNSS or pseudo-measurement) and a checkpoint after
// kCheckpointSteps steps without one (a GNSS outage). Per boundary: the filter's
// covariance and estimate after it, the correction fed back, the nominal and the
// mechanization (with its coning/sculling history), the prior before an update
// (covariance and estimate), and the product Phi(e, b) of the step transitions of
// the segment ending there (accumulated from ekf.lastTransition(), ~1.5k
// multiply-adds per step). About 10 kB per update node (two 21x21 covariances,
// the 9x21 product), as much per checkpoint. The propagation steps are not
// stored: with the IMU log given, a step that is a whole log sample is a
// reference (runs of consecutive samples, a few bytes per update interval), and
// only the parts of samples split at GNSS epochs are copied (72 B each); without
// the log every step is copied (72 B per step).
//
// smooth(), in the Bryson-Frazier adjoint form of the RTS recursion (Bierman 1977,
// ch. X; equal to the RTS form of rts_step.h where no update lies between two
// steps): with lambda = P^-1 (x_s - x) and Lambda = P^-1 (P - P_s) P^-1 at a step,
//   lambda_j = Phi_j^T lambda_{j+1},  Lambda_j = Phi_j^T Lambda_{j+1} Phi_j,
//   x_s(j) = x_j + P_j lambda_j,       P_s(j) = P_j - P_j Lambda_j P_j,
// which needs no inverse inside a segment. At an update node the smoothed
// state and covariance (post side) are converted to the prior side with one
// LDLT of the prior (rtsBackwardStep's relation A = P_post Phi^T P_prior^-1).
//  1. Backward over the boundaries (no step work): Lambda and lambda through
//     each segment by its product Phi(e, b), converted at each update node.
//  2. Forward over the segments: replay the segment from its boundary (the same
//     compensation, transition, mechanization and covariance propagation as
//     Ekf::propagate: bit-identical), then the information backwards through it
//     as a factor, Lambda = N diag(w) N^T (from one pivoted LDLT of Lambda at the
//     segment's end, w = +-1; lambda rides along as one more row): N_j = Phi_j^T N_{j+1}
//     (process_model.h: backpropagateFactor). Then forwards from the boundary's
//     covariance M = P N, M_{j+1} = Phi M_j + Q N_{j+1} (propagateCovarianceFactor), so
//     that P_s = P - M diag(w) M^T and x_s = x + (P lambda), the epochs emitted
//     in time order as they are made. Per step ~3 products of the factor rows
//     (22 x 21) with the block-sparse Phi instead of Phi^T Lambda Phi and P Lambda P
//     (four 21x21 products). Transient memory: one segment's steps, ~7 kB each
//     (<= 3.6 MB).
// Agrees with the per-step RTS form (the previous implementation, kept in
// tests/ekf/rts_reference.h) to round-off at every epoch (rts_equality_test).
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "tandem/core/chunked_store.h"
#include "tandem/ekf/ekf.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/ekf/process_model.h"

namespace tandem::ekf {

// Smoothed state and the navigation block of its covariance (position,
// velocity, attitude; 648 bytes instead of the full 3.5 kB per IMU epoch), plus
// the variances of the sensor errors.
struct SmoothedEpoch {
  FullState state;
  Eigen::Matrix<double, kNavDim, kNavDim> P_nav;
  Eigen::Matrix<double, kSensorDim, 1> sensor_var;
};

class RtsRecorder : public FilterObserver {
 public:
  static constexpr std::size_t kCheckpointSteps = 512;
  // Called with each smoothed output epoch in time order; return false to stop.
  using Sink = std::function<bool(const SmoothedEpoch&)>;

  // log: the IMU log the run reads (the one given to runFilter), referenced instead
  // of copied; it must outlive smooth(). nullptr: every step is copied.
  RtsRecorder(const Ekf& ekf, const imu::ImuNoise& noise, bool feedback, const imu::ImuLog* log = nullptr);

  void onPropagate(const Ekf& ekf, const imu::ImuSample& raw_step) override;
  void onBeforeUpdate(const Ekf& ekf) override;
  void onUpdate(const Ekf& ekf, const UpdateResult& result) override;
  void onOutput(const Ekf& ekf) override;

  // The backward pass; gives the smoothed state at every output epoch to sink, in
  // time order. failed_nodes: updates whose prior was not positive definite (LDLT).
  void smooth(const Sink& sink, std::size_t* failed_nodes = nullptr) const;
  // The same, collected (memory: one SmoothedEpoch, ~850 B, per output epoch).
  std::vector<SmoothedEpoch> smooth(std::size_t* failed_nodes = nullptr) const;

 private:
  // Phi(e, b) of a segment: [nn ns; 0 diag(lambda)], its navigation rows held transposed,
  // nav_t = [nn ns]^T padded with a zero row to kFactorRows (whole SIMD packets in the products).
  struct TransitionProduct {
    FactorNavRows nav_t = FactorNavRows::Identity();
    Eigen::Matrix<double, kSensorDim, 1> lambda = Eigen::Matrix<double, kSensorDim, 1>::Ones();
  };
  // Where steps come from: log[first, first + count), each with an output at its
  // end (but silent_steps_), or (piece) the copied step pieces_[first].
  struct StepRun {
    std::size_t first = 0;
    std::size_t count = 0;
    bool piece = false;
  };
  struct Piece {
    imu::ImuSample sample;
    bool output_at_end = false;
  };
  struct Boundary {
    bool update = false;          // an accepted update (else the start or a checkpoint)
    std::size_t step_index = 0;  // steps before the boundary
    std::size_t run = 0;         // where the first step after it is: runs_[run], step offset
    std::size_t offset = 0;
    // Prior side (the segment ending here); P_prior/x_prior only for updates.
    TransitionProduct phi;
    StateMatrix P_prior;
    StateVector x_prior;
    // Post side: the filter after the boundary.
    StateMatrix P_post;
    StateVector x_post;      // estimate relative to the pre-update nominal
    StateVector correction;  // fed back at the boundary (feedback mode), else 0
    FullState nominal_post;
    ins::Strapdown mech = ins::Strapdown(NavState{});
  };
  struct Adjoint {
    StateVector lambda = StateVector::Zero();
    StateMatrix Lambda = StateMatrix::Zero();
  };
  struct SegmentEnd {
    Adjoint adjoint;        // at the end of the segment (prior side of the next boundary)
    SmoothedEpoch at_node;  // the smoothed epoch at the next boundary when it is an update
  };

  // One segment's replayed steps (reused from segment to segment).
  struct Scratch {
    std::vector<Transition> transition;
    std::vector<Eigen::Matrix<double, kNavDim, kNavDim>> P_nav;  // the filter's, after each step
    std::vector<Eigen::Matrix<double, kSensorDim, 1>> sensor_var;
    std::vector<StateVector> x;
    std::vector<FullState> nominal;
    std::vector<char> output;
    std::vector<FactorRows> Nt;  // the information factor after each step (process_model.h)
  };

  class SegmentAhead;  // smooths the next segment on a second thread (rts.cpp)

  void addBoundary(const Ekf& ekf, bool update);
  void addStep(const imu::ImuSample& raw_step);
  std::vector<SegmentEnd> adjointsAtBoundaries(std::size_t* failed_nodes) const;
  void replaySegment(const Boundary& b, std::size_t m, Scratch& scratch) const;
  bool smoothSegment(std::size_t k, const SegmentEnd& end, Scratch& scratch, const Sink& sink) const;

  imu::ImuNoise noise_;
  bool feedback_;
  const imu::ImuLog* log_;
  SensorErrors prior_sensors_;
  std::size_t cursor_ = 0;            // next candidate in *log_
  bool last_output_seen_ = true;      // the last step had its output
  std::size_t steps_ = 0;
  std::size_t steps_in_segment_ = 0;
  // The open segment's product (TransitionProduct), in two buffers used in turn.
  std::array<FactorNavRows, 2> open_nav_t_ = {FactorNavRows::Identity(), FactorNavRows::Identity()};
  int open_current_ = 0;
  Eigen::Matrix<double, kSensorDim, 1> open_lambda_ = Eigen::Matrix<double, kSensorDim, 1>::Ones();
  StateMatrix P_before_update_;       // the prior at the last onBeforeUpdate
  StateVector x_before_update_;
  std::vector<StepRun> runs_;
  std::vector<Piece> pieces_;
  std::vector<std::size_t> silent_steps_;  // log steps without an output at their end (none from runFilter)
  ChunkedStore<Boundary, 512> boundaries_;  // ~11 kB each: growing never copies them (5.6 MB chunks)
};

}  // namespace tandem::ekf
