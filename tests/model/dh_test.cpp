// DH builder on a general table (non-zero d, theta, alpha, a prismatic joint, an
// end-effector rotation and offset) against the textbook product of DH matrices.
#include "spart/spart.hpp"

#include <gtest/gtest.h>

namespace spart {
namespace {

Eigen::Matrix4d dh_matrix(double theta, double d, double a, double alpha) {
  const Eigen::Matrix4d Rz = Eigen::Affine3d(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())).matrix();
  const Eigen::Matrix4d Tz = Eigen::Affine3d(Eigen::Translation3d(0, 0, d)).matrix();
  const Eigen::Matrix4d Tx = Eigen::Affine3d(Eigen::Translation3d(a, 0, 0)).matrix();
  const Eigen::Matrix4d Rx = Eigen::Affine3d(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX())).matrix();
  return Rz * Tz * Tx * Rx;
}

DhTable<double, 4> general_table() {
  DhTable<double, 4> t;
  const double d[4] = {0.3, 0.0, 0.1, 0.25}, th[4] = {0.2, -0.5, 0.0, 1.0}, a[4] = {0.0, 0.6, 0.4, 0.0},
               al[4] = {1.5707963267948966, 0.0, -0.7, 0.4};
  for (std::size_t i = 0; i < 4; ++i) {
    auto& r = t.rows[i];
    r.type = i == 2 ? JointType::prismatic : JointType::revolute;
    r.d = d[i];
    r.theta = th[i];
    r.a = a[i];
    r.alpha = al[i];
    r.com_to_next = Eigen::Vector3d(0.1 * static_cast<double>(i), -0.05, 0.02);
    r.mass = 2.0 + static_cast<double>(i);
    r.inertia = Eigen::Vector3d(0.1, 0.12, 0.15).asDiagonal();
  }
  t.base_to_first_joint.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  t.base_to_first_joint.p << 0.5, 0.1, -0.2;
  t.base_mass = 50;
  t.base_inertia = Eigen::Vector3d(5, 6, 7).asDiagonal();
  t.end_effector_theta = -0.6;
  t.end_effector_d = 0.08;
  return t;
}

TEST(DhBuilder, MatchesTheProductOfDhMatrices) {
  const DhTable<double, 4> t = general_table();
  const auto built = model_from_dh(t);
  ASSERT_TRUE(built.ok()) << describe(built.error.code);
  const auto& model = built.value.model;
  const Eigen::Vector4d q(0.4, -0.3, 0.15, 0.9);  // joint 3 is prismatic: 0.15 m
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  const Eigen::Vector3d r0(0.3, -0.4, 0.5);
  KinematicsData<double, 4> data(model);
  forward_kinematics(model, data, R0, r0, q);

  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R0;
  T.topRightCorner<3, 1>() = r0;
  T = T * t.base_to_first_joint.matrix();  // J1
  for (int i = 1; i <= 4; ++i) {
    const auto& r = t.rows[static_cast<std::size_t>(i - 1)];
    // Joint i frame: origin and k axis (the joint frame before the joint's own motion).
    EXPECT_LE((data.r_joint[static_cast<std::size_t>(i)] - T.topRightCorner<3, 1>()).norm(), 1e-14) << i;
    EXPECT_LE((data.axis[static_cast<std::size_t>(i)] - T.block<3, 1>(0, 2)).norm(), 1e-14) << i;
    const bool prismatic = r.type == JointType::prismatic;
    T = T * dh_matrix(r.theta + (prismatic ? 0.0 : q(i - 1)), r.d + (prismatic ? q(i - 1) : 0.0), r.a, r.alpha);
    if (i == 4) T = T * dh_matrix(t.end_effector_theta, t.end_effector_d, 0, 0);
    // Link i: axes of J_{i+1} (of the end-effector frame for the last), CoM at J_{i+1} - b.
    const Eigen::Vector3d com = T.topRightCorner<3, 1>() - T.topLeftCorner<3, 3>() * r.com_to_next;
    EXPECT_LE((data.r[static_cast<std::size_t>(i)] - com).norm(), 1e-14) << i;
    EXPECT_LE((data.R[static_cast<std::size_t>(i)] - T.topLeftCorner<3, 3>()).norm(), 1e-14) << i;
  }
  // End-effector frame from the last link.
  EXPECT_LE((point_on_body(data, 4, built.value.end_effector.p) - T.topRightCorner<3, 1>()).norm(), 1e-14);
  EXPECT_LE((data.R[4] * built.value.end_effector.R - T.topLeftCorner<3, 3>()).norm(), 1e-14);
}

TEST(DhBuilder, ReportsBadTables) {
  DhTable<double, 4> t = general_table();
  t.rows[1].mass = -1;
  const auto neg = model_from_dh(t);
  EXPECT_EQ(neg.error.code, ErrorCode::negative_mass);
  EXPECT_EQ(neg.error.body, 2);
  t = general_table();
  t.rows[3].type = JointType::fixed;  // 3 moving joints, but N = 4 asked for
  EXPECT_EQ(model_from_dh(t).error.code, ErrorCode::bad_size);
  const auto three = model_from_dh<3>(t);  // N = 3 with a fixed last row
  EXPECT_TRUE(three.ok()) << describe(three.error.code);
  EXPECT_EQ(three.value.model.num_coordinates(), 3);
}

/// The builder checks as validate() does by default, as the loaders do: a point-mass link (a
/// sensor, a payload) builds; the strict mass-property check refuses it, naming the body.
TEST(DhBuilder, PointMassBuildsAsTheLoadersAccept) {
  DhTable<double, 4> t = general_table();
  t.rows[3].inertia.setZero();
  const auto built = model_from_dh(t);
  ASSERT_TRUE(built.ok()) << describe(built.error.code);
  EXPECT_EQ(built.value.model.body(4).mass, 5.0);
  const Error strict = validate(built.value.model, ValidationOptions{true});
  EXPECT_EQ(strict.code, ErrorCode::inertia_point_mass) << describe(strict.code);
  EXPECT_EQ(strict.body, 4);
}

TEST(NpsArm, ParametersOfThePaper) {
  const auto arm = nps_arm();
  EXPECT_TRUE(validate(arm.model, ValidationOptions{true}).ok());  // physical mass properties
  EXPECT_DOUBLE_EQ(arm.model.base().mass, 100.0);
  EXPECT_DOUBLE_EQ(arm.model.total_mass(), 140.0);
  const double deg = 3.14159265358979323846 / 180;
  EXPECT_NEAR(arm.model.body(1).limits.upper, 90 * deg, 1e-15);
  for (int i = 2; i <= 4; ++i) EXPECT_NEAR(arm.model.body(i).limits.lower, -115 * deg, 1e-15);
  // Homogeneous 0.5 x 0.05 x 0.05 m bar of 10 kg.
  EXPECT_NEAR(arm.model.body(3).inertia(2, 2), 10 * (0.25 + 0.0025) / 12, 1e-15);
}

}  // namespace
}  // namespace spart
