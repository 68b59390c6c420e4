#pragma once
// The sliding-window smoother: nodes are added in time order (node_schedule.h),
// each new node initialized by the shared mechanization from the newest
// estimate. Its GNSS factors are first tested against its predicted covariance
// (innovation NIS, the filter's gate with its re-opening) and their loss scale is
// widened by the prediction (so the first epoch after an outage is not taken for
// an outlier); then, once per window_solve_every nodes, the window is solved
// (Ceres, sparse Cholesky, at most window_max_iterations), the GNSS factors of the
// nodes added since the last solve are chi-square tested on their residual (drop /
// re-weight, re-solve), and IMU factors whose sensor estimate moved far are
// re-integrated; a node not solved gets the filter's update of its prediction by
// its GNSS factors. Nodes older than window_s behind the newest are marginalized
// one by one into a LinearPrior on the next node (Schur complement, linearization
// point fixed when the node leaves; their covariance from the last solve's information).
//
// Two outputs, both at the filter's output epochs (IMU rate):
//   realtime: the causal estimate — the newest node after its solve (or its
//             filter update), and between nodes the mechanization from it (what
//             OB_GINS writes);
//   lagged:   the fixed-lag smoothed state as each node leaves the window,
//             re-propagated to IMU rate from it; at the end of the run the last
//             window is written from its final solve.
// Covariance: the newest node's marginal (realtime) and the leaving node's
// marginal (lagged), from the window's information (chain recursion); held
// constant between nodes.
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/ins/error_state.h"
#include "tandem/imu/imu_sample.h"
#include "tandem/smoother/chain_graph.h"
#include "tandem/smoother/options.h"
#include "tandem/smoother/output.h"

namespace tandem::smoother {

struct WindowStats {
  std::size_t nodes = 0;
  std::size_t gnss_nodes = 0;
  std::size_t outage_nodes = 0;
  std::size_t solves = 0;
  std::size_t iterations = 0;
  std::size_t marginalized = 0;
  std::size_t reintegrated = 0;
  OutlierCounts outliers;
  std::size_t gate_reopened = 0;     // epochs accepted because the gate re-opened
  std::size_t zupt_factors = 0;      // options.zupt: static epochs with a zero-velocity/zero-rate factor
  std::size_t zupt_dropped = 0;      // static epochs whose zero-velocity test failed (no factor)
  std::vector<Timestamp> gnss_used;  // the GNSS epochs that got a node
  // CPU time of this thread [s] (wall time is unreliable on a loaded machine).
  double solve_s = 0.0;            // solver, summed
  double covariance_s = 0.0;       // linearization and marginal covariances
  double marginalization_s = 0.0;  // Schur complements and block removal
  double total_s = 0.0;  // whole run (schedule, solves, marginalization, covariances, output)
  // The lagged rows' thread (the leaving nodes' re-propagation, lagged_rows.h), not in total_s.
  double lagged_rows_s = 0.0;
  double wall_s = 0.0;   // whole run, wall clock
  std::vector<double> node_solve_s;  // per node: solver CPU time of all its solves
  std::vector<int> node_iterations;  // per node: iterations of all its solves
  // Health. failure non-empty: a non-finite prediction, or a solve that failed (Ceres FAILURE, a
  // non-finite state or cost), named with its node; the run stopped there and its outputs are void.
  std::string failure;
  std::size_t covariance_failures = 0;  // marginal covariances not positive definite (pseudo-inverse used)
  std::size_t not_converged = 0;        // solves that stopped at the iteration limit
  std::size_t newton_stops = 0;         // solves ended by the Newton decrement test (window_newton_stop)
};

WindowStats runWindow(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                      const ins::FullState& initial, const ins::StateMatrix& P0,
                      const SmootherOptions& options, const OutputSink& lagged,
                      const OutputSink& realtime);

}  // namespace tandem::smoother
