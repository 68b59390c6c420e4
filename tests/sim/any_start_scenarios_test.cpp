// The committed scenarios for any-start estimators (data/scenarios/pedestrian.yaml,
// drive_mounted_90.yaml, drive_mounted_135.yaml, static_start_consumer.yaml):
// each is simulated and the properties its header claims are checked from the
// outputs. Independent checks: the GNSS antenna velocity against a five-point
// derivative of the antenna position built from the truth attitude and the lever
// arm, and the truth heading minus the track heading against the mounting yaw.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <unordered_map>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/geodesy/earth.h"
#include "tandem/config/scenario_config.h"
#include "tandem/sim/simulator.h"

namespace tandem::sim {
namespace {

using units::degToRad;
using units::kPi;
using units::radToDeg;

Scenario load(const std::string& name) {
  auto s = config::loadScenario(std::string(TANDEM_SOURCE_DIR) + "/data/scenarios/" + name);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s.value();
}

// The same scenario with exact GNSS (the IMU noise stream is separate, so the
// IMU errors do not change).
SimOutput simulateWithExactGnss(Scenario s) {
  s.gnss.pos_std_n.setZero();
  s.gnss.vel_std_n.setZero();
  s.gnss.outlier_probability = 0.0;
  return simulate(s).value();
}

double seconds(const SimOutput& out, std::size_t k) {
  return static_cast<double>(out.truth[k].t.ns() - out.truth.front().t.ns()) * 1e-9;
}

double horizontalSpeed(const NavState& s) { return s.v_eb_n.head<2>().norm(); }

double trackYaw(const NavState& s) { return std::atan2(s.v_eb_n.y(), s.v_eb_n.x()); }

// Truth yaw minus the track yaw, wrapped [rad].
double yawOffset(const NavState& s) { return wrapPi(eulerFromQuat(s.q_n_b).z() - trackYaw(s)); }

// max |v_gnss - d/dt (antenna position)| over the GNSS epochs [m/s]: the antenna at
// r_e + R_e_n R_n_b l from the truth at the IMU epochs, differentiated with the
// five-point stencil (truncation h^4/30 times the fifth derivative).
double antennaVelocityMismatch(const Scenario& s, const SimOutput& out) {
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t k = 0; k < out.truth.size(); ++k) index[out.truth[k].t.ns()] = k;
  const auto antenna_e = [&](std::size_t k) {
    const NavState& x = out.truth[k];
    return Eigen::Vector3d(geodesy::llhToEcef(x.p_llh) +
                           geodesy::rotationEcefFromNed(x.p_llh.x(), x.p_llh.y()) *
                               (x.q_n_b * s.gnss.p_b_a_b));
  };
  const double h = 1.0 / s.imu_rate_hz;
  double worst = 0.0;
  std::size_t checked = 0;
  for (const GnssEpoch& e : out.gnss) {
    const auto it = index.find(e.t.ns());
    EXPECT_NE(it, index.end()) << "a GNSS epoch between IMU epochs";
    if (it == index.end()) continue;
    const std::size_t k = it->second;
    if (k < 2 || k + 2 >= out.truth.size()) continue;
    const Eigen::Vector3d v_e =
        (antenna_e(k - 2) - 8.0 * antenna_e(k - 1) + 8.0 * antenna_e(k + 1) - antenna_e(k + 2)) /
        (12.0 * h);
    const Eigen::Vector3d v_n =
        geodesy::rotationEcefFromNed(e.p_llh.x(), e.p_llh.y()).transpose() * v_e;
    worst = std::max(worst, (v_n - e.v_n).norm());
    ++checked;
  }
  EXPECT_GT(checked, 100u);
  return worst;
}

// |DFT| of x (sampled at rate_hz) at f [Hz].
double amplitudeAt(const std::vector<double>& x, double rate_hz, double f) {
  std::complex<double> sum = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sum += x[k] * std::polar(1.0, -2.0 * kPi * f * static_cast<double>(k) / rate_hz);
  }
  return 2.0 * std::abs(sum) / static_cast<double>(x.size());
}

// The frequency in [0.25, 10] Hz (0.05 Hz grid) where x has the largest amplitude.
double dominantFrequency(const std::vector<double>& x, double rate_hz) {
  double best_f = 0.0, best = -1.0;
  for (double f = 0.25; f <= 10.0 + 1e-9; f += 0.05) {
    const double a = amplitudeAt(x, rate_hz, f);
    if (a > best) best = a, best_f = f;
  }
  return best_f;
}

TEST(AnyStartScenarios, PedestrianWalksSwaysAndStepsAsItsHeaderSays) {
  const Scenario s = load("pedestrian.yaml");
  EXPECT_EQ(s.imu_rate_hz, 100.0);
  EXPECT_EQ(s.gnss.rate_hz, 4.0);
  ASSERT_TRUE(s.mounting);
  const SimOutput out = simulateWithExactGnss(s);
  EXPECT_NEAR(seconds(out, out.truth.size() - 1), 303.0, 1e-9);

  // 0-5 s: standing still (no steps, no sway): the truth does not change.
  double offset_min = 1e9, offset_max = -1e9, speed_min = 1e9, speed_max = 0.0;
  double worst_offset = 0.0;
  for (std::size_t k = 0; k < out.truth.size(); ++k) {
    const double t = seconds(out, k);
    const NavState& x = out.truth[k];
    if (t <= 5.0) {
      EXPECT_EQ(x.v_eb_n, Eigen::Vector3d::Zero()) << t;
      EXPECT_EQ(x.q_n_b.coeffs(), out.truth.front().q_n_b.coeffs()) << t;
      continue;
    }
    if (t < 8.0 || t > 298.0) continue;  // starting, stopping
    const double speed = horizontalSpeed(x);
    speed_min = std::min(speed_min, speed);
    speed_max = std::max(speed_max, speed);
    // Device yaw offset = 30 deg + sway 10 deg (s / 1.3) sin(2 pi t / 12), up to the
    // yaw vibration (1 deg at 1.3 m/s) and the second-order roll/pitch coupling.
    const double offset = yawOffset(x);
    const double expected = degToRad(30.0 + 10.0 * speed / 1.3 * std::sin(2.0 * kPi * t / 12.0));
    worst_offset = std::max(worst_offset, std::abs(wrapPi(offset - expected)));
    offset_min = std::min(offset_min, offset);
    offset_max = std::max(offset_max, offset);
  }
  std::printf("[pedestrian] speed %.3f-%.3f m/s, yaw offset %.1f-%.1f deg, |offset - model| %.2f deg\n",
              speed_min, speed_max, radToDeg(offset_min), radToDeg(offset_max),
              radToDeg(worst_offset));
  EXPECT_GE(speed_min, 1.0 - 1e-9);
  EXPECT_LE(speed_max, 1.5 + 1e-9);
  EXPECT_LT(worst_offset, degToRad(1.5));
  EXPECT_GT(radToDeg(offset_min), 17.0);
  EXPECT_LT(radToDeg(offset_min), 22.0);
  EXPECT_GT(radToDeg(offset_max), 38.0);
  EXPECT_LT(radToDeg(offset_max), 43.0);

  // 8-28 s, a straight walk at 1.3 m/s: 2 Hz steps in the measured specific force and
  // rates, and a 3 cm vertical oscillation of the truth.
  std::vector<double> f_down, w_roll;
  double h_min = 1e9, h_max = -1e9;
  for (std::size_t k = 0; k < out.imu_measured.size(); ++k) {
    const double t = seconds(out, k + 1);
    if (t <= 8.0 || t > 28.0) continue;
    const imu::ImuSample& m = out.imu_measured[k];
    f_down.push_back(m.dv_b.z() / m.dt);
    w_roll.push_back(m.dtheta_b.x() / m.dt);
    h_min = std::min(h_min, out.truth[k + 1].p_llh.z());
    h_max = std::max(h_max, out.truth[k + 1].p_llh.z());
  }
  EXPECT_NEAR(dominantFrequency(f_down, s.imu_rate_hz), 2.0, 0.026);
  EXPECT_NEAR(dominantFrequency(w_roll, s.imu_rate_hz), 2.0, 0.026);
  EXPECT_NEAR(0.5 * (h_max - h_min), 0.03, 1e-3);

  const double mismatch = antennaVelocityMismatch(s, out);
  std::printf("[pedestrian] GNSS velocity vs d/dt antenna position: %.2e m/s\n", mismatch);
  EXPECT_LT(mismatch, 1e-4);
  // Two 15 s outages at 4 Hz: 120 epochs fewer than 303 s x 4 Hz + 1.
  EXPECT_EQ(out.gnss.size(), 303u * 4u + 1u - 2u * 60u);
}

// Vehicle (track) frame vs IMU: the drives never bank and climb together, so the
// heading offset is the mounting yaw to second order in the small angles: exact at
// 90 deg (the IMU x axis is the vehicle's y, which pitch leaves level and roll only
// shortens), 0.039 deg at 135 deg from the 3 deg bank of the 180 deg turn.
void expectMountedDrive(const std::string& file, double mounting_yaw_deg) {
  const Scenario s = load(file);
  ASSERT_TRUE(s.mounting);
  EXPECT_EQ(s.mounting->rpy, Eigen::Vector3d(0.0, 0.0, degToRad(mounting_yaw_deg)));
  EXPECT_EQ(s.imu_grade, imu::ImuGrade::kAutomotive);
  const SimOutput out = simulateWithExactGnss(s);
  double worst = 0.0;
  for (const NavState& x : out.truth) {
    if (horizontalSpeed(x) < 0.5) continue;
    worst = std::max(worst, std::abs(wrapPi(yawOffset(x) - degToRad(mounting_yaw_deg))));
  }
  const double mismatch = antennaVelocityMismatch(s, out);
  std::printf("[%s] |yaw - track - mounting| %.2e deg, GNSS velocity vs d/dt antenna %.2e m/s\n",
              file.c_str(), radToDeg(worst), mismatch);
  EXPECT_LT(radToDeg(worst), 0.05);
  EXPECT_LT(mismatch, 1e-4);

  // The same drive and antenna as drive_mems.yaml: only the IMU frame differs.
  const SimOutput reference = simulateWithExactGnss(load("drive_mems.yaml"));
  ASSERT_EQ(reference.gnss.size(), out.gnss.size());
  double antenna = 0.0, velocity = 0.0;
  for (std::size_t j = 0; j < out.gnss.size(); ++j) {
    antenna = std::max(antenna,
                       geodesy::nedFromLlhDelta(reference.gnss[j].p_llh, out.gnss[j].p_llh).norm());
    velocity = std::max(velocity, (reference.gnss[j].v_n - out.gnss[j].v_n).norm());
  }
  EXPECT_LT(antenna, 1e-4);  // the lever arm is given to 0.1 mm
  EXPECT_LT(velocity, 1e-4);
  EXPECT_EQ(out.truth.back().p_llh, reference.truth.back().p_llh);
}

TEST(AnyStartScenarios, DriveMounted90HasTheImuAt90DegYaw) {
  expectMountedDrive("drive_mounted_90.yaml", 90.0);
}

TEST(AnyStartScenarios, DriveMounted135HasTheImuAt135DegYaw) {
  expectMountedDrive("drive_mounted_135.yaml", 135.0);
}

TEST(AnyStartScenarios, StaticStartConsumerDriftsThirtyDegreesInTheStaticMinute) {
  const Scenario s = load("static_start_consumer.yaml");
  EXPECT_EQ(s.imu_grade, imu::ImuGrade::kConsumer);
  const SimOutput out = simulateWithExactGnss(s);
  // The turn-on bias is exact; the instability adds a little.
  const Eigen::Vector3d b0 = out.errors.gyro_bias.front() / units::kDegPerHourToRadPerSec;
  EXPECT_NEAR(b0.x(), 600.0, 50.0);
  EXPECT_NEAR(b0.y(), -900.0, 50.0);
  EXPECT_NEAR(b0.z(), 1800.0, 50.0);
  // Over the static minute (vehicle level, IMU z down): the gyro error integrates to
  // a heading drift of ~30 deg; the vehicle does not move.
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < out.imu_measured.size(); ++k) {
    if (seconds(out, k + 1) > 60.0) break;
    drift += out.imu_measured[k].dtheta_b - out.imu_true[k].dtheta_b;
    EXPECT_EQ(out.truth[k + 1].v_eb_n, Eigen::Vector3d::Zero());
  }
  std::printf("[static_start_consumer] gyro error over the static minute: %.2f %.2f %.2f deg\n",
              radToDeg(drift.x()), radToDeg(drift.y()), radToDeg(drift.z()));
  EXPECT_NEAR(radToDeg(drift.z()), 30.0, 1.5);
  const double mismatch = antennaVelocityMismatch(s, out);
  EXPECT_LT(mismatch, 1e-4);
}

}  // namespace
}  // namespace tandem::sim
