// sin_cos in a -ffast-math build (its own executable, so that no other file's sin_cos is
// linked in): reassociation would fold the kernel's rounding step away (it gave sin 1 = 0), so
// there sin_cos must be std::sin and std::cos.
#include "spart/trigonometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace spart::test {
namespace {

TEST(SinCosFastMath, GoesToTheStandardLibrary) {
#ifndef __FAST_MATH__
  FAIL() << "this file must be compiled with -ffast-math (tests/CMakeLists.txt)";
#endif
  EXPECT_FALSE(detail::sin_cos_kernel_usable);
  for (const double x : {1.0, 2.0, -0.7, 3.0, 10.0, -1234.5, 99999.0}) {
    double s, c;
    sin_cos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-15) << x;  // a few ulp: libm's own values, whatever it inlines
    EXPECT_NEAR(c, std::cos(x), 1e-15) << x;
  }
  for (const float x : {1.0f, 2.0f, -0.7f, 3.0f, 10.0f, -99.0f}) {
    float s, c;
    sin_cos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-6f) << x;
    EXPECT_NEAR(c, std::cos(x), 1e-6f) << x;
  }
}

}  // namespace
}  // namespace spart::test
