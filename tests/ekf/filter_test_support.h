#pragma once
// Running the filter (and RTS) on simulated drives and scoring against truth.
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim_drives.h"
#include "tandem/core/perturbation.h"
#include "tandem/ekf/filter_run.h"
#include "tandem/ekf/rts.h"
#include "tandem/eval/trajectory_error.h"
#include "tandem/geodesy/earth.h"

namespace tandem::ekf {

using NavVariance = Eigen::Matrix<double, kNavDim, 1>;

struct Collected : FilterObserver {
  std::vector<FullState> states;
  std::vector<NavVariance> P;
  std::vector<double> rejected_at;
  void onOutput(const Ekf& ekf) override {
    states.push_back(ekf.estimate());
    P.push_back(ekf.covariance().diagonal().head<kNavDim>());
  }
  void onGnss(const Ekf& ekf, const GnssEpoch& /*g*/, const UpdateResult& u) override {
    if (!u.accepted) rejected_at.push_back(ekf.time().seconds());
  }
};

struct RunResult {
  std::vector<FullState> ekf_states, rts_states;
  std::vector<NavVariance> ekf_P, rts_P;
  std::vector<double> rejected_at;
  FilterRunSummary summary;
};

using testing::initialCovariance;

inline EkfOptions driveOptions(imu::ImuGrade grade, EkfOptions::Mode mode, bool use_velocity,
                               const Eigen::Vector3d& lever) {
  EkfOptions o;
  o.mode = mode;
  o.noise = imu::noisePreset(grade);
  o.p_b_a_b = lever;
  o.use_velocity = use_velocity;
  return o;
}

inline RunResult runDrive(const sim::SimOutput& sim, const EkfOptions& o, bool with_rts) {
  const EkfOptions::Mode mode = o.mode;
  const FullState start = testing::perturbedStart(sim.truth.front(), Eigen::Vector3d(0.05, -0.05, 0.1),
                                                    Eigen::Vector3d(0.1, -0.1, 0.5) * units::kDegToRad);
  Ekf filter(start, initialCovariance(o.noise), o);
  Collected collected;
  RunResult r;
  if (with_rts) {
    RtsRecorder recorder(filter, o.noise, mode == EkfOptions::Mode::kFeedback);
    ObserverFanout both({&collected, &recorder});
    r.summary = runFilter(sim.imu_measured, sim.gnss, filter, both);
    for (const SmoothedEpoch& e : recorder.smooth()) {
      r.rts_states.push_back(e.state);
      r.rts_P.push_back(e.P_nav.diagonal());
    }
  } else {
    r.summary = runFilter(sim.imu_measured, sim.gnss, filter, collected);
  }
  r.ekf_states = collected.states;
  r.ekf_P = collected.P;
  r.rejected_at = collected.rejected_at;
  return r;
}

inline std::vector<NavState> navOf(const std::vector<FullState>& states) {
  std::vector<NavState> out;
  for (const FullState& s : states) out.push_back(s.nav);
  return out;
}

// Largest horizontal error inside [t0, t1) seconds after the scenario start.
inline double maxHorizontalIn(const std::vector<eval::EpochError>& errors, Timestamp start, double t0, double t1) {
  double worst = 0.0;
  for (const eval::EpochError& e : errors) {
    const double t = secondsBetween(start, e.t);
    if (t >= t0 && t < t1) worst = std::max(worst, e.dr_n.head<2>().norm());
  }
  return worst;
}

// Fraction of epochs whose position, velocity and attitude errors are inside 3 sigma, per component.
inline double fractionInside3Sigma(const std::vector<FullState>& est, const std::vector<NavVariance>& P,
                            const std::vector<NavState>& truth) {
  std::size_t inside = 0, total = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const NavState& t = truth[k + 1];  // truth[0] is the start; outputs follow each IMU sample
    EXPECT_EQ(t.t, est[k].nav.t);
    Eigen::Matrix<double, 9, 1> err;
    err.segment<3>(0) = geodesy::nedFromLlhDelta(est[k].nav.p_llh, t.p_llh);
    err.segment<3>(3) = t.v_eb_n - est[k].nav.v_eb_n;
    err.segment<3>(6) = attitudeMinus(t.q_n_b, est[k].nav.q_n_b);
    for (int i = 0; i < 9; ++i) {
      inside += std::abs(err[i]) <= 3.0 * std::sqrt(P[k][i]) ? 1 : 0;
      ++total;
    }
  }
  return static_cast<double>(inside) / static_cast<double>(total);
}

}  // namespace tandem::ekf
