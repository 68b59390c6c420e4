// The Gaussian-sum yaw estimator and the alignment that uses it: heading from
// the data for any true heading, without assuming the body x axis points along
// the track, and an honest std (the true error inside 3 sigma).
#include <gtest/gtest.h>

#include <cmath>

#include "tandem/core/perturbation.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/imu/imu_model.h"
#include "tandem/ins/alignment.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"

namespace tandem::ins {
namespace {

using units::degToRad;
using units::radToDeg;

// A drive: optional static start, then speed changes and turns (1 Hz GNSS pos+vel).
sim::Scenario drive(double yaw_deg, std::uint64_t seed, std::optional<imu::ImuGrade> grade, double static_s) {
  sim::Scenario s;
  s.seed = seed;
  s.start = Timestamp::fromSeconds(1000.0);
  s.p0_llh = Eigen::Vector3d(degToRad(30.5), degToRad(114.3), 20.0);
  s.initial_yaw = degToRad(yaw_deg);
  s.imu_rate_hz = 100.0;
  if (static_s > 0.0) s.segments.push_back(sim::staticFor(static_s));
  s.segments.push_back(sim::accelerateTo(10, 8));
  s.segments.push_back(sim::cruise(5));
  s.segments.push_back(sim::turn(degToRad(90), 8, degToRad(2)));
  s.segments.push_back(sim::accelerateTo(15, 6));
  s.segments.push_back(sim::turn(degToRad(-60), 6, degToRad(-2)));
  s.segments.push_back(sim::cruise(20));
  s.gnss.rate_hz = 1.0;
  s.gnss.p_b_a_b = Eigen::Vector3d(1.0, 0.3, -1.2);
  s.gnss.pos_std_n = Eigen::Vector3d(0.02, 0.02, 0.05);
  s.gnss.vel_std_n = Eigen::Vector3d(0.05, 0.05, 0.1);
  if (grade) {
    s.imu_grade = grade;
    s.imu_errors = imu::errorModelPreset(*grade);
    s.imu_errors->gyro_misalignment_std = 0.0;
    s.imu_errors->accel_misalignment_std = 0.0;
  }
  return s;
}

const NavState& truthAt(const sim::SimOutput& o, Timestamp t) {
  for (const NavState& s : o.truth) {
    if (s.t == t) return s;
  }
  ADD_FAILURE() << "no truth at " << t.seconds();
  return o.truth.front();
}

struct Outcome {
  double yaw_error_deg = 0.0;
  double yaw_std_deg = 0.0;
  double tilt_error_deg = 0.0;
  double converge_s = 0.0;
  bool converged = false;
};

Outcome alignOn(const sim::Scenario& scenario) {
  auto sim = sim::simulate(scenario);
  EXPECT_TRUE(sim.ok()) << sim.error().message;
  const sim::SimOutput& o = sim.value();
  AlignmentOptions opt;
  opt.p_b_a_b = scenario.gnss.p_b_a_b;
  if (scenario.imu_grade) opt.gyro_bias_std = imu::initialSensorStd(imu::noisePreset(*scenario.imu_grade)).head<3>().maxCoeff();
  auto a = align(o.imu_measured, o.gnss, opt);
  EXPECT_TRUE(a.ok()) << a.error().message;
  Outcome out;
  const NavState& truth = truthAt(o, a.value().state.t);
  const Eigen::Vector3d rpy_true = eulerFromQuat(truth.q_n_b), rpy = eulerFromQuat(a.value().state.q_n_b);
  out.yaw_error_deg = radToDeg(wrapPi(rpy.z() - rpy_true.z()));
  out.tilt_error_deg = radToDeg((rpy - rpy_true).head<2>().cwiseAbs().maxCoeff());
  out.yaw_std_deg = radToDeg(*a.value().yaw_std);
  out.converged = a.value().heading_converged;
  out.converge_s = a.value().state.t.seconds() - scenario.start.seconds();
  return out;
}

TEST(YawGsf, NoiseFreeDriveAnyHeading) {
  for (int i = 0; i < 12; ++i) {
    const double yaw = -180.0 + 15.0 + 30.0 * i;  // 12 headings over (-180, 180]
    const Outcome r = alignOn(drive(yaw, 3, std::nullopt, 10.0));
    EXPECT_TRUE(r.converged) << yaw;
    EXPECT_LT(std::abs(r.yaw_error_deg), 3.0 * r.yaw_std_deg) << yaw;
    EXPECT_LT(r.yaw_std_deg, 5.0);
    EXPECT_LT(r.tilt_error_deg, 0.5) << yaw;
    std::printf("noise-free yaw %7.1f: error %6.2f deg, std %5.2f, tilt %5.2f, at %5.1f s\n", yaw, r.yaw_error_deg,
                r.yaw_std_deg, r.tilt_error_deg, r.converge_s);
  }
}

TEST(YawGsf, MemsAndConsumerAnyHeadingStaticOrMovingStart) {
  int inside = 0, total = 0;
  for (imu::ImuGrade grade : {imu::ImuGrade::kAutomotive, imu::ImuGrade::kConsumer}) {
    for (double static_s : {30.0, 0.0}) {
      for (int i = 0; i < 12; ++i) {
        const double yaw = -180.0 + 15.0 + 30.0 * i;
        const Outcome r = alignOn(drive(yaw, 100 + i, grade, static_s));
        ++total;
        if (r.converged && std::abs(r.yaw_error_deg) < 3.0 * r.yaw_std_deg) ++inside;
        EXPECT_TRUE(r.converged) << yaw;
        std::printf("grade %d static %2.0f yaw %7.1f: error %6.2f deg, std %5.2f, tilt %5.2f, at %5.1f s\n",
                    static_cast<int>(grade), static_s, yaw, r.yaw_error_deg, r.yaw_std_deg, r.tilt_error_deg,
                    r.converge_s);
      }
    }
  }
  // 3 sigma holds 99.7 % of a Gaussian: allow one miss in 48.
  EXPECT_GE(inside, total - 1);
}

// A car on a highway (comma_highway's case): a start in motion at 25 m/s, accelerations of 0.1-0.2 m/s^2
// only, a consumer gyro. The velocity alone leaves the heading unobserved; with the NHC in every
// hypothesis (AlignmentOptions::nhc, ekf.gsf_nhc) it converges for any heading, the error inside 3 sigma.
sim::Scenario highway(double yaw_deg, std::uint64_t seed) {
  sim::Scenario s = drive(yaw_deg, seed, imu::ImuGrade::kConsumer, 0.0);
  s.initial_speed = 25.0;
  s.segments = {sim::cruise(10), sim::accelerateTo(27.0, 15), sim::cruise(20), sim::accelerateTo(25.0, 20),
                sim::cruise(20)};
  s.gnss.rate_hz = 10.0;
  return s;
}

TEST(YawGsf, NonHolonomicConstraintGivesTheHeadingAtConstantSpeed) {
  int converged_without = 0, inside = 0;
  double latest_s = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double yaw = -180.0 + 15.0 + 30.0 * i;
    const sim::Scenario scenario = highway(yaw, 300 + i);
    auto sim = sim::simulate(scenario);
    ASSERT_TRUE(sim.ok()) << sim.error().message;
    const sim::SimOutput& o = sim.value();
    AlignmentOptions opt;
    opt.p_b_a_b = scenario.gnss.p_b_a_b;
    opt.gyro_bias_std = imu::initialSensorStd(imu::noisePreset(imu::ImuGrade::kConsumer)).head<3>().maxCoeff();
    auto plain = align(o.imu_measured, o.gnss, opt);
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    converged_without += plain.value().heading_converged ? 1 : 0;
    opt.nhc = true;
    auto a = align(o.imu_measured, o.gnss, opt);
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_TRUE(a.value().heading_converged) << yaw;
    const NavState& truth = truthAt(o, a.value().state.t);
    const double error = radToDeg(wrapPi(eulerFromQuat(a.value().state.q_n_b).z() - eulerFromQuat(truth.q_n_b).z()));
    const double std_deg = radToDeg(*a.value().yaw_std);
    inside += std::abs(error) < 3.0 * std_deg ? 1 : 0;
    latest_s = std::max(latest_s, a.value().state.t.seconds() - scenario.start.seconds());
    std::printf("highway yaw %7.1f: without NHC %s; with: error %6.2f deg, std %5.2f, at %5.1f s\n", yaw,
                plain.value().heading_converged ? "converged" : "not observed", error, std_deg,
                a.value().state.t.seconds() - scenario.start.seconds());
  }
  EXPECT_GE(inside, 11);      // 3 sigma: one miss in 12 allowed
  EXPECT_LT(latest_s, 30.0);  // within the first 30 s of an 85 s drive
  std::printf("without the NHC %d of 12 converged\n", converged_without);
}

TEST(YawGsf, StaticLogRunsWithAWideHeadingStdInsteadOfFailing) {
  sim::Scenario s = drive(40.0, 5, imu::ImuGrade::kAutomotive, 60.0);
  s.segments = {sim::staticFor(60.0)};
  auto sim = sim::simulate(s);
  ASSERT_TRUE(sim.ok());
  AlignmentOptions opt;
  auto a = align(sim.value().imu_measured, sim.value().gnss, opt);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_FALSE(a.value().heading_converged);
  EXPECT_GT(radToDeg(*a.value().yaw_std), 60.0);
  EXPECT_NE(a.value().method.find("NOT observed"), std::string::npos);
}

}  // namespace
}  // namespace tandem::ins
