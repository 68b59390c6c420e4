#pragma once
// Shared by the smoother tests: the filter's simulated drives (tests/ekf/sim_drives.h),
// the filter + RTS run on them, and the outage metric. No GoogleTest here: the
// benchmarks (bench/smoother) use it without the test framework.
#include <map>
#include <optional>
#include <vector>

#include "../ekf/sim_drives.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/ekf/rts.h"
#include "tandem/eval/trajectory_error.h"
#include "tandem/geodesy/earth.h"
#include "tandem/smoother/options.h"

namespace tandem::testing {

using NavVariance = Eigen::Matrix<double, ekf::kNavDim, 1>;

inline ins::FullState driveStart(const sim::SimOutput& sim) {
  return perturbedStart(sim.truth.front(), Eigen::Vector3d(0.05, -0.05, 0.1),
                        Eigen::Vector3d(0.1, -0.1, 0.5) * units::kDegToRad);
}

inline smoother::SmootherOptions smootherOptionsFor(imu::ImuGrade grade, bool use_velocity) {
  smoother::SmootherOptions o;
  o.noise = imu::noisePreset(grade);
  o.p_b_a_b = Eigen::Vector3d(1.72, 0.30, -1.49);
  o.use_velocity = use_velocity;
  return o;
}

struct Trajectory {
  std::vector<NavState> nav;
  std::vector<NavVariance> var;
};

// A smoother output callback that appends each state and its navigation variances to t.
inline auto collectInto(Trajectory& t) {
  return [&t](const ins::FullState& s, const ekf::StateMatrix& P) {
    t.nav.push_back(s.nav);
    t.var.push_back(P.diagonal().head<ekf::kNavDim>());
  };
}

// Max over the rows of the horizontal difference divided by the first run's horizontal sigma.
inline double maxNormalizedHorizontal(const Trajectory& a, const Trajectory& b) {
  TANDEM_ASSERT(a.nav.size() == b.nav.size(), "maxNormalizedHorizontal: sizes");
  double worst = 0.0;
  for (std::size_t k = 0; k < a.nav.size(); ++k) {
    const Eigen::Vector3d d = geodesy::nedFromLlhExact(a.nav[k].p_llh, b.nav[k].p_llh);
    const double sigma = std::sqrt(a.var[k][0] + a.var[k][1]);
    worst = std::max(worst, d.head<2>().norm() / sigma);
  }
  return worst;
}

// The filter (feedback) and its RTS pass, outputs at every IMU epoch; returns the filter's summary.
// The filter's options for the smoother's measurement model (the same keys in a run config).
inline ekf::EkfOptions filterOptionsFor(const smoother::SmootherOptions& so) {
  ekf::EkfOptions o;
  static_cast<ins::MeasurementOptions&>(o) = so;
  return o;
}

inline ekf::FilterRunSummary runFilterAndRts(const sim::SimOutput& sim, const smoother::SmootherOptions& so,
                            Trajectory* ekf_out, Trajectory* rts_out,
                            const std::optional<ins::FullState>& start = std::nullopt) {
  const ekf::EkfOptions o = filterOptionsFor(so);
  ekf::Ekf filter(start ? *start : driveStart(sim), initialCovariance(so.noise), o);
  ekf::RtsRecorder recorder(filter, o.noise, true);
  struct Collect : ekf::FilterObserver {
    Trajectory* out;
    void onOutput(const ekf::Ekf& e) override {
      out->nav.push_back(e.estimate().nav);
      out->var.push_back(e.covariance().diagonal().head<ekf::kNavDim>());
    }
  } collect;
  collect.out = ekf_out;
  ekf::ObserverFanout fan({&collect, &recorder});
  const ekf::FilterRunSummary summary = ekf::runFilter(sim.imu_measured, sim.gnss, filter, fan);
  if (rts_out == nullptr) return summary;
  for (const ekf::SmoothedEpoch& e : recorder.smooth()) {
    rts_out->nav.push_back(e.state.nav);
    rts_out->var.push_back(e.P_nav.diagonal());
  }
  return summary;
}

// Largest horizontal error inside [t0, t1) seconds after the scenario start.
inline double maxHorizontalIn(const std::vector<NavState>& est, const sim::SimOutput& sim,
                              double t0, double t1) {
  const auto errors = eval::compareToReference(est, sim.truth).errors;
  double worst = 0.0;
  for (const eval::EpochError& e : errors) {
    const double t = secondsBetween(sim.truth.front().t, e.t);
    if (t >= t0 && t < t1) worst = std::max(worst, e.dr_n.head<2>().norm());
  }
  return worst;
}

inline double horizontalRmsOutside(const std::vector<NavState>& est, const sim::SimOutput& sim,
                                   const std::vector<std::pair<double, double>>& outages) {
  const auto errors = eval::compareToReference(est, sim.truth).errors;
  double sum = 0.0;
  std::size_t n = 0;
  for (const eval::EpochError& e : errors) {
    const double t = secondsBetween(sim.truth.front().t, e.t);
    bool inside = false;
    for (const auto& [a, b] : outages) inside = inside || (t >= a && t < b);
    if (inside) continue;
    sum += e.dr_n.head<2>().squaredNorm();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

// One outage [t0, t1) s of a trajectory with its variances: the largest horizontal error, the
// predicted 1-sigma sqrt(P_nn + P_ee) at that epoch and the horizontal NEES summed over the epochs.
struct OutageScore {
  double max_error = 0.0;  // [m]
  double sigma_at_max = 0.0;  // predicted 1-sigma horizontal at that epoch [m]
  double nees_sum = 0.0;      // horizontal NEES summed over the outage's epochs
  std::size_t epochs = 0;
};

inline OutageScore scoreOutage(const Trajectory& t, const sim::SimOutput& sim, double t0, double t1) {
  const auto errors = eval::compareToReference(t.nav, sim.truth).errors;
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t k = 0; k < t.nav.size(); ++k) at[t.nav[k].t.ns()] = k;
  OutageScore s;
  for (const eval::EpochError& e : errors) {
    const double ts = secondsBetween(sim.truth.front().t, e.t);
    if (ts < t0 || ts >= t1) continue;
    const auto it = at.find(e.t.ns());
    if (it == at.end()) continue;
    const NavVariance& v = t.var[it->second];
    const Eigen::Vector2d dr = e.dr_n.head<2>();
    s.nees_sum += dr.x() * dr.x() / v[0] + dr.y() * dr.y() / v[1];
    ++s.epochs;
    if (dr.norm() > s.max_error) {
      s.max_error = dr.norm();
      s.sigma_at_max = std::sqrt(v[0] + v[1]);
    }
  }
  return s;
}

}  // namespace tandem::testing
