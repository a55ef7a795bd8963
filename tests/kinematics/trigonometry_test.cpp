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

// Error in units in the last place of T at the exact value (long double: 64 or 113 bits).
template <class T>
double ulps(T got, long double exact) {
  const T nearest = static_cast<T>(exact);
  const long double ulp = static_cast<long double>(std::nextafter(std::abs(nearest), std::numeric_limits<T>::infinity())) -
                          static_cast<long double>(std::abs(nearest));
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

// Measured worst errors: 1.15 ulp with FMA contraction, 1.37 without (both types). Without
// the reduction's tail term the worst was 2.3 ulp (double, |x| near 1e5), and the float
// reduction beyond its range 2.2 ulp: 1.5 fails both, and any wrong coefficient or quadrant
// is off by far more.
constexpr double kMaxUlps = 1.5;

template <class T>
void check_range(T max_angle, int multiples) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Worst w;
  for (int i = 0; i < 100000; ++i) check(static_cast<T>(7.0 * unit(rng)), w);       // joint angles
  for (int i = 0; i < 100000; ++i) check(static_cast<T>(static_cast<double>(max_angle) * unit(rng)), w);
  const long double half_pi = 1.570796326794896619231321691639751442L;
  for (int k = -multiples; k <= multiples; ++k) {  // the closest T to k pi/2 and 3 neighbours each side
    T x = static_cast<T>(static_cast<long double>(k) * half_pi);
    for (int j = 0; j < 3; ++j) x = std::nextafter(x, -std::numeric_limits<T>::infinity());
    for (int j = 0; j < 7; ++j, x = std::nextafter(x, std::numeric_limits<T>::infinity())) check(x, w);
  }
  for (const T x : {max_angle, -max_angle, std::nextafter(max_angle, T(0)), T(0.785398), T(-0.785398)}) check(x, w);
  EXPECT_LE(w.sin, kMaxUlps) << "sin at " << static_cast<double>(w.sin_at);
  EXPECT_LE(w.cos, kMaxUlps) << "cos at " << static_cast<double>(w.cos_at);
}

TEST(SinCos, DoubleWithinOneAndAHalfUlpsUpTo1e5) { check_range<double>(1e5, 63000); }

TEST(SinCos, FloatWithinOneAndAHalfUlpsUpTo100) { check_range<float>(100.0f, 63); }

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
  for (const T x : {T(1e6), T(-3e7), T(1e30), std::numeric_limits<T>::max()}) {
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
