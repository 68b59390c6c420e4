#pragma once
// Simulated drives shared by the filter tests: 600 s land-vehicle drives with
// 1 Hz GNSS (position and velocity) and two 60 s outages, as in the peers' studies.
#include <string>

#include "tandem/core/units.h"
#include "tandem/ekf/ekf.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"

namespace tandem::testing {

inline sim::Scenario drive600(imu::ImuGrade grade, std::uint64_t seed, bool with_outages = true) {
  using units::degToRad;
  sim::Scenario s;
  s.name = "drive600";
  s.seed = seed;
  s.start = Timestamp::fromSeconds(345600.0);
  s.p0_llh = Eigen::Vector3d(degToRad(30.53), degToRad(114.35), 25.0);
  s.initial_yaw = degToRad(35.0);
  s.imu_rate_hz = 200.0;
  s.segments = {sim::staticFor(20), sim::accelerateTo(12, 10)};
  for (int lap = 0; lap < 4; ++lap) {
    s.segments.push_back(sim::cruise(30));
    s.segments.push_back(sim::turn(degToRad(90), 8, degToRad(2)));
    s.segments.push_back(sim::accelerateTo(18, 6));
    s.segments.push_back(sim::cruise(25));
    s.segments.push_back(sim::climbTo(degToRad(2), 5));
    s.segments.push_back(sim::cruise(10));
    s.segments.push_back(sim::climbTo(0.0, 5));
    s.segments.push_back(sim::turn(degToRad(-90), 8, degToRad(-2)));
    s.segments.push_back(sim::accelerateTo(12, 6));
    s.segments.push_back(sim::turn(degToRad(180), 12, degToRad(2.5)));
  }
  s.segments.push_back(sim::cruise(40));
  s.segments.push_back(sim::turn(degToRad(-90), 8, degToRad(-2)));
  s.segments.push_back(sim::cruise(52));
  s.segments.push_back(sim::stop(8));
  s.segments.push_back(sim::staticFor(2));  // 600 s in all
  imu::ImuErrorModel errors = imu::errorModelPreset(grade);
  // The filter models biases and scale factors, not axis misalignment.
  errors.gyro_misalignment_std = 0.0;
  errors.accel_misalignment_std = 0.0;
  s.imu_errors = errors;
  s.imu_grade = grade;
  s.gnss.rate_hz = 1.0;
  s.gnss.p_b_a_b = Eigen::Vector3d(1.72, 0.30, -1.49);  // the lever arm of data/scenarios/drive_mems.yaml
  s.gnss.pos_std_n = Eigen::Vector3d(0.02, 0.02, 0.05);
  s.gnss.vel_std_n = Eigen::Vector3d(0.01, 0.01, 0.02);
  if (with_outages) s.gnss.outages = {{200.0, 260.0}, {420.0, 480.0}};
  return s;
}

// 120 s: a short drive with a turn and a climb (for agreement tests).
inline sim::Scenario drive120(imu::ImuGrade grade, std::uint64_t seed) {
  using units::degToRad;
  sim::Scenario s = drive600(grade, seed, false);
  s.segments = {sim::staticFor(10), sim::accelerateTo(12, 10), sim::cruise(20),
                sim::turn(degToRad(90), 8, degToRad(2)), sim::accelerateTo(18, 6), sim::climbTo(degToRad(2), 5),
                sim::cruise(15), sim::climbTo(0.0, 5), sim::turn(degToRad(-120), 10, degToRad(-2)),
                sim::cruise(21), sim::stop(8), sim::staticFor(2)};
  return s;
}

// The drive tests' prior: 0.1/0.1/0.2 m, 0.05 m/s, 0.2/0.2/1 deg, and the sensors' prior std.
inline ekf::StateMatrix initialCovariance(const imu::ImuNoise& noise) {
  return ekf::initialCovariance(Eigen::Vector3d(0.1, 0.1, 0.2), Eigen::Vector3d::Constant(0.05),
                                Eigen::Vector3d(0.2, 0.2, 1.0) * units::kDegToRad, noise);
}

// Filter start: the truth perturbed by its initial std (deterministic offsets).
inline ins::FullState perturbedStart(const NavState& truth, const Eigen::Vector3d& pos_off,
                                       const Eigen::Vector3d& att_off) {
  ins::FullState s;
  s.nav = truth;
  ekf::StateVector dx = ekf::StateVector::Zero();
  dx.segment<3>(ekf::kPos) = pos_off;
  dx.segment<3>(ekf::kAtt) = att_off;
  return ekf::applyCorrection(s, dx);
}

}  // namespace tandem::testing
