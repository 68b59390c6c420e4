// The zero-velocity / zero-rate factors: GradientChecker, zero at a static truth,
// one model with the filter's static update (ekf::staticMeasurement), and the
// interval factor equal to the node factor at the truth.
#include <gtest/gtest.h>

#include <cstdio>

#include "../preint/preint_support.h"
#include "factor_test_support.h"
#include "tandem/ekf/gnss_measurement.h"
#include "tandem/ins/measurement_options.h"
#include "tandem/factors/manifolds.h"
#include "tandem/factors/zero_motion_factor.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"
#include "tandem/imu/imu_model.h"

namespace tandem::factors {
namespace {

using testing::agileDrive;
using testing::checkGradients;
using testing::Node;
using testing::nodeFrom;
using testing::perturbed;
using testing::someSensors;

const NavStateManifold kNav;
using Residual6 = Eigen::Matrix<double, 6, 1>;

ZeroMotion zeroMotionAt(const NavState& nav, const Eigen::Vector3d& w_raw_b, double zupt_std, double zaru_std) {
  ZeroMotion m;
  m.w_raw_b = w_raw_b;
  m.w_ie_n = geodesy::earthRateNed(nav.p_llh.x());
  m.zupt_std = zupt_std;
  m.zaru_std = zaru_std;
  return m;
}

TEST(ZeroMotionFactor, GradientCheckerAndZeroAtAStaticTruth) {
  const sim::SimOutput& sim = agileDrive();
  const preint::SensorVector s = someSensors();
  // Away from the truth, with a rate well above the Earth rate; a small zaru_std weights the attitude rows.
  for (const double zaru_std : {1e-4, 1e-6}) {
    Node n = nodeFrom(perturbed(sim.truth[1800], 0.7), s);
    const ZeroMotionFactor f(zeroMotionAt(sim.truth[1800], Eigen::Vector3d(0.05, -0.1, 0.3), 0.02, zaru_std));
    checkGradients(f, {&kNav, nullptr}, {n.nav, n.s.data()}, 1e-6, "ZeroMotionFactor");
  }
  // Static: no velocity and the raw rate = (1 + s_g) C^T w_ie + b_g.
  NavState rest = sim.truth[1800];
  rest.v_eb_n.setZero();
  const Eigen::Vector3d w_ie = geodesy::earthRateNed(rest.p_llh.x());
  const Eigen::Vector3d w_raw =
      (Eigen::Vector3d::Ones() + s.segment<3>(preint::kGyroScale)).cwiseProduct(rest.q_n_b.conjugate() * w_ie) +
      s.segment<3>(preint::kGyroBias);
  Node n = nodeFrom(rest, s);
  const double* params[2] = {n.nav, n.s.data()};
  Residual6 e;
  ZeroMotionFactor(zeroMotionAt(rest, w_raw, 0.02, 1e-5)).Evaluate(params, e.data(), nullptr);
  EXPECT_LT(e.norm(), 1e-9);
}

// One model: the factor's residual is the filter's static measurement (ekf::staticMeasurement, the
// one 6-dim update of Ekf::updateStatic) whitened by the same R, e = -U z with U^T U = R^-1; and its
// tangent Jacobian is U H (exactly, for s_g = 0: the filter's H has no 1 / (1 + s_g)).
TEST(ZeroMotionFactor, IsTheFiltersMeasurementWhitened) {
  const sim::SimOutput& sim = agileDrive();
  const imu::ImuNoise noise = imu::noisePreset(imu::ImuGrade::kAutomotive);
  preint::SensorVector s = someSensors();
  s.segment<3>(preint::kGyroScale).setZero();
  const NavState nav = perturbed(sim.truth[1800], 0.7);
  Node n = nodeFrom(nav, s);
  const Eigen::Vector3d w_raw(1e-4, -2e-4, 3e-4);
  const double window = 0.8;
  const double zaru_std = ins::zeroRateStd(0.0, noise, window);
  const ZeroMotion zm = zeroMotionAt(factors::navFromBlock(n.nav), w_raw, 0.02, zaru_std);
  const double* params[2] = {n.nav, n.s.data()};
  Residual6 e;
  Eigen::Matrix<double, 6, kNavAmbient, Eigen::RowMajor> J_amb;
  Eigen::Matrix<double, 6, kSensorDim, Eigen::RowMajor> J_s;
  double* jac[2] = {J_amb.data(), J_s.data()};
  ZeroMotionFactor(zm).Evaluate(params, e.data(), jac);
  const Eigen::Vector3d w = preint::compensateRate(w_raw, s).w;  // the filter's compensated window mean
  const ekf::Measurement m = ekf::staticMeasurement(factors::navFromBlock(n.nav), w, 0.02, zaru_std);
  Eigen::Matrix<double, 6, 6> U = Eigen::Matrix<double, 6, 6>::Zero();
  U.diagonal() << Eigen::Vector3d::Constant(1.0 / 0.02), Eigen::Vector3d::Constant(1.0 / zaru_std);
  EXPECT_LT((U.transpose() * U * m.R - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-9);
  const Residual6 h = -m.z;
  EXPECT_LT((e - U * h).norm(), 1e-12 * (1.0 + e.norm())) << e.transpose() << "\n" << (U * h).transpose();
  Eigen::Matrix<double, 6, kNavTangent, Eigen::RowMajor> J_nav;
  kNav.RightMultiplyByPlusJacobian(n.nav, 6, J_amb.data(), J_nav.data());
  Eigen::Matrix<double, 6, ekf::kStateDim> J;
  J << J_nav, J_s;
  const Eigen::Matrix<double, 6, ekf::kStateDim> UH = U * m.H;
  EXPECT_LT((J - UH).norm(), 1e-9 * UH.norm()) << "factor:\n" << J << "\nfilter U H:\n" << UH;
}

TEST(IntervalZeroMotionFactor, GradientCheckerAndEqualToTheNodeFactorAtTheTruth) {
  const sim::SimOutput& sim = agileDrive();
  const imu::ImuNoise noise = imu::noisePreset(imu::ImuGrade::kAutomotive);
  for (const auto& [a, b] : {std::pair<std::size_t, std::size_t>{1700, 1900}, {600, 800}}) {
    const Eigen::Vector3d llh = sim.truth[a].p_llh;
    const Eigen::Vector3d g_n = geodesy::normalGravityNed(llh.x(), llh.z());
    const Eigen::Vector3d w_raw(0.05, -0.1, 0.3);
    // Exact increments about zero sensor errors: at the truth the interval factor's velocity rows are the
    // node factor's rotated into body axes (same norm), its rate rows the node factor's.
    const preint::Preintegration exact =
        testing::preintegrate(sim.imu_true, sim.truth, a, b, preint::SensorVector::Zero(), noise);
    const IntervalZeroMotionFactor f(exact, g_n, zeroMotionAt(sim.truth[a], w_raw, 0.1, 1e-5));
    Node i = nodeFrom(sim.truth[a], preint::SensorVector::Zero());
    Node j = nodeFrom(sim.truth[b], preint::SensorVector::Zero());
    const double* pi[2] = {i.nav, i.s.data()};
    const double* pj[2] = {j.nav, j.s.data()};
    Residual6 e_interval, e_node;
    f.Evaluate(pi, e_interval.data(), nullptr);
    ZeroMotionFactor(zeroMotionAt(sim.truth[b], w_raw, 0.1, 1e-5)).Evaluate(pj, e_node.data(), nullptr);
    const Eigen::Vector3d v_b = sim.truth[b].q_n_b.conjugate() * (0.1 * e_node.head<3>());
    std::printf("IntervalZeroMotionFactor %zu -> %zu: |v_b - v_b,node| = %.2e m/s, rate rows %.2e (in 1e-5 rad/s)\n",
                a, b, (0.1 * e_interval.head<3>() - v_b).norm(), (e_interval.tail<3>() - e_node.tail<3>()).norm());
    EXPECT_LT((0.1 * e_interval.head<3>() - v_b).norm(), 3e-4) << a << " -> " << b;
    EXPECT_LT((e_interval.tail<3>() - e_node.tail<3>()).norm(), 1e-3) << a << " -> " << b;
    // Away from the truth and from the linearization point, both rows weighted.
    const preint::Preintegration pre = testing::preintegrate(sim.imu_true, sim.truth, a, b, someSensors(), noise);
    Node x = nodeFrom(perturbed(sim.truth[a], 0.7), someSensors() * 1.7);
    for (const double zaru_std : {1e-4, 1e-6}) {
      const IntervalZeroMotionFactor g(pre, g_n, zeroMotionAt(sim.truth[a], w_raw, 0.02, zaru_std));
      checkGradients(g, {&kNav, nullptr}, {x.nav, x.s.data()}, 1e-6, "IntervalZeroMotionFactor");
    }
  }
}

}  // namespace
}  // namespace tandem::factors
