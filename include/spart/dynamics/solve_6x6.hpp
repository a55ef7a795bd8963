// spart/dynamics/solve_6x6.hpp - the 6x6 symmetric positive definite solve of the base
// (forward dynamics, floating-base inverse dynamics, H^-1), without Eigen's general-size LLT.
#pragma once

#include "spart/config.hpp"

namespace spart::detail {

/// A = L D L^T of a symmetric positive definite 6x6 A (L unit lower triangular): no square
/// roots, one division per column, loops with constant trip counts. Eigen's LLT, written for any
/// size, spends more at 6x6 on its blocking than on the arithmetic, and its square roots
/// lengthen the dependency chain.
template <class Scalar>
struct Factor6x6 {
  Matrix6<Scalar> L;   // strictly lower part used
  Matrix6<Scalar> LD;  // L(i, k) * d(k)
  Vector6<Scalar> inverse_pivot;
  bool positive = true;

  /// Reads only the lower triangle of A; `positive` is false when a pivot is not (A not
  /// positive definite, or NaN in it).
  SPART_ALWAYS_INLINE void factor(const Matrix6<Scalar>& A) noexcept {
    positive = true;
    for (int j = 0; j < 6; ++j) {
      Scalar d = A(j, j);
      for (int k = 0; k < j; ++k) d -= LD(j, k) * L(j, k);
      positive = positive && d > Scalar(0);  // false for NaN too
      inverse_pivot(j) = Scalar(1) / d;
      for (int i = j + 1; i < 6; ++i) {
        Scalar s = A(i, j);
        for (int k = 0; k < j; ++k) s -= LD(i, k) * L(j, k);
        LD(i, j) = s;
        L(i, j) = s * inverse_pivot(j);
      }
    }
  }

  /// x = A^-1 b.
  SPART_ALWAYS_INLINE void solve(const Vector6<Scalar>& b, Vector6<Scalar>& x) const noexcept {
    for (int i = 0; i < 6; ++i) {  // L y = b
      Scalar s = b(i);
      for (int k = 0; k < i; ++k) s -= L(i, k) * x(k);
      x(i) = s;
    }
    for (int i = 5; i >= 0; --i) {  // D L^T x = y
      Scalar s = x(i) * inverse_pivot(i);
      for (int k = i + 1; k < 6; ++k) s -= L(k, i) * x(k);
      x(i) = s;
    }
  }
};

/// x = A^-1 b for a symmetric positive definite 6x6 A (only its lower triangle is read).
/// Returns false when a pivot is not positive; x is then unreliable (NaN or infinite for a
/// zero pivot).
template <class Scalar>
bool solve_positive_definite_6x6(const Matrix6<Scalar>& A, const Vector6<Scalar>& b, Vector6<Scalar>& x) noexcept {
  Factor6x6<Scalar> f;
  f.factor(A);
  f.solve(b, x);
  return f.positive;
}

/// A^-1 for a symmetric positive definite 6x6 A (only its lower triangle is read), as
/// L^-T D^-1 L^-1 from one factorization: the unit lower triangular L^-1 by forward
/// substitution, then each entry on and below the diagonal as one sum, mirrored (exactly
/// symmetric). Returns false when a pivot is not positive.
template <class Scalar>
bool invert_positive_definite_6x6(const Matrix6<Scalar>& A, Matrix6<Scalar>& inverse) noexcept {
  Factor6x6<Scalar> f;
  f.factor(A);
  Matrix6<Scalar> M;  // L^-1 below the diagonal (unit diagonal implied)
  for (int j = 0; j < 6; ++j)
    for (int i = j + 1; i < 6; ++i) {
      Scalar s = -f.L(i, j);
      for (int k = j + 1; k < i; ++k) s -= f.L(i, k) * M(k, j);
      M(i, j) = s;
    }
  for (int j = 0; j < 6; ++j)
    for (int i = j; i < 6; ++i) {  // sum over k >= i of M(k, i) M(k, j) / d_k, M(k, k) = 1
      Scalar s = (i == j ? Scalar(1) : M(i, j)) * f.inverse_pivot(i);
      for (int k = i + 1; k < 6; ++k) s += M(k, i) * M(k, j) * f.inverse_pivot(k);
      inverse(i, j) = s;
      inverse(j, i) = s;
    }
  return f.positive;
}

}  // namespace spart::detail
