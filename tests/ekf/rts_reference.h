#pragma once
// The RTS pass as it was before issue 14 (every step's record kept, the dense
// rtsBackwardStep through every step, the whole output returned at once): the
// reference that RtsRecorder is tested against (rts_equality_test.cpp).
#include <algorithm>
#include <vector>

#include "tandem/ekf/rts.h"
#include "tandem/ekf/rts_step.h"

namespace tandem::ekf::reference {

class ReferenceRts : public FilterObserver {
 public:
  ReferenceRts(const Ekf& ekf, const imu::ImuNoise& noise, bool feedback);

  void onPropagate(const Ekf& ekf, const imu::ImuSample& compensated_step) override;
  void onUpdate(const Ekf& ekf, const UpdateResult& result) override;
  void onOutput(const Ekf& ekf) override;

  // The backward pass; returns the smoothed state at every output epoch, in time order.
  std::vector<SmoothedEpoch> smooth(std::size_t* failed_steps = nullptr) const;

 private:
  struct Step {
    FullState nominal_after;  // nominal at the end of the step, before any update there
    imu::ImuSample sample;      // the raw step (compensated again from the nominal before it)
    bool output_at_end = false;
  };
  // The filter at a node: the start, and after each accepted update.
  struct Node {
    std::size_t first_step = 0;  // index of the first step after the node
    StateMatrix P_post;
    StateVector x_post;          // estimate relative to the pre-update nominal
    StateVector correction;      // fed back at the node (feedback mode), else 0
    FullState nominal_post;    // nominal after the update (and reset)
  };

  imu::ImuNoise noise_;
  bool feedback_;
  FullState current_nominal_;
  std::vector<Step> steps_;
  std::vector<Node> nodes_;
};

inline ReferenceRts::ReferenceRts(const Ekf& ekf, const imu::ImuNoise& noise, bool feedback)
    : noise_(noise), feedback_(feedback), current_nominal_(ekf.nominal()) {
  Node start;
  start.first_step = 0;
  start.P_post = ekf.covariance();
  start.x_post = ekf.errorEstimate();
  start.correction.setZero();
  start.nominal_post = ekf.nominal();
  nodes_.push_back(start);
}

inline void ReferenceRts::onPropagate(const Ekf& ekf, const imu::ImuSample& raw_step) {
  current_nominal_ = ekf.nominal();
  steps_.push_back(Step{current_nominal_, raw_step, false});
}

inline void ReferenceRts::onUpdate(const Ekf& ekf, const UpdateResult& result) {
  if (!result.accepted) return;
  Node node;
  node.first_step = steps_.size();
  node.P_post = ekf.covariance();
  if (feedback_) {
    node.correction = ekf.lastCorrection();
    node.x_post = node.correction;
  } else {
    node.correction.setZero();
    node.x_post = ekf.errorEstimate();
  }
  node.nominal_post = ekf.nominal();
  current_nominal_ = ekf.nominal();
  nodes_.push_back(node);
}

inline void ReferenceRts::onOutput(const Ekf& /*ekf*/) {
  if (!steps_.empty()) steps_.back().output_at_end = true;
}

inline std::vector<SmoothedEpoch> ReferenceRts::smooth(std::size_t* failed_steps) const {
  std::vector<SmoothedEpoch> reversed;
  std::size_t outputs = 0;
  for (const Step& step : steps_) outputs += step.output_at_end ? 1 : 0;
  reversed.reserve(outputs);
  std::size_t failures = 0;
  StateVector x_s_node_next = StateVector::Zero();  // smoothed at the next node, relative to its post nominal
  StateMatrix P_s_node_next = StateMatrix::Zero();
  std::vector<StateMatrix> P;
  std::vector<StateVector> x;
  std::vector<Transition> tr;
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    const Node& node = nodes_[k];
    const bool last = (k + 1 == nodes_.size());
    const std::size_t begin = node.first_step;
    const std::size_t end = last ? steps_.size() : nodes_[k + 1].first_step;
    const std::size_t m = end - begin;
    // Forward again through the interval: the filter's own priors, relative to
    // the nominal after the node's reset.
    P.resize(m + 1);
    x.resize(m + 1);
    tr.resize(m);
    P[0] = node.P_post;
    x[0] = node.x_post - node.correction;
    for (std::size_t i = 0; i < m; ++i) {
      const Step& step = steps_[begin + i];
      const FullState& before = (i == 0) ? node.nominal_post : steps_[begin + i - 1].nominal_after;
      const imu::ImuSample s = compensate(step.sample, before.sensors);
      tr[i] = discreteTransition(before.nav, s.dtheta_b / s.dt, s.dv_b / s.dt, s.dt, noise_);
      P[i + 1] = P[i];
      propagateCovariance(tr[i], P[i + 1]);
      x[i + 1] = feedback_ ? StateVector::Zero() : propagateError(tr[i], x[i]);
    }
    // Backward through the interval.
    StateVector x_s = last ? x[m] : StateVector(x_s_node_next + nodes_[k + 1].correction);
    StateMatrix P_s = last ? P[m] : P_s_node_next;
    for (std::size_t i = m; i-- > 0;) {
      const Step& step = steps_[begin + i];
      if (step.output_at_end) {
        SmoothedEpoch out;
        if (i + 1 == m && !last) {
          out.state = applyCorrection(nodes_[k + 1].nominal_post, x_s - nodes_[k + 1].correction);
        } else {
          out.state = applyCorrection(step.nominal_after, x_s);
        }
        out.P_nav = P_s.topLeftCorner<kNavDim, kNavDim>();
        out.sensor_var = P_s.diagonal().tail<kSensorDim>();
        reversed.push_back(out);
      }
      const RtsResult<kStateDim> r =
          rtsBackwardStep<kStateDim>(P[i], x[i], tr[i].densePhi(), P[i + 1], x[i + 1], x_s, P_s);
      if (!r.ok) ++failures;
      x_s = r.x;
      P_s = r.P;
    }
    x_s_node_next = x_s;
    P_s_node_next = P_s;
  }
  if (failed_steps != nullptr) *failed_steps = failures;
  std::reverse(reversed.begin(), reversed.end());
  return reversed;
}

}  // namespace tandem::ekf::reference
