#pragma once
// Where the smoother puts its nodes, and the IMU data between them.
//
// Nodes: the start t0 and every GNSS epoch in (t0, end of the IMU log] (any
// rate, irregular epochs; an epoch less than 10 ms after the previous node is
// skipped). Where GNSS is missing, nodes continue every
// outage_node_spacing_s, snapped to the nearest IMU sample end, as long as the
// next node is at least a quarter spacing further on; the log's end gets a node
// when it is at least 0.1 s after the last one (later samples are extrapolated).
// An IMU sample that straddles a node is split there (imu::splitSample,
// constant rates over the sample), exactly as the filter's run loop does.
// Each interval keeps its raw pieces (for preintegration and re-integration)
// and marks the pieces that end at an IMU log epoch (the output epochs: every
// log sample end after t0, the filter's output epochs).
#include <cstddef>
#include <vector>

#include "tandem/core/gnss_epoch.h"
#include "tandem/imu/imu_sample.h"
#include "tandem/smoother/options.h"

namespace tandem::smoother {

struct NodeSpec {
  Timestamp t;
  int gnss_index = -1;                                // into the GNSS vector, -1 = none
  Eigen::Vector3d w_raw_b = Eigen::Vector3d::Zero();  // raw body rate averaged before t [rad/s]
  Eigen::Vector3d f_raw_b = Eigen::Vector3d::Zero();  // raw specific force averaged over 0.1 s before t [m/s^2]
  double rate_window_s = 0.0;                         // length actually averaged [s]
};

struct IntervalData {
  std::vector<imu::ImuSample> pieces;  // raw, contiguous, from one node to the next
  std::vector<char> output_at_end;     // pieces[k] ends at an IMU log epoch
  bool has_previous = false;           // the raw piece before the interval (coning/sculling)
  imu::ImuSample previous;
};

struct NodeSchedule {
  std::vector<NodeSpec> nodes;
  std::vector<IntervalData> intervals;  // intervals[k]: nodes[k] -> nodes[k+1]
  IntervalData tail;                    // after the last node (extrapolated output)
  bool output_at_start = false;         // never: the filter's outputs start after t0
  std::size_t gnss_nodes = 0;
  std::size_t outage_nodes = 0;
};

NodeSchedule buildSchedule(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss, Timestamp t0,
                           const SmootherOptions& options);

}  // namespace tandem::smoother
