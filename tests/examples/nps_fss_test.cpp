// The main job, the NPS floating-simulator desired-reaction maneuver, run with its default
// options: the summary's figures stay within the bounds docs/nps_fss.md states, so the demo
// cannot silently rot.
#include "maneuver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace spart::nps_fss {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

void print(const Summary& s) {
  std::printf("path error max %.3g mm rms %.3g mm, orientation %.2e deg, pointing after %.2e deg, margin %.1f deg, "
              "momentum drift %.1e / %.1e, base turned %.2f deg, moved %.3f m, min |det G| %.1e\n",
              s.path_error_max * 1e3, s.path_error_rms * 1e3, s.orientation_error_max / kDeg,
              s.pointing_error_after / kDeg, s.joint_limit_margin / kDeg, s.linear_momentum_drift,
              s.angular_momentum_drift, s.base_rotation / kDeg, s.base_travel, s.min_determinant);
}

TEST(NpsFss, DefaultManeuverMeetsItsBounds) {
  const Options o;
  long rows = 0;
  const Summary s = run(o, [&](const Sample&) { ++rows; });
  print(s);
  ASSERT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.plant_steps, 10000);
  EXPECT_EQ(s.control_steps, 1000);
  EXPECT_EQ(rows, 1001);  // every control step and the end
  // Bounds (docs/nps_fss.md): the end-effector stays within 0.5 mm of its moving reference
  // (measured 0.113 mm, RMS 0.058: a velocity bias of ~0.5 % of the path's 0.1 m/s from holding
  // the torques over a control period, divided by the 5 /s feedback; it doubles at 50 Hz and
  // halves with twice the gain), at 0 deg to 0.01 deg (measured 0.0017), the base points at it
  // to 0.01 deg once the pointing loop settled (measured 0.0028), and no joint comes within 5 deg
  // of a limit (measured 12.5).
  EXPECT_LT(s.path_error_max, 0.5e-3);
  EXPECT_LT(s.path_error_rms, 0.25e-3);
  EXPECT_LT(s.orientation_error_max, 0.01 * kDeg);
  EXPECT_LT(s.pointing_error_after, 0.01 * kDeg);
  EXPECT_GT(s.joint_limit_margin, 5 * kDeg);
  // Joint torques are internal and the table exerts nothing in the plane: momentum is what it
  // was, zero, up to RK4 and round-off (measured 9e-14 kg m/s and 1e-13 kg m^2/s).
  EXPECT_LT(s.linear_momentum_drift, 1e-10);
  EXPECT_LT(s.angular_momentum_drift, 1e-10);
  EXPECT_LT(s.out_of_plane, 1e-12);  // planar by symmetry: nothing pushes it out
  // The maneuver does something: the base turned (to keep pointing) and drifted (it is free).
  EXPECT_GT(std::abs(s.base_rotation), 3 * kDeg);
  EXPECT_GT(s.base_travel, 0.01);
  EXPECT_GT(s.min_determinant, 1e-3);  // clear of the maneuver's singularities
}

TEST(NpsFss, OtherRatesStillTrack) {
  // 2 kHz plant, 50 Hz controller: twice the error of the held torques, still within 0.5 mm
  // (measured 0.23 mm; pointing 0.0057 deg).
  Options o;
  o.plant_rate = 2000;
  o.control_rate = 50;
  const Summary s = run(o);
  print(s);
  ASSERT_TRUE(s.ok) << s.error;
  EXPECT_EQ(s.plant_steps, 20000);
  EXPECT_EQ(s.control_steps, 500);
  EXPECT_LT(s.path_error_max, 0.5e-3);
  EXPECT_LT(s.orientation_error_max, 0.02 * kDeg);
  EXPECT_LT(s.pointing_error_after, 0.02 * kDeg);
}

TEST(NpsFss, RejectsUnusableOptions) {
  Options o;
  o.control_rate = 300;  // 1000 / 300 is not whole
  EXPECT_NE(check(o).find("multiple"), std::string::npos);
  EXPECT_FALSE(run(o).ok);
  o = Options{};
  o.duration = -1;
  EXPECT_NE(check(o), "");
  o = Options{};
  o.initial_joints(0) = 2.0;  // beyond +-90 deg
  const Summary s = run(o);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("joint 1"), std::string::npos) << s.error;
  o = Options{};
  o.path_end.x() = std::nan("");
  EXPECT_NE(check(o), "");
}

}  // namespace
}  // namespace spart::nps_fss
