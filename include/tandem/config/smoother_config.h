#pragma once
// The `smoother:` section of a Tandem run config (all keys optional), for the
// `window` and `batch` estimators:
//   smoother:
//     window_s: 30                   # sliding-window length [s]
//     window_max_iterations: 6       # Levenberg-Marquardt iterations per window solve
//     window_function_tolerance: 1e-4  # a window solve ends when its next step would gain less than this x cost
//     window_solve_every: 4          # solve once per this many new nodes (the others: the filter's update)
//     window_model_stop: false       # stop a solve when its step's model error is below the tolerance
//     window_newton_stop: true       # stop a solve when the next Gauss-Newton step predicts less than the tolerance
//     outage_node_spacing_s: 1.0     # node spacing while GNSS is missing [s]
//     robust_loss: huber             # huber | cauchy | none, on every GNSS factor
//     loss_scale: 3.0                # in sigma of the whitened residual
//     chi2_probability: 0.9999       # chi-square test after the first solve; 0 disables
//     outlier_action: drop           # drop | reweight (onto the gate)
//     max_iterations: 30             # per batch solve
//     function_tolerance: 1e-8       # batch
//     covariance: chain              # chain | ceres | none (batch; chain: the chain's information)
//     initializer: filter            # filter | dead_reckoning (batch initial values)
//     num_threads: 1
// The measurement model is the filter's, read once (ins::MeasurementOptions): the smoothers
// read the `ekf:` section's float/single_std_factor, lever_rate_window_s, gate_probability
// (also the zero-velocity test of the static epochs, docs/smoother.md), gate_reopen_after,
// nhc*, zupt*, static_* keys; there are no smoother twins of them (the three that had one
// here are rejected with a pointer to ekf:).
// Read and checked by loadRunConfig (RunConfig::smoother, io/config.h); errors
// name the config file and line. The KF-GINS dialect has no such section (defaults).
#include <string>

namespace tandem::config {

struct SmootherConfig {
  double window_s = 30.0;
  int window_max_iterations = 6;
  double window_function_tolerance = 1e-4;  // SmootherOptions' (options.h)
  int window_solve_every = 4;
  bool window_model_stop = false;
  bool window_newton_stop = true;
  double outage_node_spacing_s = 1.0;
  std::string robust_loss = "huber";
  double loss_scale = 3.0;
  double chi2_probability = 0.9999;
  std::string outlier_action = "drop";
  int max_iterations = 30;
  double function_tolerance = 1e-8;
  std::string covariance = "chain";
  std::string initializer = "filter";
  int num_threads = 1;
};

}  // namespace tandem::config
