// The error model against the mechanization itself: propagate a nominal and a
// perturbed state through ins::Strapdown and compare the difference with Phi dx
// (central differences through the same (+) as the filter).
#include "tandem/ekf/process_model.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/ekf/ekf.h"
#include "tandem/ins/strapdown.h"

namespace tandem::ekf {
namespace {

using units::degToRad;

// L L^T with standard normal L (seeded): a full symmetric positive definite matrix.
StateMatrix randomCovariance(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  StateMatrix L;
  for (int i = 0; i < kStateDim; ++i)
    for (int j = 0; j < kStateDim; ++j) L(i, j) = normal(rng);
  return L * L.transpose();
}

FullState nominalState(double lat_deg) {
  FullState s;
  s.nav.t = Timestamp::fromSeconds(1000.0);
  s.nav.p_llh = Eigen::Vector3d(degToRad(lat_deg), degToRad(-114.0), 800.0);
  s.nav.v_eb_n = Eigen::Vector3d(15.0, -8.0, 0.4);
  s.nav.q_n_b = quatFromEuler(Eigen::Vector3d(degToRad(3.0), degToRad(-4.0), degToRad(150.0)));
  s.sensors.gyro_bias = Eigen::Vector3d(1e-4, -2e-4, 5e-5);
  s.sensors.accel_bias = Eigen::Vector3d(0.02, -0.01, 0.03);
  s.sensors.gyro_scale = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  s.sensors.accel_scale = Eigen::Vector3d(-1e-3, 2e-3, 1e-3);
  return s;
}

imu::ImuSample rawSample(Timestamp t_end, double dt) {
  imu::ImuSample s;
  s.t = t_end;
  s.dt = dt;
  s.dtheta_b = Eigen::Vector3d(0.02, -0.03, 0.15) * dt;  // a turning, bumping vehicle
  s.dv_b = Eigen::Vector3d(0.8, 1.5, -9.7) * dt;
  return s;
}

// Propagates `state` over n raw samples with its own sensor compensation.
FullState propagate(FullState state, int n, double dt) {
  ins::Strapdown mech(state.nav);
  const auto step_ns = static_cast<std::int64_t>(std::llround(dt * 1e9));
  for (int k = 0; k < n; ++k) {
    const imu::ImuSample raw = rawSample(state.nav.t.plusNanoseconds(step_ns), dt);
    mech.update(compensate(raw, state.sensors));
    state.nav = mech.state();
  }
  return state;
}

StateMatrix accumulatedPhi(FullState state, int n, double dt, const imu::ImuNoise& noise) {
  StateMatrix phi = StateMatrix::Identity();
  ins::Strapdown mech(state.nav);
  const auto step_ns = static_cast<std::int64_t>(std::llround(dt * 1e9));
  for (int k = 0; k < n; ++k) {
    const imu::ImuSample s = compensate(rawSample(state.nav.t.plusNanoseconds(step_ns), dt), state.sensors);
    const Transition tr = discreteTransition(state.nav, s.dtheta_b / dt, s.dv_b / dt, dt, noise);
    phi = tr.densePhi() * phi;
    mech.update(s);
    state.nav = mech.state();
  }
  return phi;
}

TEST(ProcessModel, PhiMatchesMechanizationDifferences) {
  imu::ImuNoise noise;
  noise.corr_time = 1e12;  // the nominal sensor errors do not decay in this test
  // 1 s in 400 steps: the product of first-order Phi's differs from exp(F T) by
  // ~k(k-1)/(2n) in the k-th order chains (bias -> attitude -> velocity -> position: 0.75 %).
  const double dt = 0.0025;
  const int n = 400;
  const double eps[7] = {2.0, 0.2, 2e-3, 2e-4, 2e-2, 2e-3, 2e-3};
  for (double lat_deg : {45.0, -33.0, 75.0}) {
    const FullState nominal = nominalState(lat_deg);
    const FullState nominal_end = propagate(nominal, n, dt);
    const StateMatrix phi = accumulatedPhi(nominal, n, dt, noise);
    for (int i = 0; i < kStateDim; ++i) {
      StateVector dx = StateVector::Zero();
      dx[i] = eps[i / 3];
      const StateVector plus = stateDifference(propagate(applyCorrection(nominal, dx), n, dt), nominal_end);
      const StateVector minus = stateDifference(propagate(applyCorrection(nominal, -dx), n, dt), nominal_end);
      const StateVector numeric = (plus - minus) / (2.0 * eps[i / 3]);
      const StateVector analytic = phi.col(i);
      // Compare per block, relative to the block's size in the numerical column.
      for (int b = 0; b < 7; ++b) {
        const double ref = numeric.segment<3>(3 * b).norm();
        const double err = (analytic.segment<3>(3 * b) - numeric.segment<3>(3 * b)).norm();
        // Linearization and discretization: 1e-2 relative; absolute floor: finite-difference round-off.
        EXPECT_LT(err, 1e-2 * ref + 1e-10)
            << "lat " << lat_deg << " column " << i << " block " << b << "\nanalytic "
            << analytic.segment<3>(3 * b).transpose() << "\nnumeric  " << numeric.segment<3>(3 * b).transpose();
      }
    }
  }
}

TEST(ProcessModel, BlockPropagationEqualsDenseProduct) {
  StateMatrix P = randomCovariance(11);
  const FullState s = nominalState(30.0);
  imu::ImuNoise noise;
  const Transition tr = discreteTransition(s.nav, Eigen::Vector3d(0.01, 0.02, 0.3), Eigen::Vector3d(1, 2, -9.8),
                                           0.005, noise);
  const StateMatrix dense = tr.densePhi() * P * tr.densePhi().transpose() + tr.denseQ();
  propagateCovariance(tr, P);
  EXPECT_LT((P - dense).norm(), 1e-12 * dense.norm());
  EXPECT_LT((P - P.transpose()).norm(), 1e-15 * dense.norm());
  StateVector x = StateVector::Ones();
  EXPECT_LT((propagateError(tr, x) - tr.densePhi() * x).norm(), 1e-13);
}

TEST(ProcessModel, CovariancePropagationOfAnyTransitionEqualsDenseProduct) {
  // A Phi without discreteTransition's zeros (dense navigation rows) takes the general path.
  StateMatrix P = randomCovariance(12);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal(0.0, 1.0);
  Transition tr;
  for (int i = 0; i < kNavDim; ++i) {
    for (int j = 0; j < kNavDim; ++j) tr.phi_nn(i, j) = (i == j ? 1.0 : 0.0) + 0.01 * normal(rng);
    for (int j = 0; j < kSensorDim; ++j) tr.phi_ns(i, j) = 0.01 * normal(rng);
  }
  tr.phi_nn(4, 7) = 0.0;  // an exact zero anywhere is skipped
  for (int j = 0; j < kSensorDim; ++j) tr.lambda[j] = 1.0 - 1e-4 * (j + 1);
  tr.q_nn = 1e-6 * Eigen::Matrix<double, kNavDim, kNavDim>::Identity();
  tr.q_ss.setConstant(1e-8);
  const StateMatrix dense = tr.densePhi() * P * tr.densePhi().transpose() + tr.denseQ();
  propagateCovariance(tr, P);
  EXPECT_LT((P - dense).norm(), 1e-12 * dense.norm());
  EXPECT_LT((P - P.transpose()).norm(), 1e-15 * dense.norm());
}

TEST(ProcessModel, DiscreteTransitionKnowsWhenItsStructureIsExact) {
  // structure_exact (set without looking at the coefficients) agrees with the coefficient check, at
  // ordinary and extreme finite states, and is false where a NaN or an infinity reaches Phi.
  std::mt19937_64 rng(29);
  std::normal_distribution<double> normal(0.0, 1.0);
  imu::ImuNoise noise;
  for (int i = 0; i < 2000; ++i) {
    FullState s = nominalState(0.0);
    const double scale = std::pow(10.0, (i % 7) * 50 - 100);  // 1e-100 .. 1e200 m/s
    s.nav.v_eb_n = scale * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    s.nav.p_llh.x() = (i % 5 == 0 ? 1.5707963 : 1.5) * std::tanh(normal(rng));  // up to ~90 deg
    s.nav.q_n_b = Eigen::Quaterniond(Eigen::Vector4d(normal(rng), normal(rng), normal(rng), normal(rng)).normalized());
    const Eigen::Vector3d w = 10.0 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d f = 100.0 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const double dt = std::pow(10.0, -1 - i % 4);
    const Transition tr = discreteTransition(s.nav, w, f, dt, noise);
    EXPECT_TRUE(tr.structure_exact) << i;
    if (tr.phi_nn.allFinite() && tr.phi_ns.allFinite()) {
      EXPECT_TRUE(tr.hasStructure()) << i;
    } else {
      // At 1e200 m/s Phi overflows: the coefficient check refuses any infinity (it multiplies every
      // coefficient by its mask), so the flag sends it down the structured path instead of the general
      // one. Both skip the same exact zeros: P is the same, coefficient by coefficient (NaN where NaN).
      Transition general = tr;
      general.structure_exact = false;
      ASSERT_FALSE(general.hasStructure());
      StateMatrix P_structured = randomCovariance(i), P_general = P_structured;
      propagateCovariance(tr, P_structured);
      propagateCovariance(general, P_general);
      for (int k = 0; k < P_general.size(); ++k) {
        const double a = P_structured.data()[k], b = P_general.data()[k];
        EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << i << " " << k << ": " << a << " vs " << b;
      }
    }
  }
  FullState s = nominalState(0.0);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    s.nav.v_eb_n = Eigen::Vector3d(1.0, bad, 0.0);
    const Transition tr = discreteTransition(s.nav, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.8), 0.005, noise);
    EXPECT_FALSE(tr.structure_exact);
    EXPECT_FALSE(tr.hasStructure());  // the general path then carries the NaN into P, as the dense product
  }
  Transition by_hand;
  EXPECT_FALSE(by_hand.structure_exact);
}

TEST(ProcessModel, BlockBackpropagationEqualsDenseProduct) {
  // The RTS pass's adjoint recursions: Phi^T lambda and Phi^T Lambda Phi.
  const FullState s = nominalState(3.0);
  imu::ImuNoise noise;
  const Transition tr = discreteTransition(s.nav, Eigen::Vector3d(0.01, 0.02, 0.3), Eigen::Vector3d(1, 2, -9.8),
                                           0.005, noise);
  const StateMatrix phi = tr.densePhi();
  const StateMatrix M = StateMatrix::Random();
  StateMatrix Lambda = M * M.transpose();
  const StateMatrix dense = phi.transpose() * Lambda * phi;
  backpropagateInformation(tr, Lambda);
  EXPECT_LT((Lambda - dense).norm(), 1e-13 * dense.norm());
  EXPECT_EQ((Lambda - Lambda.transpose()).norm(), 0.0);
  const StateVector lambda = StateVector::Random();
  EXPECT_LT((backpropagateAdjoint(tr, lambda) - phi.transpose() * lambda).norm(), 1e-13);
}

TEST(ProcessModel, FactorRecursionsEqualDenseProducts) {
  // The RTS pass's factored recursions (rts.h): Nt Phi, Mt Phi^T + Nt' Q and X Phi_nn^T, with the
  // block structure they skip (zero position-attitude block, diagonal position-velocity block).
  const FullState s = nominalState(47.0);
  imu::ImuNoise noise;
  FullState moving = s;  // moving: the transport-rate terms of F are non-zero
  moving.nav.v_eb_n = Eigen::Vector3d(12.0, -7.0, 0.4);
  const Transition tr = discreteTransition(moving.nav, Eigen::Vector3d(0.01, -0.02, 0.3),
                                           Eigen::Vector3d(0.5, -1.0, -9.8), 0.005, noise);
  EXPECT_TRUE(hasPhiNnPositionStructure(tr));
  Transition broken = tr;
  broken.phi_nn(kPos, kAtt + 1) = 1e-9;
  EXPECT_FALSE(hasPhiNnPositionStructure(broken));
  const StateMatrix phi = tr.densePhi();
  const FactorRows Nt_after = FactorRows::Random();
  const FactorRows Mt = FactorRows::Random();
  FactorRows Nt, Mt_after;
  backpropagateFactor(tr, Nt_after, Nt);
  const FactorRows Nt_dense = Nt_after * phi;
  EXPECT_LT((Nt - Nt_dense).norm(), 1e-14 * Nt_dense.norm());
  propagateCovarianceFactor(tr, Mt, Nt_after, Mt_after);
  const FactorRows Mt_dense = Mt * phi.transpose() + Nt_after * tr.denseQ();
  EXPECT_LT((Mt_after - Mt_dense).norm(), 1e-14 * Mt_dense.norm());
  const FactorNavRows X = FactorNavRows::Random();
  FactorNavRows XPt;
  timesPhiNnTranspose(tr, X, XPt);
  const FactorNavRows XPt_dense = X * tr.phi_nn.transpose();
  EXPECT_LT((XPt - XPt_dense).norm(), 1e-14 * XPt_dense.norm());
}

TEST(ProcessModel, GaussMarkovDiscretizationIsExact) {
  // sigma^2 stays constant in steady state: lambda^2 sigma^2 + q = sigma^2.
  imu::ImuNoise noise;
  noise.corr_time = 100.0;
  const Transition tr = discreteTransition(nominalState(10.0).nav, Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d(0, 0, -9.8), 0.01, noise);
  const double sigma_sq = noise.gyro_bias_std.x() * noise.gyro_bias_std.x();
  EXPECT_NEAR(tr.lambda[0] * tr.lambda[0] * sigma_sq + tr.q_ss[0], sigma_sq, 1e-20);
}

}  // namespace
}  // namespace tandem::ekf

namespace tandem::ekf {
namespace {

// The nominal sensor errors follow the Gauss-Markov mean, which is the prior (initial) value: a
// calibrated bias given as the initial state is kept, not pulled towards zero with e^{-t/tau}.
TEST(ProcessModel, NominalSensorErrorsRelaxTowardsThePriorMean) {
  FullState start;
  start.nav.p_llh = Eigen::Vector3d(units::degToRad(45.0), units::degToRad(7.0), 100.0);
  start.sensors.gyro_bias = Eigen::Vector3d(40.0, -20.0, 10.0) * units::kDegPerHourToRadPerSec;
  start.sensors.accel_scale = Eigen::Vector3d::Constant(1e-3);
  EkfOptions o;
  o.noise.corr_time = 600.0;
  Ekf filter(start, StateMatrix::Identity() * 1e-6, o);
  imu::ImuSample s;
  s.dt = 0.01;
  for (int k = 1; k <= 60000; ++k) {  // 600 s = one tau, nothing observed
    s.t = start.nav.t.plusNanoseconds(10'000'000LL * k);
    filter.propagate(s);
  }
  const FullState est = filter.estimate();
  EXPECT_LT((est.sensors.gyro_bias - start.sensors.gyro_bias).norm(), 1e-15);
  EXPECT_LT((est.sensors.accel_scale - start.sensors.accel_scale).norm(), 1e-15);
}

}  // namespace
}  // namespace tandem::ekf
