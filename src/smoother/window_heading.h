#pragma once
// Internal to the smoother: the window's start before its heading is known
// (SmootherOptions::window_heading_fix, docs/smoother.md#starting-before-the-heading).
#include <optional>

#include "tandem/smoother/chain_graph.h"
#include "tandem/smoother/output.h"

namespace tandem::smoother::detail {

// Turns every node of `graph` about the vertical by the difference between `yaw` and the newest node's
// yaw: q_n_b <- R_z q_n_b, v_n <- R_z v_n, and each IMU position moved so that its antenna (lever arm
// p_b_a_b) stays where it was — the GNSS saw the antenna.
void turnAboutVertical(ChainGraph& graph, double yaw, const Eigen::Vector3d& p_b_a_b);

// The rows of `sink` from `t0` on (all of them without t0); `sink` must outlive the result.
OutputSink rowsFrom(const OutputSink& sink, std::optional<Timestamp> t0);

}  // namespace tandem::smoother::detail
