// validate(): each kind of bad model is refused with the right code, body and field, by the
// default check (the loaders') and by the strict mass-property check.
#include "spart/spart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace spart {
namespace {

using M = Model<double, 4, 4>;

M arm() { return nps_arm().model; }

constexpr ValidationOptions kStrict{true};  // physical_inertia: the strict mass-property check

/// What is refused, and where: `strict_only` marks what real robot files contain, which the
/// strict check refuses and the default accepts; everything else both refuse alike.
enum class Refused { always, strict_only };

void expect_error(const std::function<void(M&)>& mutate, ErrorCode code, int body, Field field,
                  Refused refused = Refused::always) {
  M m = arm();
  mutate(m);
  const Error e = validate(m, kStrict);
  EXPECT_EQ(e.code, code) << describe(e.code);
  EXPECT_EQ(e.body, body);
  EXPECT_EQ(e.field, field) << describe(e.field);
  const Error d = validate(m);
  if (refused == Refused::strict_only) {
    EXPECT_TRUE(d.ok()) << "the default check refuses: " << describe(d.code);
  } else {
    EXPECT_EQ(d.code, code) << "default check: " << describe(d.code);
    EXPECT_EQ(d.body, body);
    EXPECT_EQ(d.field, field) << describe(d.field);
  }
}

TEST(Validate, ReadyModelIsValid) {
  EXPECT_TRUE(validate(arm()).ok());
  EXPECT_TRUE(validate(arm(), kStrict).ok());
}

TEST(Validate, DefaultIsTheLoadersLenientCheck) {
  EXPECT_FALSE(ValidationOptions{}.physical_inertia);
  // A point mass (a sensor, a flange): valid by default; the strict check names the body.
  M m = arm();
  m.edit_body(3).inertia.setZero();
  EXPECT_TRUE(validate(m).ok()) << describe(validate(m).code);
  EXPECT_TRUE(validate(m, ValidationOptions{}).ok());
  EXPECT_TRUE(validate_mass_properties(m.body(3), 3).ok());
  const Error strict = validate(m, kStrict);
  EXPECT_EQ(strict.code, ErrorCode::inertia_point_mass) << describe(strict.code);
  EXPECT_EQ(strict.body, 3);
  EXPECT_EQ(strict.field, Field::inertia);
  EXPECT_EQ(validate_mass_properties(m.body(3), 3, kStrict).code, ErrorCode::inertia_point_mass);
  // A massless frame link with inertia (SPART's kuka_iiwa base): kept and valid by default.
  m = arm();
  m.edit_body(0).mass = 0;
  EXPECT_TRUE(validate(m).ok()) << describe(validate(m).code);
  EXPECT_EQ(validate(m, kStrict).code, ErrorCode::inertia_without_mass);
}

TEST(Validate, ParentMustBeSmaller) {
  expect_error([](M& m) { m.edit_body(2).parent = 2; }, ErrorCode::bad_parent, 2, Field::parent);
  expect_error([](M& m) { m.edit_body(3).parent = 4; }, ErrorCode::bad_parent, 3, Field::parent);
  expect_error([](M& m) { m.edit_body(1).parent = -1; }, ErrorCode::bad_parent, 1, Field::parent);
}

TEST(Validate, MassAndInertia) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_error([](M& m) { m.edit_body(2).mass = -1; }, ErrorCode::negative_mass, 2, Field::mass);
  expect_error([&](M& m) { m.edit_body(2).mass = nan; }, ErrorCode::non_finite, 2, Field::mass);
  expect_error([](M& m) { m.edit_body(3).inertia(0, 1) = 0.1; }, ErrorCode::inertia_not_symmetric, 3, Field::inertia);
  expect_error([](M& m) { m.edit_body(3).inertia = Eigen::Vector3d(1, 1, -1).asDiagonal(); },
               ErrorCode::inertia_indefinite, 3, Field::inertia);
  expect_error([](M& m) { m.edit_body(3).inertia = Eigen::Vector3d(0, 1, 1).asDiagonal(); },
               ErrorCode::inertia_not_positive_definite, 3, Field::inertia, Refused::strict_only);
  expect_error([](M& m) { m.edit_body(3).inertia.setZero(); }, ErrorCode::inertia_point_mass, 3, Field::inertia,
               Refused::strict_only);
  expect_error([](M& m) { m.edit_body(1).inertia = Eigen::Vector3d(1, 1, 3).asDiagonal(); },
               ErrorCode::inertia_triangle_inequality, 1, Field::inertia, Refused::strict_only);
  expect_error([](M& m) { m.edit_body(0).mass = 0; }, ErrorCode::inertia_without_mass, 0, Field::inertia,
               Refused::strict_only);
  expect_error([&](M& m) { m.edit_body(0).inertia(2, 2) = std::numeric_limits<double>::infinity(); }, ErrorCode::non_finite, 0,
               Field::inertia);
}

TEST(Validate, ThinPlateOnTheTriangleBoundIsAccepted) {
  M m = arm();
  m.edit_body(2).inertia = Eigen::Vector3d(0.3, 0.7, 1.0).asDiagonal();  // I_zz = I_xx + I_yy exactly
  EXPECT_TRUE(validate(m, kStrict).ok());
}

TEST(Validate, RelaxedInertiaAcceptsRealFilesButNotNegativeMoments) {
  M m = arm();
  m.edit_body(2).inertia = Eigen::Vector3d(0, 0, 0.12).asDiagonal();  // SPART's planar ManiSat keeps I_zz only
  EXPECT_EQ(validate(m, kStrict).code, ErrorCode::inertia_not_positive_definite);
  EXPECT_TRUE(validate(m, ValidationOptions{false}).ok());
  m.edit_body(2).inertia.setZero();  // a point mass (a sensor, a flange)
  EXPECT_EQ(validate(m, kStrict).code, ErrorCode::inertia_point_mass);
  EXPECT_TRUE(validate(m, ValidationOptions{false}).ok());
  m.edit_body(2).inertia = Eigen::Vector3d(1, 1, 3).asDiagonal();
  EXPECT_EQ(validate(m, kStrict).code, ErrorCode::inertia_triangle_inequality);
  EXPECT_TRUE(validate(m, ValidationOptions{false}).ok());
  // Round-off below the tolerance (sqrt(epsilon) of the trace) is not a negative moment.
  m.edit_body(2).inertia = Eigen::Vector3d(-1e-9, 0.5, 0.5).asDiagonal();
  EXPECT_TRUE(validate(m, ValidationOptions{false}).ok());
  m.edit_body(2).inertia(0, 0) = -1e-7;
  EXPECT_EQ(validate(m, ValidationOptions{false}).code, ErrorCode::inertia_indefinite);
  m.edit_body(2).inertia(0, 0) = -0.01;
  EXPECT_EQ(validate(m, ValidationOptions{false}).code, ErrorCode::inertia_indefinite);
  EXPECT_EQ(validate(m, kStrict).code, ErrorCode::inertia_indefinite);
}

/// Entries near the largest double: a naive symmetrization (I + I^T) / 2 overflows to infinity
/// and the moments to NaN; the relaxed check must refuse them as it refuses any NaN moment.
TEST(Validate, RelaxedInertiaRefusesNanMoments) {
  M m = arm();
  m.edit_body(2).inertia << 0.1, 0, 0, 0, 0.09, 1e308, 0, 1e308, 0.02;
  const Eigen::Matrix3d& I = m.body(2).inertia;
  EXPECT_FALSE((0.5 * (I + I.transpose())).allFinite());  // the naive symmetrization overflows
  EXPECT_EQ(validate(m, ValidationOptions{false}).code, ErrorCode::inertia_indefinite);
  EXPECT_EQ(validate(m, kStrict).code, ErrorCode::inertia_indefinite);
}

TEST(Validate, Axes) {
  expect_error([](M& m) { m.edit_body(4).axis.setZero(); }, ErrorCode::zero_axis, 4, Field::axis);
  expect_error([](M& m) { m.edit_body(4).axis << 0, 0, 2; }, ErrorCode::axis_not_unit, 4, Field::axis);
  expect_error([](M& m) { m.edit_body(4).axis(0) = std::numeric_limits<double>::quiet_NaN(); }, ErrorCode::non_finite, 4,
               Field::axis);
}

TEST(Validate, Transforms) {
  expect_error([](M& m) { m.edit_body(2).R_joint(0, 0) = 2; }, ErrorCode::not_a_rotation, 2, Field::joint_transform);
  expect_error([](M& m) { m.edit_body(2).R_com = -Eigen::Matrix3d::Identity(); }, ErrorCode::not_a_rotation, 2,
               Field::body_transform);
  expect_error([](M& m) { m.edit_body(3).p_joint(1) = std::numeric_limits<double>::infinity(); }, ErrorCode::non_finite, 3,
               Field::joint_transform);
}

TEST(Validate, Coordinates) {
  expect_error([](M& m) { m.edit_body(3).coordinate = 1; }, ErrorCode::bad_coordinate_index, 3, Field::joint);
  expect_error([](M& m) { m.edit_body(3).coordinate = 4; }, ErrorCode::bad_coordinate_index, 3, Field::joint);
  expect_error([](M& m) { m.edit_body(4).joint = JointType::fixed; }, ErrorCode::fixed_joint_with_coordinate, 4, Field::joint);
}

TEST(Validate, MovingJointMustMoveMass) {
  expect_error(
      [](M& m) {
        m.edit_body(4).mass = 0;
        m.edit_body(4).inertia.setZero();
      },
      ErrorCode::massless_subtree, 4, Field::mass);
}

TEST(Validate, MasslessFrameOnAFixedJointIsNormal) {
  Model<double, 4, 5> m;
  const auto src = arm();
  for (int i = 0; i <= 4; ++i) m.set_body(i, src.body(i));
  m.edit_body(5).parent = 4;  // a tool frame: fixed, massless, no inertia
  m.edit_body(5).joint = JointType::fixed;
  m.edit_body(5).coordinate = -1;
  m.edit_body(5).p_joint << 0.25, 0, 0;
  EXPECT_TRUE(validate(m).ok());
  EXPECT_TRUE(validate(m, kStrict).ok());
}

TEST(Validate, Limits) {
  expect_error([](M& m) { m.edit_body(2).limits.lower = 3; }, ErrorCode::bad_limits, 2, Field::limits);
  expect_error([](M& m) { m.edit_body(2).limits.velocity = -1; }, ErrorCode::bad_limits, 2, Field::limits);
}

TEST(Validate, RuntimeSizedCounts) {
  ModelXd m(3, 4);  // more coordinates than links
  EXPECT_EQ(validate(m).code, ErrorCode::bad_size);
  const auto resized = resize_model<4, 4>(ModelXd(3, 3));
  EXPECT_EQ(resized.error.code, ErrorCode::bad_size);
}

TEST(Validate, EveryCodeHasText) {
  for (int c = 0; c <= static_cast<int>(ErrorCode::bad_value); ++c)
    EXPECT_STRNE(describe(static_cast<ErrorCode>(c)), "unknown error") << c;
}

}  // namespace
}  // namespace spart
