// sin_cos (spart/trigonometry.hpp) against long double std::sin and std::cos: random angles,
// the doubles and floats closest to multiples of pi/2 (where the reduction cancels), the
// limits of the reduced range, and the inputs that go to the standard library.
#include "spart/trigonometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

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

template <class T>
void check(T x, Worst& w) {
  T s, c;
  sin_cos(x, s, c);
  const auto lx = static_cast<long double>(x);
  const double es = ulps(s, std::sin(lx)), ec = ulps(c, std::cos(lx));
  if (!(es <= w.sin)) w.sin = es, w.sin_at = lx;  // NaN is kept as the worst
  if (!(ec <= w.cos)) w.cos = ec, w.cos_at = lx;
}

// Worst errors this test measures: 1.11 ulp with FMA contraction (-march=native), 1.26 without
// (-ffp-contract=off); a wider search against quad precision in review found 1.18 and 1.40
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
  Worst w;
  for (int i = 0; i < 100000; ++i) check(static_cast<T>(7.0 * unit(rng)), w);       // joint angles
  for (int i = 0; i < 100000; ++i) check(static_cast<T>(static_cast<double>(max_angle) * unit(rng)), w);
  for (int k = -multiples; k <= multiples; ++k) {  // the closest T to k pi/2 and 3 neighbours each side
    T x = static_cast<T>(static_cast<long double>(k) * half_pi);
    for (int j = 0; j < 3; ++j) x = std::nextafter(x, -std::numeric_limits<T>::infinity());
    for (int j = 0; j < 7; ++j, x = std::nextafter(x, std::numeric_limits<T>::infinity())) check(x, w);
  }
  for (const T x : {max_angle, -max_angle, std::nextafter(max_angle, T(0)), T(0.785398), T(-0.785398)}) check(x, w);
  EXPECT_LE(w.sin, kMaxUlps) << "sin at " << static_cast<double>(w.sin_at);
  EXPECT_LE(w.cos, kMaxUlps) << "cos at " << static_cast<double>(w.cos_at);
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

TEST(SinCos, OtherScalarsUseTheStandardLibrary) {
  long double s, c;
  sin_cos(0.5L, s, c);
  EXPECT_EQ(s, std::sin(0.5L));
  EXPECT_EQ(c, std::cos(0.5L));
}

}  // namespace
}  // namespace spart::test
