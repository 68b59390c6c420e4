#include "tandem/ekf/process_model.h"

#include <cmath>

#include "tandem/core/rotation.h"
#include "tandem/geodesy/earth.h"
#include "tandem/geodesy/gravity.h"

namespace tandem::ekf {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Derivatives of w_ie^n and w_en^n with respect to dr_n and dv_n (docs/ekf.md, eq. E4).
struct RateJacobians {
  Mat3 wie_r;  // d w_ie^n / d dr_n
  Mat3 wen_r;  // d w_en^n / d dr_n
  Mat3 wen_v;  // d w_en^n / d dv_n
};

// Latitude functions and radii, evaluated once per step.
struct LocalEarth {
  double s, c, t;  // sin, cos, tan of latitude
  double rm, rn;   // R_M + h, R_N + h
  double r_meridian, r_prime_vertical;
};

LocalEarth localEarth(const NavState& nav) {
  LocalEarth e;
  const double h = nav.p_llh.z();
  const geodesy::LatitudeTrig trig = geodesy::LatitudeTrig::of(nav.p_llh.x());
  e.s = trig.sin;
  e.c = trig.cos;
  e.t = e.s / e.c;
  const geodesy::Radii r = geodesy::radiiOfCurvature(trig);  // Groves eqs. 2.105-2.106
  e.r_prime_vertical = r.prime_vertical;
  e.r_meridian = r.meridian;
  e.rm = e.r_meridian + h;
  e.rn = e.r_prime_vertical + h;
  return e;
}

RateJacobians rateJacobians(const NavState& nav, const LocalEarth& e) {
  const double s = e.s, c = e.c, t = e.t, rm = e.rm, rn = e.rn;
  const double vn = nav.v_eb_n.x(), ve = nav.v_eb_n.y();
  const double w = geodesy::kEarthRate;
  RateJacobians j;
  j.wie_r.setZero();
  j.wie_r.col(0) = Vec3(-w * s, 0.0, -w * c) / rm;  // d lat = dr_N / (R_M + h)
  j.wen_r.setZero();
  j.wen_r.col(0) = Vec3(0.0, 0.0, -ve / (c * c * rn)) / rm;
  j.wen_r.col(2) = Vec3(ve / (rn * rn), -vn / (rm * rm), -ve * t / (rn * rn));  // d h = -dr_D
  j.wen_v.setZero();
  j.wen_v.col(0) = Vec3(0.0, -1.0 / rm, 0.0);
  j.wen_v.col(1) = Vec3(1.0 / rn, 0.0, -t / rn);
  return j;
}

// Phi = I + F dt over dt (docs/ekf.md eqs. E1-E4), written into tr block by block: F's navigation rows
// F_nn (9x9) and F_ns (9x12: velocity x (ba, sa), attitude x (bg, sg)) are not formed first. Each
// coefficient is (F coefficient) * dt, plus 1 on the diagonal, as I + F * dt gives it.
void fillPhi(const NavState& nav, const Vec3& w_ib_b, const Vec3& f_ib_b, double dt, const Mat3& C, Transition& tr) {
  const double h = nav.p_llh.z();
  const LocalEarth e = localEarth(nav);
  const double rm = e.rm, rn = e.rn, t = e.t;
  const Vec3& v = nav.v_eb_n;
  // The same rates as geodesy::earthRateNed / transportRateNed, from the shared trig.
  const Vec3 w_ie(geodesy::kEarthRate * e.c, 0.0, -geodesy::kEarthRate * e.s);
  const Vec3 w_en(v.y() / rn, -v.x() / rm, -v.y() * t / rn);
  const Vec3 f_n = C * f_ib_b;
  const RateJacobians j = rateJacobians(nav, e);
  // Somigliana normal gravity for the gradients in F (geodesy::somiglianaGravity):
  // dg/dh ~ -2g/R, dg_N/dh ~ -8.08e-9 sin 2L.
  const double sin_2lat = 2.0 * e.s * e.c;
  const geodesy::SomiglianaGravity somigliana = geodesy::somiglianaGravity(e.s, e.c);
  const double g = somigliana.g;
  const double dg_dlat = somigliana.dg_dlat;
  const geodesy::Radii r{e.r_meridian, e.r_prime_vertical};
  auto& P = tr.phi_nn;
  const auto block = [&](int row, int col, const Mat3& F) {
    P.block<3, 3>(row, col) = F * dt;
    if (row == col) P.block<3, 3>(row, col).diagonal().array() += 1.0;
  };
  // Position (eq. E1): d/dt of the curvilinear NED error.
  Mat3 F_rr;
  F_rr << -v.z() / rm, 0.0, v.x() / rm,                  //
      v.y() * t / rm, -(v.z() / rn + v.x() * t / rm), v.y() / rn,  //
      0.0, 0.0, 0.0;
  block(kPos, kPos, F_rr);
  block(kPos, kVel, Mat3::Identity());
  P.block<3, 3>(kPos, kAtt).setZero();
  // Velocity (eq. E2).
  Mat3 dg_dr = Mat3::Zero();
  dg_dr(2, 0) = dg_dlat / rm;                                             // d lat = dr_N / (R_M + h)
  dg_dr(2, 2) = 2.0 * g / (std::sqrt(r.meridian * r.prime_vertical) + h);  // g_D grows as h drops
  dg_dr(0, 2) = 8.08e-9 * sin_2lat;                                        // g_N ~ -8.08e-9 h sin 2L
  block(kVel, kPos, skew(v) * (2.0 * j.wie_r + j.wen_r) + dg_dr);
  block(kVel, kVel, -skew(Vec3(2.0 * w_ie + w_en)) + skew(v) * j.wen_v);
  block(kVel, kAtt, -skew(f_n));
  // Attitude (eq. E3).
  block(kAtt, kPos, -(j.wie_r + j.wen_r));
  block(kAtt, kVel, -j.wen_v);
  block(kAtt, kAtt, -skew(Vec3(w_ie + w_en)));
  // Phi_ns = F_ns dt: its four non-zero blocks; the rest stays zero.
  auto& S = tr.phi_ns;
  S.setZero();
  S.block<3, 3>(kVel, kBa - kBg) = -C * dt;
  S.block<3, 3>(kVel, kSa - kBg) = (-C * f_ib_b.asDiagonal()) * dt;
  S.block<3, 3>(kAtt, 0) = -C * dt;
  S.block<3, 3>(kAtt, kSg - kBg) = (-C * w_ib_b.asDiagonal()) * dt;
}

}  // namespace

Transition discreteTransition(const NavState& nav, const Vec3& w_ib_b, const Vec3& f_ib_b, double dt,
                              const imu::ImuNoise& noise) {
  Transition tr;
  discreteTransition(nav, w_ib_b, f_ib_b, dt, noise, tr);
  return tr;
}

void discreteTransition(const NavState& nav, const Vec3& w_ib_b, const Vec3& f_ib_b, double dt,
                        const imu::ImuNoise& noise, Transition& tr) {
  const Mat3 C = nav.q_n_b.toRotationMatrix();
  fillPhi(nav, w_ib_b, f_ib_b, dt, C, tr);
  // The left-out coefficients are literal zeros times dt, and the velocity rows' east-position column
  // skew(v) times a zero column (rateJacobians): exact zeros unless v or dt is not finite.
  tr.structure_exact = nav.v_eb_n.allFinite() && std::isfinite(dt);
  const double decay = std::exp(-dt / noise.corr_time);
  tr.lambda.setConstant(decay);
  tr.q_nn.setZero();
  tr.q_nn.block<3, 3>(kVel, kVel) = C * noise.vrw.cwiseAbs2().asDiagonal() * C.transpose() * dt;
  tr.q_nn.block<3, 3>(kAtt, kAtt) = C * noise.arw.cwiseAbs2().asDiagonal() * C.transpose() * dt;
  const double gm = 1.0 - decay * decay;
  tr.q_ss << noise.gyro_bias_std.cwiseAbs2() * gm, noise.accel_bias_std.cwiseAbs2() * gm,
      noise.gyro_scale_std.cwiseAbs2() * gm, noise.accel_scale_std.cwiseAbs2() * gm;
}

StateMatrix Transition::densePhi() const {
  StateMatrix phi = StateMatrix::Zero();
  phi.topLeftCorner<kNavDim, kNavDim>() = phi_nn;
  phi.topRightCorner<kNavDim, kSensorDim>() = phi_ns;
  phi.bottomRightCorner<kSensorDim, kSensorDim>() = lambda.asDiagonal();
  return phi;
}

StateMatrix Transition::denseQ() const {
  StateMatrix q = StateMatrix::Zero();
  q.topLeftCorner<kNavDim, kNavDim>() = q_nn;
  q.bottomRightCorner<kSensorDim, kSensorDim>() = q_ss.asDiagonal();
  return q;
}

namespace {

using Mat9 = Eigen::Matrix<double, kNavDim, kNavDim>;
using Mat9x12 = Eigen::Matrix<double, kNavDim, kSensorDim>;
using Mat12 = Eigen::Matrix<double, kSensorDim, kSensorDim>;

// X Ps for a 9-column X (Ps = phi_ns: velocity rows x (ba, sa), attitude rows x (bg, sg)).
template <typename Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, kSensorDim> timesPs(const Transition& tr,
                                                                     const Eigen::MatrixBase<Derived>& X) {
  const auto ps = [&](int row, int col) { return tr.phi_ns.block<3, 3>(row, col); };
  Eigen::Matrix<double, Derived::RowsAtCompileTime, kSensorDim> out;
  out.template middleCols<3>(0) = X.template middleCols<3>(kAtt).lazyProduct(ps(kAtt, 0));
  out.template middleCols<3>(kBa - kBg) = X.template middleCols<3>(kVel).lazyProduct(ps(kVel, kBa - kBg));
  out.template middleCols<3>(kSg - kBg) = X.template middleCols<3>(kAtt).lazyProduct(ps(kAtt, kSg - kBg));
  out.template middleCols<3>(kSa - kBg) = X.template middleCols<3>(kVel).lazyProduct(ps(kVel, kSa - kBg));
  return out;
}

// Products of the factor rows (kFactorRows x n) with Pn, Ps and Q, column by column as sums of
// scaled columns (whole SIMD packets, the running sum held in registers), skipping what Pn's
// position rows [I + F_rr dt, I dt, 0] (docs/ekf.md eq. E1) leave out: the position-attitude block
// is zero, the position-velocity block diagonal (~1/5 of the multiply-adds).
using FactorNav = Eigen::Matrix<double, kFactorRows, kNavDim>;
using FactorColumn = Eigen::Matrix<double, kFactorRows, 1>;

// The first row of the Ps block feeding sensor column c, and the row (velocity or attitude) block.
int psRowBlock(int c) { return (c < kBa - kBg || (c >= kSg - kBg && c < kSa - kBg)) ? kAtt : kVel; }

// sum += X.col(k0 + i) * w(i) for i < 3.
template <typename Derived, typename Weights>
void addThree(FactorColumn& sum, const Eigen::MatrixBase<Derived>& X, int k0, const Weights& w) {
  for (int i = 0; i < 3; ++i) sum += X.col(k0 + i) * w(i);
}

// X Phi_nn^T.
template <typename Derived>
void timesPhiNnT(const Transition& tr, const Eigen::MatrixBase<Derived>& X, FactorNav& out) {
  const auto& Pn = tr.phi_nn;
  for (int j = kPos; j < kPos + 3; ++j) {
    FactorColumn sum = X.col(kVel + j - kPos) * Pn(j, kVel + j - kPos);
    addThree(sum, X, kPos, Pn.row(j).template segment<3>(kPos));
    out.col(j) = sum;
  }
  for (int j = kVel; j < kNavDim; ++j) {
    FactorColumn sum = X.col(0) * Pn(j, 0);
    for (int k = 1; k < kNavDim; ++k) sum += X.col(k) * Pn(j, k);
    out.col(j) = sum;
  }
}

}  // namespace

void timesPhiNnTranspose(const Transition& tr, const FactorNavRows& X, FactorNavRows& out) { timesPhiNnT(tr, X, out); }

bool hasPhiNnPositionStructure(const Transition& tr) {
  const auto pv = tr.phi_nn.block<3, 3>(kPos, kVel);
  const Eigen::Matrix3d pv_off_diagonal = pv - Eigen::Matrix3d(pv.diagonal().asDiagonal());
  return tr.phi_nn.block<3, 3>(kPos, kAtt).isZero(0.0) && pv_off_diagonal.isZero(0.0);
}

StateVector backpropagateAdjoint(const Transition& tr, const StateVector& lambda) {
  StateVector out;
  out.head<kNavDim>() = tr.phi_nn.transpose() * lambda.head<kNavDim>();
  out.tail<kSensorDim>() = timesPs(tr, lambda.head<kNavDim>().transpose()).transpose() +
                           tr.lambda.cwiseProduct(lambda.tail<kSensorDim>());
  return out;
}

void backpropagateInformation(const Transition& tr, StateMatrix& Lambda) {
  // Lambda = [X Y; Y^T Z]; Phi = [Pn Ps; 0 L]:
  //   X' = Pn^T X Pn,  T = X Ps + Y L,  Y' = Pn^T T,  Z' = Ps^T T + L Y^T Ps + L Z L.
  const Mat9 X = Lambda.topLeftCorner<kNavDim, kNavDim>();
  const Mat9x12 Y = Lambda.topRightCorner<kNavDim, kSensorDim>();
  const Mat12 Z = Lambda.bottomRightCorner<kSensorDim, kSensorDim>();
  const Mat9x12 T = timesPs(tr, X) + Y * tr.lambda.asDiagonal();
  Mat9 X_new = tr.phi_nn.transpose().lazyProduct(Mat9(X.lazyProduct(tr.phi_nn)));
  X_new = 0.5 * (X_new + X_new.transpose()).eval();
  const Mat9x12 Y_new = tr.phi_nn.transpose().lazyProduct(T);
  const Mat12 YtPs = timesPs(tr, Eigen::Matrix<double, kSensorDim, kNavDim>(Y.transpose()));
  Mat12 Z_new = timesPs(tr, Eigen::Matrix<double, kSensorDim, kNavDim>(T.transpose())).transpose() +
                tr.lambda.asDiagonal() * YtPs + tr.lambda.asDiagonal() * Z * tr.lambda.asDiagonal();
  Z_new = 0.5 * (Z_new + Z_new.transpose()).eval();
  Lambda.topLeftCorner<kNavDim, kNavDim>() = X_new;
  Lambda.topRightCorner<kNavDim, kSensorDim>() = Y_new;
  Lambda.bottomLeftCorner<kSensorDim, kNavDim>() = Y_new.transpose();
  Lambda.bottomRightCorner<kSensorDim, kSensorDim>() = Z_new;
}

void backpropagateFactor(const Transition& tr, const FactorRows& Nt_after, FactorRows& Nt) {
  // Nt' [Pn Ps; 0 L] = [Nt'_n Pn, Nt'_n Ps + Nt'_s L].
  const auto& Pn = tr.phi_nn;
  for (int j = 0; j < kNavDim; ++j) {
    const int k0 = j < kVel ? 0 : kVel;  // rows of Pn that feed column j (the position rows: see above)
    FactorColumn sum = Nt_after.col(k0) * Pn(k0, j);
    for (int k = k0 + 1; k < kNavDim; ++k) sum += Nt_after.col(k) * Pn(k, j);
    if (j >= kVel && j < kAtt) sum += Nt_after.col(j - kVel) * Pn(j - kVel, j);
    Nt.col(j) = sum;
  }
  for (int c = 0; c < kSensorDim; ++c) {
    const int r = psRowBlock(c);
    FactorColumn sum = Nt_after.col(kNavDim + c) * tr.lambda[c];
    addThree(sum, Nt_after, r, tr.phi_ns.col(c).segment<3>(r));
    Nt.col(kNavDim + c) = sum;
  }
}

void propagateCovarianceFactor(const Transition& tr, const FactorRows& Mt, const FactorRows& Nt_after,
                               FactorRows& Mt_after) {
  // Mt Phi^T + Nt' Q with Phi^T = [Pn^T 0; Ps^T L], Q = [Q_nn 0; 0 diag(q_ss)]: the navigation columns
  // Mt_n Pn^T + Mt_s Ps^T + Nt'_n Q_nn (Q_nn has the velocity and attitude blocks only), the sensor
  // columns Mt_s L + Nt'_s diag(q_ss).
  const auto& Pn = tr.phi_nn;
  for (int j = kPos; j < kPos + 3; ++j) {
    FactorColumn sum = Mt.col(kVel + j - kPos) * Pn(j, kVel + j - kPos);
    addThree(sum, Mt, kPos, Pn.row(j).segment<3>(kPos));
    Mt_after.col(j) = sum;
  }
  for (int j = kVel; j < kNavDim; ++j) {
    const int r = j < kAtt ? kVel : kAtt;
    FactorColumn sum = Mt.col(0) * Pn(j, 0);
    for (int k = 1; k < kNavDim; ++k) sum += Mt.col(k) * Pn(j, k);
    // Ps row j: (ba, sa) for velocity rows, (bg, sg) for attitude rows.
    const int first = r == kVel ? kBa : kBg, second = r == kVel ? kSa : kSg;
    addThree(sum, Mt, first, tr.phi_ns.row(j).segment<3>(first - kBg));
    addThree(sum, Mt, second, tr.phi_ns.row(j).segment<3>(second - kBg));
    addThree(sum, Nt_after, r, tr.q_nn.row(j).segment<3>(r));
    Mt_after.col(j) = sum;
  }
  Mt_after.rightCols<kSensorDim>() =
      Mt.rightCols<kSensorDim>() * tr.lambda.asDiagonal() + Nt_after.rightCols<kSensorDim>() * tr.q_ss.asDiagonal();
}

StateVector propagateError(const Transition& tr, const StateVector& dx) {
  StateVector out;
  out.head<kNavDim>() = tr.phi_nn * dx.head<kNavDim>() + tr.phi_ns * dx.tail<kSensorDim>();
  out.tail<kSensorDim>() = tr.lambda.cwiseProduct(dx.tail<kSensorDim>());
  return out;
}

}  // namespace tandem::ekf
