// spart/trigonometry.hpp - sine and cosine of one angle together, for the joint angles of
// forward kinematics, without a call into libm (glibc's sincos takes a quarter of the time of
// forward kinematics on the 7-joint chain: docs/performance.md).
#pragma once

#include "spart/config.hpp"

#include <Eigen/Core>

#include <cfloat>
#include <cmath>
#include <type_traits>

namespace spart {

namespace detail {
/// The kernel below needs IEEE arithmetic as written: evaluated in the type's own precision
/// (FLT_EVAL_METHOD 0; x87 extended precision would keep the rounding shift's bits) and not
/// reassociated (-ffast-math folds (v + shift) - shift to v and the recovered tail to 0, and
/// gave sin 1 = 0). Otherwise sin_cos is std::sin and std::cos.
#if defined(__FAST_MATH__) || !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
inline constexpr bool sin_cos_kernel_usable = false;
#else
inline constexpr bool sin_cos_kernel_usable = true;
#endif

/// Reduction constants and Taylor coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)! of the
/// kernels on [-pi/4, pi/4]; pi/2 = P1 + P2 + P3 to well beyond the type's precision, P1 and
/// P2 with few enough significant bits that k P1 and k P2 are exact for every k the range
/// allows (|k| < 2^20 for double, 2^12 for float).
template <class Scalar>
struct SinCosKernel;

template <>
struct SinCosKernel<double> {
  static constexpr double two_over_pi = 0.636619772367581343075535053490057448;
  static constexpr double P1 = 0x1.921fb544p+0;       // 31 significant bits
  static constexpr double P2 = 0x1.0b4611a6p-34;      // 32 significant bits
  static constexpr double P3 = 0x1.3198a2e037073p-69;
  static constexpr double round_shift = 0x1.8p52;     // x + 1.5 2^52 - 1.5 2^52: nearest integer
  static constexpr double max_angle = 1e5;            // |k| <= 63662 < 2^20
  static constexpr double tiny = 0x1p-27;             // x^3/6 below half an ulp of x
  // first omitted terms at pi/4: r^19/19! = 8e-20 and r^20/20! = 3e-21, below half an ulp
  static constexpr double sin_coefficients[] = {-1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880,
                                                -1.0 / 39916800, 1.0 / 6227020800,
                                                -1.0 / 1307674368000, 1.0 / 355687428096000};
  static constexpr double cos_coefficients[] = {-1.0 / 2, 1.0 / 24, -1.0 / 720, 1.0 / 40320,
                                                -1.0 / 3628800, 1.0 / 479001600,
                                                -1.0 / 87178291200, 1.0 / 20922789888000,
                                                -1.0 / 6402373705728000};
};

template <>
struct SinCosKernel<float> {
  static constexpr float two_over_pi = 0.636619772367581343f;
  static constexpr float P1 = 0x1.922p+0f;            // 12 significant bits
  static constexpr float P2 = -0x1.2aep-18f;          // 12 significant bits
  static constexpr float P3 = -0x1.de973ep-31f;
  static constexpr float round_shift = 0x1.8p23f;
  // |k| <= 64: k P1 and k P2 exact, and k times the error of P1 + P2 + P3 (2^-55) stays far
  // below the closest a float comes to a multiple of pi/2 (at |x| = 6000 it was 2 ulp)
  static constexpr float max_angle = 100.0f;
  static constexpr float tiny = 0x1p-12f;             // x^3/6 below half an ulp of x
  // first omitted terms at pi/4: r^11/11! = 2e-9 and r^12/12! = 1e-10, below half an ulp
  static constexpr float sin_coefficients[] = {-1.0f / 6, 1.0f / 120, -1.0f / 5040, 1.0f / 362880};
  static constexpr float cos_coefficients[] = {-1.0f / 2, 1.0f / 24, -1.0f / 720, 1.0f / 40320,
                                               -1.0f / 3628800};
};

/// c[0] + z (c[1] + z (... c[n-1])), unrolled.
template <class Scalar, std::size_t Size>
SPART_ALWAYS_INLINE Scalar horner(const Scalar (&c)[Size], Scalar z) noexcept {
  Scalar sum = c[Size - 1];
  for (std::size_t i = Size - 1; i-- > 0;) sum = c[i] + z * sum;
  return sum;
}
}  // namespace detail

namespace detail {
/// sin_cos's kernel for tiny < |x| <= max_angle: reduced by the nearest multiple k pi/2 and
/// evaluated on [-pi/4, pi/4] (branch-free, so that sin_cos_each's loop over four angles
/// vectorizes).
template <class Scalar>
SPART_ALWAYS_INLINE void sin_cos_in_range(Scalar x, Scalar& s, Scalar& c) noexcept {
  using K = SinCosKernel<Scalar>;
  const Scalar kf = (x * K::two_over_pi + K::round_shift) - K::round_shift;
  // x - k pi/2 = r + tail: a and b exact, the two roundings after them recovered exactly
  // (Fast2Sum: |r1| >= |c3|, and |a| >= |b| or else a - b is exact itself)
  const Scalar a = x - kf * K::P1, b = kf * K::P2, c3 = kf * K::P3;
  const Scalar r1 = a - b;
  const Scalar r = r1 - c3;
  const Scalar tail = ((a - r1) - b) + ((r1 - r) - c3);
  const Scalar z = r * r;
  // sin(r + tail) = sin r + tail cos r, cos(r + tail) = cos r - tail sin r, to first order
  const Scalar sin_r = r + (r * z * detail::horner(K::sin_coefficients, z) + tail * (Scalar(1) - Scalar(0.5) * z));
  const Scalar cos_r = Scalar(1) + (z * detail::horner(K::cos_coefficients, z) - tail * r);
  // quadrant k mod 4 (two's complement: -1 & 3 == 3): 0 (s, c), 1 (c, -s), 2 (-s, -c), 3 (-c, s),
  // by selects rather than branches (the quadrant of a joint angle is not predictable)
  const int k = static_cast<int>(kf);
  const bool swap = (k & 1) != 0;
  const Scalar sin_x = swap ? cos_r : sin_r, cos_x = swap ? sin_r : cos_r;
  s = (k & 2) != 0 ? -sin_x : sin_x;
  c = ((k + 1) & 2) != 0 ? -cos_x : cos_x;
}
}  // namespace detail

/// s = sin(x) and c = cos(x). For double and float: reduced by the nearest multiple k pi/2
/// (three-part pi/2, exact products) and evaluated by Taylor polynomials on [-pi/4, pi/4];
/// within 1.5 ulp of the exact values for |x| up to 1e5 (double) or 100 (float),
/// which tests/kinematics/trigonometry_test.cpp checks against long double. Larger, infinite
/// or NaN angles, every other Scalar, and builds where the kernel's arithmetic does not hold
/// (-ffast-math, x87 extended precision: detail::sin_cos_kernel_usable) go to std::sin and
/// std::cos (NaN stays NaN).
template <class Scalar>
SPART_ALWAYS_INLINE void sin_cos(const Scalar& x, Scalar& s, Scalar& c) noexcept {
  if constexpr (detail::sin_cos_kernel_usable && (std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>)) {
    using K = detail::SinCosKernel<Scalar>;
    const Scalar magnitude = std::abs(x);
    if (magnitude < K::tiny) {  // sin x = x (keeps the sign of -0) and cos x = 1 to the last bit
      s = x, c = Scalar(1);
      return;
    }
    if (magnitude <= K::max_angle) {  // false for NaN
      detail::sin_cos_in_range(x, s, c);
      return;
    }
  }
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}

/// s(i) = sin(x(i)) and c(i) = cos(x(i)) for a vector of angles (the joint angles of forward
/// kinematics): sin_cos's kernel on four angles at a time, written as a loop the compiler
/// vectorizes (the same operations, so the same accuracy: tests/kinematics/trigonometry_test.cpp).
/// A group with an angle beyond the kernel's range (or NaN) goes to sin_cos angle by angle;
/// so do fewer than four angles, and every angle in builds without SIMD (EIGEN_VECTORIZE
/// unset: Cortex-M). x, s and c have the same size; s and c must not overlap x.
template <class DerivedX, class DerivedS, class DerivedC>
void sin_cos_each(const Eigen::MatrixBase<DerivedX>& x, const Eigen::MatrixBase<DerivedS>& s_out,
                  const Eigen::MatrixBase<DerivedC>& c_out) noexcept {
  auto& s = const_cast<Eigen::MatrixBase<DerivedS>&>(s_out);  // Eigen's idiom for writable blocks
  auto& c = const_cast<Eigen::MatrixBase<DerivedC>&>(c_out);
  const Eigen::Index n = x.size();
  eigen_assert(s.size() == n && c.size() == n);
#ifdef EIGEN_VECTORIZE
  using Scalar = typename DerivedX::Scalar;
  if constexpr (detail::sin_cos_kernel_usable && (std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>)) {
    using K = detail::SinCosKernel<Scalar>;
    // groups of four, the last one moved back to end at n (its overlap with the group before is
    // computed again by the same kernel)
    for (Eigen::Index start = 0; n >= 4 && start < n; start += 4) {
      if (start + 4 > n) start = n - 4;
      bool in_range = true;
      for (Eigen::Index k = start; k < start + 4; ++k) {
        const Scalar magnitude = std::abs(x(k));
        in_range = in_range & (magnitude <= K::max_angle);  // false for NaN
      }
      if (!in_range) {
        for (Eigen::Index k = start; k < start + 4; ++k) sin_cos(x(k), s(k), c(k));
        continue;
      }
      SPART_VECTORIZE_NOT_UNROLL
      for (Eigen::Index k = start; k < start + 4; ++k) {
        Scalar sk, ck;
        detail::sin_cos_in_range(x(k), sk, ck);
        const bool tiny = std::abs(x(k)) < K::tiny;  // sin x = x (keeps the sign of -0), cos x = 1
        s(k) = tiny ? x(k) : sk;
        c(k) = tiny ? Scalar(1) : ck;
      }
    }
    if (n >= 4) return;
  }
#endif
  for (Eigen::Index i = 0; i < n; ++i) sin_cos(x(i), s(i), c(i));
}

}  // namespace spart
