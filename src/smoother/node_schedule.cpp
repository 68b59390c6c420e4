#include "tandem/smoother/node_schedule.h"

#include <algorithm>

#include "tandem/core/antenna_model.h"
#include "tandem/core/assert.h"
#include "tandem/imu/imu_conversion.h"
#include "tandem/ins/recent_increments.h"

namespace tandem::smoother {
namespace {

constexpr std::int64_t kMinNodeSpacingNs = 10'000'000;  // 10 ms

// Node times and their GNSS epochs.
std::vector<NodeSpec> nodeTimes(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss,
                                Timestamp t0, const SmootherOptions& options,
                                std::size_t* outage_nodes) {
  const Timestamp t_end = log.back().t;
  const std::int64_t spacing = std::llround(options.outage_node_spacing_s * 1e9);
  TANDEM_ASSERT(spacing > 0, "buildSchedule: outage_node_spacing_s must be positive");
  std::vector<NodeSpec> anchors;  // start and GNSS epochs
  NodeSpec start;
  start.t = t0;
  anchors.push_back(start);
  for (std::size_t k = 0; k < gnss.size(); ++k) {
    if (gnss[k].t < t0 || gnss[k].t > t_end) continue;
    if (gnss[k].t == t0) {
      anchors.front().gnss_index = static_cast<int>(k);
      continue;
    }
    // Duplicate, unordered or (< 10 ms) crowded epochs: the first one wins; a
    // shorter interval would make the preintegrated covariance nearly singular.
    if (gnss[k].t.ns() - anchors.back().t.ns() < kMinNodeSpacingNs) continue;
    NodeSpec n;
    n.t = gnss[k].t;
    n.gnss_index = static_cast<int>(k);
    anchors.push_back(n);
  }
  const auto snapped = [&](Timestamp t) {
    auto it = std::lower_bound(log.begin(), log.end(), t,
                               [](const imu::ImuSample& s, Timestamp x) { return s.t < x; });
    if (it == log.end()) return log.back().t;
    if (it != log.begin() && (t.ns() - std::prev(it)->t.ns()) < (it->t.ns() - t.ns())) --it;
    return it->t;
  };
  std::vector<NodeSpec> nodes;
  *outage_nodes = 0;
  for (std::size_t a = 0; a < anchors.size(); ++a) {
    nodes.push_back(anchors[a]);
    const bool last = a + 1 == anchors.size();
    const std::int64_t next = last ? t_end.ns() : anchors[a + 1].t.ns();
    while (true) {
      const Timestamp cand = snapped(nodes.back().t.plusNanoseconds(spacing));
      if (cand <= nodes.back().t || next - cand.ns() < spacing / 4) break;
      NodeSpec n;
      n.t = cand;
      nodes.push_back(n);
      ++*outage_nodes;
    }
  }
  if (t_end.ns() - nodes.back().t.ns() >= kNanosecondsPerSecond / 10) {
    NodeSpec n;
    n.t = t_end;
    nodes.push_back(n);
    ++*outage_nodes;
  }
  return nodes;
}

}  // namespace

// The raw specific force at a node is averaged over this long before it [s].
constexpr double kForceWindowS = antenna::kAccelerationWindowS;

NodeSchedule buildSchedule(const imu::ImuLog& log, const std::vector<GnssEpoch>& gnss, Timestamp t0,
                           const SmootherOptions& options) {
  NodeSchedule out;
  TANDEM_ASSERT(!log.empty() && log.back().t > t0, "buildSchedule: no IMU data after the start");
  out.nodes = nodeTimes(log, gnss, t0, options, &out.outage_nodes);
  for (const NodeSpec& n : out.nodes) out.gnss_nodes += n.gnss_index >= 0 ? 1 : 0;
  out.intervals.resize(out.nodes.size() - 1);

  ins::RecentIncrements recent(std::max(options.lever_rate_window_s, kForceWindowS));  // the raw pieces
  std::size_t next_node = 1;
  IntervalData* current = out.intervals.empty() ? &out.tail : &out.intervals[0];
  bool have_prev = false;
  imu::ImuSample prev;
  const auto closeAt = [&](std::size_t node_index) {
    NodeSpec& n = out.nodes[node_index];
    const ins::WindowMean w = recent.meanRate(options.lever_rate_window_s);
    if (w.duration > 0.0) n.w_raw_b = w.mean;
    // The specific force for the calibration's acceleration term: a longer window (vibration).
    const ins::WindowMean f = recent.meanSpecificForce(kForceWindowS);
    if (f.duration > 0.0) n.f_raw_b = f.mean;
    n.rate_window_s = w.duration;
  };
  const auto add = [&](const imu::ImuSample& piece, bool output) {
    if (current->pieces.empty() && have_prev) {
      current->has_previous = true;
      current->previous = prev;
    }
    current->pieces.push_back(piece);
    current->output_at_end.push_back(output ? 1 : 0);
    recent.add(piece);
    prev = piece;
    have_prev = true;
    while (next_node < out.nodes.size() && out.nodes[next_node].t == piece.t) {
      closeAt(next_node);
      ++next_node;
      current = next_node < out.nodes.size() ? &out.intervals[next_node - 1] : &out.tail;
    }
  };
  for (const imu::ImuSample& sample : log) {
    if (sample.t <= t0) continue;
    imu::ImuSample rest = sample;
    if (rest.t.plusSeconds(-rest.dt) < t0) rest = imu::splitSample(sample, t0).second;
    while (next_node < out.nodes.size() && out.nodes[next_node].t < rest.t &&
           out.nodes[next_node].t > rest.t.plusSeconds(-rest.dt)) {
      const auto parts = imu::splitSample(rest, out.nodes[next_node].t);
      add(parts.first, false);
      rest = parts.second;
    }
    add(rest, true);
  }
  return out;
}

}  // namespace tandem::smoother
