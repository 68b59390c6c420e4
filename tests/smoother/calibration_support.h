#pragma once
// Simulated self-calibration cases (issue 12) for the batch: a drive whose GNSS
// stamps run late by a known time offset d (each epoch stamped t + d: the
// estimated imu.time_offset_s is then d, core/antenna_model.h) and whose
// configured lever arm is off by up to 2 m. No GoogleTest here.
#include <cmath>
#include <cstdint>
#include <vector>

#include "smoother_support.h"
#include <chrono>
#include "tandem/smoother/batch.h"

namespace tandem::testing {

struct CalibrationCase {
  imu::ImuGrade grade = imu::ImuGrade::kAutomotive;
  std::uint64_t seed = 1;
  double time_offset_s = 0.0;                             // true d
  Eigen::Vector3d lever_error_m = Eigen::Vector3d::Zero();  // configured - true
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

struct CalibrationOutcome {
  bool ok = false;
  Eigen::Vector4d error = Eigen::Vector4d::Zero();  // lever x, y, z [m], time offset [s]: estimate - truth
  Eigen::Vector4d sigma = Eigen::Vector4d::Zero();
  Eigen::Vector4d estimate = Eigen::Vector4d::Zero();
  int passes = 0;
  double seconds = 0.0;
};

inline sim::SimOutput calibrationDrive(const CalibrationCase& c) {
  auto r = sim::simulate(drive600(c.grade, c.seed));
  TANDEM_ASSERT(r.ok(), "calibrationDrive");
  sim::SimOutput sim = std::move(r).value();
  const std::int64_t d_ns = std::llround(c.time_offset_s * 1e9);
  for (GnssEpoch& e : sim.gnss) e.t = e.t.plusNanoseconds(d_ns);  // stamps run late by d
  return sim;
}

// One batch with calibrate on, from (time offset tau0, lever arm lever0). A config's
// imu.time_offset_s shifts the IMU stamps by tau0; here the GNSS epochs move by -tau0
// instead (the same IMU time axis, and the start stays at a sample boundary).
inline CalibrationOutcome runCalibration(const sim::SimOutput& sim, const CalibrationCase& c,
                                         double tau0, const Eigen::Vector3d& lever0) {
  smoother::SmootherOptions o = smootherOptionsFor(c.grade, true);
  o.p_b_a_b = lever0;
  o.calibrate.time_offset = true;
  o.calibrate.lever_arm = true;
  o.calibrate.time_offset0 = tau0;
  o.calibrate.time_offset_prior = tau0;
  std::vector<GnssEpoch> gnss = sim.gnss;
  const std::int64_t tau0_ns = std::llround(tau0 * 1e9);
  for (GnssEpoch& e : gnss) e.t = e.t.plusNanoseconds(-tau0_ns);
  const auto t0 = std::chrono::steady_clock::now();
  const smoother::BatchResult r =
      smoother::runBatch(sim.imu_measured, gnss, driveStart(sim), initialCovariance(o.noise), o);
  CalibrationOutcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.stats.failure.empty() || !r.calibration || !r.calibration->covariance_ok) return out;
  const smoother::CalibrationResult& cal = *r.calibration;
  const Eigen::Vector3d lever_true = drive600(c.grade, c.seed).gnss.p_b_a_b;
  out.ok = true;
  out.estimate << cal.lever_arm_m, cal.time_offset_s;
  out.error << cal.lever_arm_m - lever_true, cal.time_offset_s - c.time_offset_s;
  out.sigma << cal.leverArmStd(), cal.timeOffsetStd();
  out.passes = r.stats.calibration_passes;
  return out;
}

inline CalibrationOutcome runCalibration(const CalibrationCase& c) {
  const sim::SimOutput sim = calibrationDrive(c);
  return runCalibration(sim, c, 0.0, drive600(c.grade, c.seed).gnss.p_b_a_b + c.lever_error_m);
}

}  // namespace tandem::testing
