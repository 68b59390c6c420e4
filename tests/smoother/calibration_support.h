#pragma once
// Simulated self-calibration cases (issue 12) for the batch: a drive whose GNSS
// stamps run late by a known time offset d (each epoch stamped t + d: the
// estimated imu.time_offset_s is then d, core/antenna_model.h) and whose
// configured lever arm is off by up to 2 m. No GoogleTest here.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "smoother_support.h"
#include <chrono>
#include "tandem/core/rotation.h"
#include "tandem/smoother/batch.h"

namespace tandem::testing {

struct CalibrationCase {
  imu::ImuGrade grade = imu::ImuGrade::kAutomotive;
  std::uint64_t seed = 1;
  double time_offset_s = 0.0;                             // true d
  Eigen::Vector3d lever_error_m = Eigen::Vector3d::Zero();  // configured - true
  // The IMU mounted in the vehicle at these ZYX angles of R_v_b (sim mounting:), the config's
  // mounting zero; the runs use the NHC (std 0.05 m/s) and estimate the mounting too.
  bool mounting = false;
  Eigen::Vector3d mounting_rpy = Eigen::Vector3d::Zero();  // [rad]
  Eigen::Matrix3d trueRvb() const { return quatFromEuler(mounting_rpy).toRotationMatrix(); }
};

// Deterministic spread over -0.3..0.3 s and lever errors up to 2 m (per axis up to 1.2 m).
inline CalibrationCase calibrationCase(imu::ImuGrade grade, std::uint64_t seed) {
  CalibrationCase c;
  c.grade = grade;
  c.seed = seed;
  const double u = std::fmod(0.618033988749895 * static_cast<double>(seed), 1.0);  // in [0, 1)
  c.time_offset_s = -0.3 + 0.6 * u;
  const double phi = 2.399963 * static_cast<double>(seed);  // golden angle
  c.lever_error_m = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.5 * std::cos(0.7 * phi)) *
                    (0.4 + 1.2 * std::fmod(0.381966 * static_cast<double>(seed), 1.0));
  return c;
}

// calibrationCase with a mounting of 1..5 deg (norm) in a seed-spread direction.
inline CalibrationCase mountingCalibrationCase(imu::ImuGrade grade, std::uint64_t seed) {
  CalibrationCase c = calibrationCase(grade, seed);
  c.mounting = true;
  const double a = 2.399963 * static_cast<double>(seed) + 1.0, b = 0.9 * std::sin(1.3 * static_cast<double>(seed));
  const double magnitude_deg = 1.0 + 4.0 * std::fmod(0.7548776662 * static_cast<double>(seed), 1.0);
  c.mounting_rpy = Eigen::Vector3d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)) *
                   magnitude_deg * 0.017453292519943295;
  return c;
}

struct CalibrationOutcome {
  bool ok = false;
  Eigen::Vector4d error = Eigen::Vector4d::Zero();  // lever x, y, z [m], time offset [s]: estimate - truth
  Eigen::Vector4d sigma = Eigen::Vector4d::Zero();
  Eigen::Vector4d estimate = Eigen::Vector4d::Zero();
  int passes = 0;
  double seconds = 0.0;
  // c.mounting: the error as mu (Exp(mu) = R_b_v,true R_v_b: the filter's mounting state) and its sigma [rad].
  Eigen::Vector3d mounting_error = Eigen::Vector3d::Zero(), mounting_sigma = Eigen::Vector3d::Zero();
};

inline Eigen::Vector3d mountingError(const CalibrationCase& c, const Eigen::Matrix3d& R_v_b) {
  return rotLog(Eigen::Matrix3d(c.trueRvb().transpose() * R_v_b));
}

// The NHC in the vehicle frame of c (o.nhc_R_v_b: zero mounting when estimating, else the truth).
inline void applyMountingCase(const CalibrationCase& c, bool estimate, smoother::SmootherOptions& o) {
  if (!c.mounting) return;
  o.nhc = true;
  o.nhc_std = Eigen::Vector2d::Constant(0.05);
  o.nhc_R_v_b = estimate ? Eigen::Matrix3d::Identity() : c.trueRvb();
  o.calibrate.mounting = estimate;
}

inline sim::SimOutput calibrationDrive(const CalibrationCase& c) {
  sim::Scenario scenario = drive600(c.grade, c.seed);
  if (c.mounting) {
    sim::ImuMounting m;
    m.rpy = c.mounting_rpy;
    scenario.mounting = m;
  }
  auto r = sim::simulate(scenario);
  TANDEM_ASSERT(r.ok(), "calibrationDrive");
  sim::SimOutput sim = std::move(r).value();
  const std::int64_t d_ns = std::llround(c.time_offset_s * 1e9);
  for (GnssEpoch& e : sim.gnss) e.t = e.t.plusNanoseconds(d_ns);  // stamps run late by d
  return sim;
}

// The GNSS epochs on the IMU time of a run configured with the offset tau0 (a config's
// imu.time_offset_s shifts the IMU stamps by tau0; here the GNSS epochs move by -tau0 instead,
// the same IMU time axis).
inline std::vector<GnssEpoch> gnssOnImuTime(const sim::SimOutput& sim, double tau0) {
  std::vector<GnssEpoch> gnss = sim.gnss;
  const std::int64_t tau0_ns = std::llround(tau0 * 1e9);
  for (GnssEpoch& e : gnss) e.t = e.t.plusNanoseconds(-tau0_ns);
  return gnss;
}

// One batch with calibrate on, from (time offset tau0, lever arm lever0), the GNSS epochs on
// the IMU time (gnssOnImuTime: the start stays at a sample boundary).
// `estimate` false: the same run with the calibration held at (tau0, lever0) (e.g. the true values);
// `trajectory`: the IMU-rate estimate (for the bridging).
inline CalibrationOutcome runCalibration(const sim::SimOutput& sim, const CalibrationCase& c,
                                         double tau0, const Eigen::Vector3d& lever0, bool estimate = true,
                                         std::vector<NavState>* trajectory = nullptr) {
  smoother::SmootherOptions o = smootherOptionsFor(c.grade, true);
  o.p_b_a_b = lever0;
  o.calibrate.time_offset = estimate;
  o.calibrate.lever_arm = estimate;
  o.calibrate.time_offset0 = tau0;
  o.calibrate.time_offset_prior = tau0;
  applyMountingCase(c, estimate, o);
  const std::vector<GnssEpoch> gnss = gnssOnImuTime(sim, tau0);
  const auto t0 = std::chrono::steady_clock::now();
  const smoother::BatchResult r =
      smoother::runBatch(sim.imu_measured, gnss, driveStart(sim), initialCovariance(o.noise), o);
  CalibrationOutcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (trajectory != nullptr) {
    smoother::emitBatchOutput(r, [trajectory](const ins::FullState& s, const ekf::StateMatrix&) {
      trajectory->push_back(s.nav);
    });
  }
  if (!estimate) {
    out.ok = r.stats.failure.empty();
    return out;
  }
  if (!r.stats.failure.empty() || !r.calibration || !r.calibration->covariance_ok) return out;
  const smoother::CalibrationResult& cal = *r.calibration;
  const Eigen::Vector3d lever_true = drive600(c.grade, c.seed).gnss.p_b_a_b;
  out.ok = true;
  out.estimate << cal.lever_arm_m, cal.time_offset_s;
  out.error << cal.lever_arm_m - lever_true, cal.time_offset_s - c.time_offset_s;
  out.sigma << cal.leverArmStd(), cal.timeOffsetStd();
  out.passes = r.stats.calibration_passes;
  if (c.mounting) {
    out.mounting_error = mountingError(c, cal.R_v_b);
    out.mounting_sigma = cal.mountingCovariance().diagonal().cwiseMax(0.0).cwiseSqrt();
  }
  return out;
}

// The filter with the calibration states (ekf/calibration_states.h) on the same case and
// prior as runCalibration: its estimate at the end of the drive (the smoothed estimate of
// a constant), and the NEES there of [position, velocity, attitude, lever arm, time offset]
// against the truth (13 dof) from the augmented covariance.
struct FilterCalibrationOutcome : CalibrationOutcome {
  double nees = 0.0;      // 13 dof
  double nees_nav = 0.0;  // position, velocity, attitude (9)
  double nees_cal = 0.0;  // lever arm, time offset (4)
  Eigen::Matrix<double, 13, 1> error13 = Eigen::Matrix<double, 13, 1>::Zero();
  Eigen::Matrix<double, 13, 1> sigma13 = Eigen::Matrix<double, 13, 1>::Zero();
};

inline FilterCalibrationOutcome runFilterCalibration(const sim::SimOutput& sim, const CalibrationCase& c,
                                                     double tau0, const Eigen::Vector3d& lever0, bool estimate = true,
                                                     std::vector<NavState>* trajectory = nullptr) {
  smoother::SmootherOptions so = smootherOptionsFor(c.grade, true);
  so.p_b_a_b = lever0;
  applyMountingCase(c, estimate, so);
  ekf::EkfOptions o = filterOptionsFor(so);
  o.calibrate.time_offset = estimate;
  o.calibrate.lever_arm = estimate;
  o.calibrate.mounting = so.calibrate.mounting;
  o.calibrate.time_offset_std = so.calibrate.time_offset_std;
  o.calibrate.lever_arm_std = so.calibrate.lever_arm_std;
  o.calibrate.mounting_std = so.calibrate.mounting_std;
  const std::vector<GnssEpoch> gnss = gnssOnImuTime(sim, tau0);
  const auto t0 = std::chrono::steady_clock::now();
  ekf::Ekf filter(driveStart(sim), initialCovariance(o.noise), o);
  struct Collect : ekf::FilterObserver {
    std::vector<NavState>* out = nullptr;
    void onOutput(const ekf::Ekf& e) override {
      if (out != nullptr) out->push_back(e.estimate().nav);
    }
  } collect;
  collect.out = trajectory;
  const ekf::FilterRunSummary summary = ekf::runFilter(sim.imu_measured, gnss, filter, collect);
  FilterCalibrationOutcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (summary.failed) return out;
  if (!estimate) {
    out.ok = true;
    return out;
  }
  const ekf::CalibrationValues cal = filter.calibration();
  const ekf::CalibrationLayout& layout = filter.calibrationLayout();
  const ekf::CalMatrix& P_cc = filter.calibrationCovariance();
  const Eigen::Vector3d lever_true = drive600(c.grade, c.seed).gnss.p_b_a_b;
  out.ok = true;
  out.estimate << cal.p_b_a_b, tau0 + cal.delta;
  out.error << cal.p_b_a_b - lever_true, tau0 + cal.delta - c.time_offset_s;
  out.sigma << P_cc.diagonal().segment<3>(layout.lever_arm).cwiseSqrt(), std::sqrt(P_cc(layout.time_offset, layout.time_offset));
  if (c.mounting) {
    out.mounting_error = mountingError(c, cal.R_v_b);
    out.mounting_sigma = P_cc.diagonal().segment<3>(layout.mounting).cwiseMax(0.0).cwiseSqrt();
  }
  // NEES at the end: the truth at the filter's last epoch.
  const auto truth = std::find_if(sim.truth.begin(), sim.truth.end(),
                                  [&](const NavState& n) { return n.t == filter.time(); });
  if (truth == sim.truth.end()) return out;
  ins::FullState true_state = filter.estimate();
  true_state.nav = *truth;
  Eigen::Matrix<double, 13, 1> e;
  // truth - estimate in both parts (true = estimate (+) dx; out.error is estimate - truth).
  e << ekf::stateDifference(true_state, filter.estimate()).head<ekf::kNavDim>(), -out.error;
  Eigen::Matrix<double, 13, 13> P;
  const Eigen::Matrix<double, ekf::kNavDim, 4> cross_nav =
      filter.calibrationCrossCovariance().topRows<ekf::kNavDim>();
  // Reorder the calibration block to [lever, time offset] as `error`.
  Eigen::Matrix<double, 4, 4> S = Eigen::Matrix<double, 4, 4>::Zero();
  const int order[4] = {layout.lever_arm, layout.lever_arm + 1, layout.lever_arm + 2, layout.time_offset};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) S(i, j) = P_cc(order[i], order[j]);
  }
  Eigen::Matrix<double, ekf::kNavDim, 4> X;
  for (int j = 0; j < 4; ++j) X.col(j) = cross_nav.col(order[j]);
  P << filter.covariance().topLeftCorner<ekf::kNavDim, ekf::kNavDim>(), X, X.transpose(), S;
  out.nees = e.dot(P.ldlt().solve(e));
  out.nees_nav = e.head<9>().dot(P.topLeftCorner<9, 9>().ldlt().solve(e.head<9>()));
  out.nees_cal = e.tail<4>().dot(S.ldlt().solve(e.tail<4>()));
  out.error13 = e;
  out.sigma13 = P.diagonal().cwiseSqrt();
  return out;
}

// The bridging score of the calibration drives: RMS over drive600's two 60 s outages of each
// outage's largest horizontal error [m].
inline double outageBridging(const std::vector<NavState>& est, const sim::SimOutput& sim) {
  const double a = maxHorizontalIn(est, sim, 200.0, 260.0), b = maxHorizontalIn(est, sim, 420.0, 480.0);
  return std::sqrt(0.5 * (a * a + b * b));
}

inline CalibrationOutcome runCalibration(const CalibrationCase& c) {
  const sim::SimOutput sim = calibrationDrive(c);
  return runCalibration(sim, c, 0.0, drive600(c.grade, c.seed).gnss.p_b_a_b + c.lever_error_m);
}

}  // namespace tandem::testing
