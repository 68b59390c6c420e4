#pragma once
// Shared by the preintegration and factor tests: a short noise-free drive with a
// fast banked turn (about 1 rad of heading in one second), and helpers that
// preintegrate its exact increments between two truth epochs. No GoogleTest
// here: the benchmarks (bench/smoother) use it without the test framework.
#include "tandem/core/units.h"
#include "tandem/preint/imu_residual.h"
#include "tandem/preint/preintegration.h"
#include "tandem/sim/segments.h"
#include "tandem/sim/simulator.h"

namespace tandem::testing {

inline const sim::SimOutput& agileDrive() {
  static const sim::SimOutput out = [] {
    using units::degToRad;
    sim::Scenario s;
    s.name = "agile";
    s.start = Timestamp::fromSeconds(86400.0);
    s.p0_llh = Eigen::Vector3d(degToRad(52.3), degToRad(4.9), 120.0);
    s.initial_yaw = degToRad(-60.0);
    s.imu_rate_hz = 200.0;
    s.segments = {sim::staticFor(2),
                  sim::accelerateTo(20, 4),
                  sim::climbTo(degToRad(4), 2),
                  sim::turn(degToRad(120), 2.5, degToRad(12)),
                  sim::cruise(3),
                  sim::climbTo(0.0, 2),
                  sim::turn(degToRad(-90), 3, degToRad(-8)),
                  sim::stop(6)};
    s.gnss.enabled = false;
    auto r = sim::simulate(s);
    TANDEM_ASSERT(r.ok(), "agileDrive: " + (r.ok() ? std::string() : r.error().message));
    return std::move(r).value();
  }();
  return out;
}

// Preintegrates log[a .. b-1], i.e. from truth[a] to truth[b] (truth[k] is at log[k-1].t).
inline preint::Preintegration preintegrate(const imu::ImuLog& log,
                                           const std::vector<NavState>& truth, std::size_t a,
                                           std::size_t b, const preint::SensorVector& sensors,
                                           const imu::ImuNoise& noise) {
  const imu::ImuSample* previous = a > 0 ? &log[a - 1] : nullptr;
  preint::Preintegration pre(truth[a].t, sensors, noise, previous);
  for (std::size_t k = a; k < b; ++k) pre.integrate(log[k]);
  return pre;
}

// Anisotropic noise so that a covariance in the wrong frame shows.
inline imu::ImuNoise anisotropicNoise() {
  imu::ImuNoise n;
  n.arw = Eigen::Vector3d(2e-3, 5e-4, 1e-3);  // rad/sqrt(s)
  n.vrw = Eigen::Vector3d(3e-3, 1e-2, 5e-3);  // m/s/sqrt(s)
  return n;
}

}  // namespace tandem::testing
