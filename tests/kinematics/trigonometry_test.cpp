// sin_cos (spart/trigonometry.hpp) against long double std::sin and std::cos: random angles,
// the doubles and floats closest to multiples of pi/2 (where the reduction cancels), the
// limits of the reduced range, and the inputs that go to the standard library.
#include "spart/trigonometry.hpp"

#include <Eigen/Core>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace spart::test {
namespace {

// Error in units in the last place of T in the binade of the exact value (long double: 64 or
// 113 bits; an exact value just below a power of two is judged by the ulp below it).
template <class T>
double ulps(T got, long double exact) {
  if (exact == 0) return got == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  const long double ulp = std::ldexp(1.0L, std::ilogb(exact) - (std::numeric_limits<T>::digits - 1));
  return static_cast<double>(std::abs(static_cast<long double>(got) - exact) / ulp);
}

struct Worst {
  double sin = 0, cos = 0;
  long double sin_at = 0, cos_at = 0;
};

/// sin and cos of x in long double: computed once per angle and shared by both routes (under
/// emulation, e.g. qemu-aarch64 with its 113-bit long double, they are most of the test's time).
struct Exact {
  long double sin, cos;
};

template <class T>
void check(T x, T s, T c, const Exact& exact, Worst& w) {
  const double es = ulps(s, exact.sin), ec = ulps(c, exact.cos);
  if (!(es <= w.sin)) w.sin = es, w.sin_at = static_cast<long double>(x);  // NaN is kept as the worst
  if (!(ec <= w.cos)) w.cos = ec, w.cos_at = static_cast<long double>(x);
}

// Worst errors this test measures: 1.11 ulp with FMA contraction (-march=native), 1.26 without
// (-ffp-contract=off); a wider search against quad precision finds 1.18 and 1.40
// (the cos kernel at |r| near pi/4). With the reduction's tail term dropped the worst is 2.1
// (double) and 2.3 (float), and the float reduction stretched to 6000 gives 2.2: 1.5 fails all
// three, and any wrong coefficient or quadrant is off by far more.
constexpr double kMaxUlps = 1.5;

template <class T>
void check_range(T max_angle) {
  // the reference must be finer than T by far (it is not where long double is double)
  if (std::numeric_limits<long double>::digits < std::numeric_limits<T>::digits + 10)
    GTEST_SKIP() << "long double has " << std::numeric_limits<long double>::digits << " bits";
  const long double half_pi = 1.570796326794896619231321691639751442L;
  const int multiples = static_cast<int>(static_cast<long double>(max_angle) / half_pi);  // all of the range
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<T> xs;
  for (int i = 0; i < 100000; ++i) xs.push_back(static_cast<T>(7.0 * unit(rng)));  // joint angles
  for (int i = 0; i < 100000; ++i) xs.push_back(static_cast<T>(static_cast<double>(max_angle) * unit(rng)));
  for (int k = -multiples; k <= multiples; ++k) {  // the closest T to k pi/2 and 3 neighbours each side
    T x = static_cast<T>(static_cast<long double>(k) * half_pi);
    for (int j = 0; j < 3; ++j) x = std::nextafter(x, -std::numeric_limits<T>::infinity());
    for (int j = 0; j < 7; ++j, x = std::nextafter(x, std::numeric_limits<T>::infinity())) xs.push_back(x);
  }
  for (const T x : {max_angle, -max_angle, std::nextafter(max_angle, T(0)), T(0.785398), T(-0.785398)}) xs.push_back(x);
  // one angle at a time, and all of them at once (sin_cos_each: groups of four)
  std::vector<Exact> exact;
  exact.reserve(xs.size());
  for (const T x : xs) exact.push_back({std::sin(static_cast<long double>(x)), std::cos(static_cast<long double>(x))});
  Worst w, w_each;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    T s, c;
    sin_cos(xs[i], s, c);
    check(xs[i], s, c, exact[i], w);
  }
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  const Eigen::Map<const Vector> all(xs.data(), static_cast<Eigen::Index>(xs.size()));
  Vector s_each = Vector::Zero(all.size()), c_each = Vector::Zero(all.size());
  sin_cos_each(all, s_each, c_each);
  for (Eigen::Index i = 0; i < all.size(); ++i)
    check(all(i), s_each(i), c_each(i), exact[static_cast<std::size_t>(i)], w_each);
  EXPECT_LE(w.sin, kMaxUlps) << "sin at " << static_cast<double>(w.sin_at);
  EXPECT_LE(w.cos, kMaxUlps) << "cos at " << static_cast<double>(w.cos_at);
  EXPECT_LE(w_each.sin, kMaxUlps) << "sin_cos_each: sin at " << static_cast<double>(w_each.sin_at);
  EXPECT_LE(w_each.cos, kMaxUlps) << "sin_cos_each: cos at " << static_cast<double>(w_each.cos_at);
}

TEST(SinCos, DoubleWithinOneAndAHalfUlpsUpTo1e5) {
  ASSERT_TRUE(detail::sin_cos_kernel_usable) << "this build computes sin_cos by std::sin and std::cos";
  check_range<double>(1e5);
}

TEST(SinCos, FloatWithinOneAndAHalfUlpsUpTo100) { check_range<float>(100.0f); }

template <class T>
void check_special() {
  T s, c;
  sin_cos(T(-0.0), s, c);
  EXPECT_EQ(s, T(0));
  EXPECT_TRUE(std::signbit(s)) << "sin(-0) = -0";
  EXPECT_EQ(c, T(1));
  sin_cos(std::numeric_limits<T>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  sin_cos(std::numeric_limits<T>::infinity(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  sin_cos(std::numeric_limits<T>::denorm_min(), s, c);
  EXPECT_EQ(s, std::numeric_limits<T>::denorm_min());
  EXPECT_EQ(c, T(1));
  // beyond the reduced range: the standard library's values, to the bit
  const T beyond = std::nextafter(detail::SinCosKernel<T>::max_angle, std::numeric_limits<T>::infinity());
  for (const T x : {beyond, -beyond, T(1e6), T(-3e7), T(1e30), std::numeric_limits<T>::max()}) {
    sin_cos(x, s, c);
    EXPECT_EQ(s, std::sin(x)) << x;
    EXPECT_EQ(c, std::cos(x)) << x;
  }
}

TEST(SinCos, SpecialInputsDouble) { check_special<double>(); }
TEST(SinCos, SpecialInputsFloat) { check_special<float>(); }

template <class T>
void check_each_equals_one_at_a_time() {
  // Every length from 0 to 9 (fewer than four, whole groups, a last group that overlaps), fixed
  // and runtime-sized, each special input in every position among ordinary angles: the same
  // values as sin_cos one angle at a time (to the bit up to FMA contraction, which the kernel's
  // two compilations may apply differently: at most 1 ulp apart), NaN where it gives NaN.
  const T beyond = std::nextafter(detail::SinCosKernel<T>::max_angle, std::numeric_limits<T>::infinity());
  const T specials[] = {T(-0.0), T(0), std::numeric_limits<T>::denorm_min(), detail::SinCosKernel<T>::tiny / 2,
                        std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(), beyond, -beyond};
  for (int n = 0; n <= 9; ++n)
    for (const T special : specials)
      for (int at = 0; at < std::max(n, 1); ++at) {
        using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
        Vector x(n), s = Vector::Zero(n), c = Vector::Zero(n);
        for (int i = 0; i < n; ++i) x(i) = i == at ? special : T(0.37) * T(i + 1) - T(1.1);
        sin_cos_each(x, s, c);
        for (int i = 0; i < n; ++i) {
          T s1, c1;
          sin_cos(x(i), s1, c1);
          const std::string where = "n " + std::to_string(n) + " i " + std::to_string(i) + " x " + std::to_string(x(i));
          if (std::isnan(s1)) {
            EXPECT_TRUE(std::isnan(s(i)) && std::isnan(c(i))) << where;
            continue;
          }
          EXPECT_LE(ulps(s(i), static_cast<long double>(s1)), 1.0) << where;
          EXPECT_LE(ulps(c(i), static_cast<long double>(c1)), 1.0) << where;
          if (std::abs(x(i)) < detail::SinCosKernel<T>::tiny) {  // sin x = x and cos x = 1 exactly
            EXPECT_EQ(s(i), x(i)) << where;
            EXPECT_EQ(c(i), T(1)) << where;
          }
          if (i == at && x(i) == T(0)) {  // sin(-0) = -0 and sin(0) = 0, cos = 1, exactly
            EXPECT_EQ(std::signbit(s(i)), std::signbit(x(i))) << where;
            EXPECT_EQ(c(i), T(1)) << where;
          }
        }
      }
  Eigen::Matrix<T, 7, 1> x7, s7 = Eigen::Matrix<T, 7, 1>::Zero(), c7 = s7;  // a fixed size, as in forward kinematics
  for (int i = 0; i < 7; ++i) x7(i) = T(0.9) * T(i) - T(2.5);
  sin_cos_each(x7, s7, c7);
  for (int i = 0; i < 7; ++i) {
    T s1, c1;
    sin_cos(x7(i), s1, c1);
    EXPECT_LE(ulps(s7(i), static_cast<long double>(s1)), 1.0) << i;
    EXPECT_LE(ulps(c7(i), static_cast<long double>(c1)), 1.0) << i;
  }
}

TEST(SinCos, EachEqualsOneAtATimeDouble) { check_each_equals_one_at_a_time<double>(); }
TEST(SinCos, EachEqualsOneAtATimeFloat) { check_each_equals_one_at_a_time<float>(); }

TEST(SinCos, OtherScalarsUseTheStandardLibrary) {
  long double s, c;
  sin_cos(0.5L, s, c);
  EXPECT_EQ(s, std::sin(0.5L));
  EXPECT_EQ(c, std::cos(0.5L));
}

}  // namespace
}  // namespace spart::test
