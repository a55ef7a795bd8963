// spart/config.hpp - sizes, storage and basic Eigen aliases shared by every header.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

/// Forces inlining of the few-flop helpers of the hot loops (cross products, 6-vector dots,
/// inertia times twist): called out of line, their results go through memory and come back
/// wider than they were written (a store-forwarding stall, see detail::assign_cross).
#define SPART_ALWAYS_INLINE EIGEN_ALWAYS_INLINE
/// Keeps a rarely taken branch (another shape of tree) out of the hot function's body.
#define SPART_NEVER_INLINE EIGEN_DONT_INLINE
/// Before a short loop meant for the vectorizer: GCC otherwise unrolls some (float's four
/// angles in sin_cos_each) before it looks at them.
#if defined(__GNUC__)
#define SPART_VECTORIZE_NOT_UNROLL _Pragma("GCC unroll 1")
#else
#define SPART_VECTORIZE_NOT_UNROLL
#endif

namespace spart {

/// Size tag: the number is known only at run time (host tools that load any model).
inline constexpr int Dynamic = Eigen::Dynamic;

/// n + k for compile-time sizes, Dynamic stays Dynamic.
constexpr int add_size(int n, int k) { return n == Dynamic ? Dynamic : n + k; }
/// 6 * n + k, the size of stacked twists (Dynamic stays Dynamic).
constexpr int twist_stack_size(int n, int k) { return n == Dynamic ? Dynamic : 6 * n + k; }

/// std::array for a size known at compile time, std::vector for Dynamic: one text
/// for both. A Dynamic array is sized once, when the model or workspace is built.
template <class T, int Size>
using Array = std::conditional_t<Size == Dynamic, std::vector<T>, std::array<T, static_cast<std::size_t>(Size == Dynamic ? 0 : Size)>>;

template <class Scalar> using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar> using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <class Scalar> using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <class Scalar> using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
template <class Scalar, int N> using VectorN = Eigen::Matrix<Scalar, N, 1>;
/// 6 x N block (manipulator Jacobian, joint-space columns).
template <class Scalar, int N> using Matrix6N = Eigen::Matrix<Scalar, 6, N>;

namespace detail {
/// The matrix or block type behind an output argument. Outputs are taken by forwarding
/// reference (a matrix, or a temporary block of one): a const reference, Eigen's usual idiom,
/// makes GCC warn (-Wmaybe-uninitialized) when a caller passes an uninitialized output.
template <class T>
using Plain = std::remove_cv_t<std::remove_reference_t<T>>;

/// A default for a size-N parameter vector: `value` everywhere for a fixed N; empty for
/// Dynamic (the user, or the constructor that knows the model, sizes it).
template <class Scalar, int N>
Eigen::Matrix<Scalar, N, 1> default_vector(Scalar value) {
  if constexpr (N == Dynamic) return Eigen::Matrix<Scalar, N, 1>();
  else return Eigen::Matrix<Scalar, N, 1>::Constant(value);
}

/// Whether x is finite, for any scalar type Eigen accepts (as Eigen's allFinite: x - x is 0
/// for a finite x and NaN otherwise; std::isfinite takes built-in types only).
template <class Scalar>
SPART_ALWAYS_INLINE bool is_finite(const Scalar& x) noexcept {
  const Scalar d = x - x;
  return d == d;
}

#ifdef EIGEN_VECTORIZE
inline constexpr bool vectorized = true;
#else
inline constexpr bool vectorized = false;
#endif

/// How dense_product writes its result.
enum class Product { assign, add, assign_negated };

/// One column of a dense_product over rows [r, r + Rows) and, in the same loop, the Rest rows
/// after them (both fixed, Rest possibly 0): sums of the column blocks of A scaled by B's
/// entries, held in registers, written once.
template <int Rows, int Rest, Product Mode, class DA, class DB, class DD>
SPART_ALWAYS_INLINE void product_rows(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, DD& dst, Eigen::Index r,
                                      Eigen::Index c) noexcept {
  using Scalar = typename DA::Scalar;
  Eigen::Matrix<Scalar, Rows, 1> sum = A.template block<Rows, 1>(r, 0) * B(0, c);
  Eigen::Matrix<Scalar, Rest == 0 ? 1 : Rest, 1> rest;
  if constexpr (Rest > 0) rest = A.template block<Rest, 1>(r + Rows, 0) * B(0, c);
  for (Eigen::Index k = 1; k < A.cols(); ++k) {
    const Scalar b = B(k, c);
    sum.noalias() += A.template block<Rows, 1>(r, k) * b;
    if constexpr (Rest > 0) rest.noalias() += A.template block<Rest, 1>(r + Rows, k) * b;
  }
  const auto write = [&dst, c](Eigen::Index row, const auto& value) {
    constexpr int size = std::decay_t<decltype(value)>::RowsAtCompileTime;
    if constexpr (Mode == Product::assign) dst.template block<size, 1>(row, c) = value;
    else if constexpr (Mode == Product::add) dst.template block<size, 1>(row, c) += value;
    else dst.template block<size, 1>(row, c) = -value;
  };
  write(r, sum);
  if constexpr (Rest > 0) write(r + Rows, rest);
}

/// product_rows over the last rows of a runtime-sized column, from r on: 8 + (rows - r - 8)
/// rows in one pass when 8 <= rows - r < 16, rows - r when fewer than 8.
template <Product Mode, class DA, class DB, class DD>
SPART_ALWAYS_INLINE void product_last_rows(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, DD& dst, Eigen::Index r,
                                           Eigen::Index c) noexcept {
  const Eigen::Index left = A.rows() - r;
  switch (left) {
    case 1: product_rows<1, 0, Mode>(A, B, dst, r, c); break;
    case 2: product_rows<2, 0, Mode>(A, B, dst, r, c); break;
    case 3: product_rows<3, 0, Mode>(A, B, dst, r, c); break;
    case 4: product_rows<4, 0, Mode>(A, B, dst, r, c); break;
    case 5: product_rows<5, 0, Mode>(A, B, dst, r, c); break;
    case 6: product_rows<6, 0, Mode>(A, B, dst, r, c); break;
    case 7: product_rows<7, 0, Mode>(A, B, dst, r, c); break;
    case 8: product_rows<8, 0, Mode>(A, B, dst, r, c); break;
    case 9: product_rows<8, 1, Mode>(A, B, dst, r, c); break;
    case 10: product_rows<8, 2, Mode>(A, B, dst, r, c); break;
    case 11: product_rows<8, 3, Mode>(A, B, dst, r, c); break;
    case 12: product_rows<8, 4, Mode>(A, B, dst, r, c); break;
    case 13: product_rows<8, 5, Mode>(A, B, dst, r, c); break;
    case 14: product_rows<8, 6, Mode>(A, B, dst, r, c); break;
    case 15: product_rows<8, 7, Mode>(A, B, dst, r, c); break;
    default: break;  // 0 rows left
  }
}

/// dst = A B (dst += A B, dst = -A B) for the dense (6 + n)-sized products of the derivatives and
/// the linearization. With SIMD, one column of dst at a time as a sum of A's columns scaled by
/// B's entries (vectorized down A's columns), accumulated in registers and stored once: at
/// fixed sizes from N >= MinColumns on, the whole column at once; at runtime sizes, in blocks
/// of 8 rows and one of the 1 to 15 left. Eigen's blocked product packs both operands first,
/// which at these sizes costs as much as the product itself (docs/performance.md, "Where the
/// derivatives' time goes"), takes its workspace from the heap for a large runtime-sized
/// model, and its code refers to malloc even for fixed sizes (a link error in an image without
/// a heap). Otherwise (no SIMD, Cortex-M, or small fixed sizes) the coefficient-based product.
/// An empty inner dimension (the joint columns of a model without joints) gives A B = 0.
template <int N, Product Mode, int MinColumns = 0, class DA, class DB, class DD>
void dense_product(const Eigen::MatrixBase<DA>& A, const Eigen::MatrixBase<DB>& B, DD&& dst) noexcept {
  eigen_assert(A.cols() == B.rows() && dst.rows() == A.rows() && dst.cols() == B.cols());
  constexpr bool by_columns = vectorized && (N == Dynamic || (N >= MinColumns && DA::RowsAtCompileTime != Dynamic));
  if (by_columns && A.cols() == 0) {  // product_rows reads A's first column
    if constexpr (Mode != Product::add) dst.setZero();
    return;
  }
  if constexpr (vectorized && N != Dynamic && N >= MinColumns && DA::RowsAtCompileTime != Dynamic) {
    for (Eigen::Index c = 0; c < B.cols(); ++c) product_rows<DA::RowsAtCompileTime, 0, Mode>(A, B, dst, 0, c);
  } else if constexpr (vectorized && N == Dynamic) {
    for (Eigen::Index c = 0; c < B.cols(); ++c) {
      Eigen::Index r = 0;
      for (; A.rows() - r >= 16; r += 8) product_rows<8, 0, Mode>(A, B, dst, r, c);
      product_last_rows<Mode>(A, B, dst, r, c);
    }
  } else {  // coefficient-based: each coefficient a dot product, negated as it is written
    if constexpr (Mode == Product::assign) dst.noalias() = A.lazyProduct(B);
    else if constexpr (Mode == Product::add) dst.noalias() += A.lazyProduct(B);
    else dst.noalias() = -A.lazyProduct(B);
  }
}

template <class T, int Size>
void resize_if_dynamic(Array<T, Size>& a, int n) {
  if constexpr (Size == Dynamic) a.resize(static_cast<std::size_t>(n));
  else (void)n;
}

/// X <- A^-1 X for a factorization of A (Eigen::LLT, LDLT), one column at a time. With a
/// matrix right-hand side Eigen takes its blocked solver, whose fallback to the heap (never
/// taken at these sizes) still links malloc and free into a bare-metal image (docs/embedded.md).
template <class Factorization, class Derived>
void solve_in_place_by_columns(const Factorization& factorization, Eigen::MatrixBase<Derived>& X) noexcept {
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    auto column = X.col(c);  // an lvalue: LDLT's solveInPlace takes a non-const reference
    factorization.solveInPlace(column);
  }
}
}  // namespace detail

}  // namespace spart
