// P <- Phi P Phi^T + Q for the 21-state error (process_model.h), by the nonzero coefficients of Phi's
// navigation rows.
//
// With P = [A B; B^T D], Phi = [U; 0 L] (U = [Phi_nn Phi_ns], the 9 navigation rows; L diagonal) and
// W = U P (9 x 21):
//   A' = W U^T + Q_nn,  B' = W_s L (W_s: W's 12 sensor columns),  D' = L D L + diag(q_ss).
// Row i of W is sum_k U(i, k) P.col(k) (P is symmetric: its columns are its rows), column j of
// W U^T is sum_k U(j, k) W.col(k), both over U's nonzeros only: 87 of 189 for every
// discreteTransition (docs/ekf.md eqs. E1-E4: the east position error enters no other row, dr_D' is
// dv_D, the attitude rows see one velocity each, Phi_ns has four 3x3 blocks). Each sum is one loop over
// the column's rows with a fold over the compile-time columns, so it runs in registers on whole SIMD
// packets. Any other Phi takes the same sums over its nonzeros found at run time. Skipping exact zeros
// changes no sum (for finite P); the terms are added in ascending k either way. P must be symmetric
// (the filter keeps it so).
#include <Eigen/Core>
#include <utility>

#include "tandem/ekf/process_model.h"

namespace tandem::ekf {
namespace {

using Mat9x21 = Eigen::Matrix<double, kNavDim, kStateDim>;
using Mat21x9 = Eigen::Matrix<double, kStateDim, kNavDim>;
template <int... K>
using Columns = std::integer_sequence<int, K...>;

// U(i, k): Phi's navigation row i.
double u(const Transition& tr, int i, int k) { return k < kNavDim ? tr.phi_nn(i, k) : tr.phi_ns(i, k - kNavDim); }

// On x86-64 the row products are also compiled for AVX, chosen at load time when the CPU has it:
// twice the doubles per instruction, the same sums (each element's products and additions in the
// same order, rounded one by one: AVX without FMA changes no result).
// (Not under ThreadSanitizer: the clones' resolver runs while the dynamic loader relocates, before
// TSan's runtime is up, and its instrumented code crashes there.)
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define TANDEM_AVX_CLONES __attribute__((target_clones("avx", "default")))
#else
#define TANDEM_AVX_CLONES
#endif

// out[0 .. rows of X) = sum over k in K of U(i, k) X.col(k), ascending k (one loop over the
// contiguous columns: the compiler keeps the sum in registers and uses whole SIMD packets).
template <typename X, int... K>
TANDEM_AVX_CLONES void rowTimes(const Transition& tr, int i, const X& x, Columns<K...>, double* out) {
  constexpr int kRows = X::RowsAtCompileTime;
  const double* const data = x.data();
  for (int r = 0; r < kRows; ++r) out[r] = (... + (u(tr, i, K) * data[K * kRows + r]));
}

// The nonzero columns of U's rows for every discreteTransition (the structure above).
using PosNorth = Columns<kPos, kPos + 2, kVel>;
using PosEast = Columns<kPos, kPos + 1, kPos + 2, kVel + 1>;
using PosDown = Columns<kPos + 2, kVel + 2>;
using VelRow = Columns<kPos, kPos + 2, kVel, kVel + 1, kVel + 2, kAtt, kAtt + 1, kAtt + 2, kBa, kBa + 1, kBa + 2, kSa,
                       kSa + 1, kSa + 2>;
template <int kVelColumn>
using AttRow = Columns<kPos, kPos + 2, kVelColumn, kAtt, kAtt + 1, kAtt + 2, kBg, kBg + 1, kBg + 2, kSg, kSg + 1,
                       kSg + 2>;

template <typename X>
void structuredRowTimes(const Transition& tr, int i, const X& x, double* out) {
  switch (i) {
    case kPos: return rowTimes(tr, i, x, PosNorth{}, out);
    case kPos + 1: return rowTimes(tr, i, x, PosEast{}, out);
    case kPos + 2: return rowTimes(tr, i, x, PosDown{}, out);
    case kAtt: return rowTimes(tr, i, x, AttRow<kVel + 1>{}, out);  // d w_en / d vE
    case kAtt + 1: return rowTimes(tr, i, x, AttRow<kVel>{}, out);  // d w_en / d vN
    case kAtt + 2: return rowTimes(tr, i, x, AttRow<kVel + 1>{}, out);
    default: return rowTimes(tr, i, x, VelRow{}, out);
  }
}

// 1 where the structure above has a zero.
Mat9x21 structuralZeros() {
  Mat9x21 ones = Mat9x21::Ones();
  Transition marker;
  marker.phi_nn = ones.leftCols<kNavDim>();
  marker.phi_ns = ones.rightCols<kSensorDim>();
  const StateMatrix identity = StateMatrix::Identity();
  Mat21x9 kept;
  for (int i = 0; i < kNavDim; ++i) structuredRowTimes(marker, i, identity, kept.col(i).data());
  // kept(i, k) = 1 exactly where row i keeps column k (a sum of unit vectors).
  return Mat9x21::Ones() - kept.transpose();
}


// The same sums over the nonzeros of any U.
template <typename X>
void generalRowTimes(const Transition& tr, int i, const X& x, double* out) {
  using Column = Eigen::Matrix<double, X::RowsAtCompileTime, 1>;
  Column sum = Column::Zero();
  for (int k = 0; k < kStateDim; ++k) {
    if (u(tr, i, k) != 0.0) sum += u(tr, i, k) * x.col(k);
  }
  Eigen::Map<Column> result(out);
  result = sum;
}

template <bool kStructured>
void propagate(const Transition& tr, StateMatrix& P) {
  const auto times = [&](int i, const auto& x, double* out) {
    if constexpr (kStructured) {
      structuredRowTimes(tr, i, x, out);
    } else {
      generalRowTimes(tr, i, x, out);
    }
  };
  Mat9x21 W;
  Eigen::Matrix<double, kSensorDim, kNavDim> Bt_new;  // B'^T = L W_s^T
  for (int i = 0; i < kNavDim; ++i) {
    Eigen::Matrix<double, kStateDim, 1> w_i;  // row i of W
    times(i, P, w_i.data());
    W.row(i) = w_i.transpose();
    Bt_new.col(i) = tr.lambda.cwiseProduct(w_i.tail<kSensorDim>());
  }
  Eigen::Matrix<double, kNavDim, kNavDim> A_new;
  for (int j = 0; j < kNavDim; ++j) times(j, W, A_new.col(j).data());
  A_new += tr.q_nn;
  // W is complete: P's old blocks are no longer read. D' = L D L + diag(q_ss) in place.
  for (int c = 0; c < kSensorDim; ++c) {
    auto d = P.col(kNavDim + c).tail<kSensorDim>();
    d = tr.lambda.cwiseProduct(d) * tr.lambda[c];
    d[c] += tr.q_ss[c];
  }
  P.topLeftCorner<kNavDim, kNavDim>() = 0.5 * (A_new + A_new.transpose());
  P.topRightCorner<kNavDim, kSensorDim>() = W.rightCols<kSensorDim>() * tr.lambda.asDiagonal();
  P.bottomLeftCorner<kSensorDim, kNavDim>() = Bt_new;
}

}  // namespace

bool Transition::hasStructure() const {
  static const Mat9x21 zeros = structuralZeros();
  // A sum of magnitudes: zero only when every masked coefficient is (NaN and inf are not).
  return phi_nn.cwiseProduct(zeros.leftCols<kNavDim>()).cwiseAbs().sum() +
             phi_ns.cwiseProduct(zeros.rightCols<kSensorDim>()).cwiseAbs().sum() ==
         0.0;
}

void propagateCovariance(const Transition& tr, StateMatrix& P) {
  if (tr.structure_exact || tr.hasStructure()) {
    propagate<true>(tr, P);
  } else {
    propagate<false>(tr, P);
  }
}

}  // namespace tandem::ekf
