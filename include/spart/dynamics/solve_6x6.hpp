// spart/dynamics/solve_6x6.hpp - the 6x6 symmetric positive definite solve of the base
// (forward dynamics, floating-base inverse dynamics), without Eigen's general-size LLT.
#pragma once

#include "spart/config.hpp"

namespace spart::detail {

/// x = A^-1 b for a symmetric positive definite 6x6 A (only its lower triangle is read), by the
/// factorization A = L D L^T (L unit lower triangular): no square roots, one division per
/// column, loops with constant trip counts. Eigen's LLT, written for any size, spends more at
/// 6x6 on its blocking than on the arithmetic, and its square roots lengthen the dependency chain.
/// Returns false when a pivot is not positive (A not positive definite, or NaN in it); x is
/// then unreliable (NaN or infinite for a zero pivot).
template <class Scalar>
bool solve_positive_definite_6x6(const Matrix6<Scalar>& A, const Vector6<Scalar>& b, Vector6<Scalar>& x) noexcept {
  Matrix6<Scalar> L;    // strictly lower part used
  Matrix6<Scalar> LD;   // L(i, k) * d(k)
  Vector6<Scalar> inverse_pivot;
  bool positive = true;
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
  return positive;
}

}  // namespace spart::detail
