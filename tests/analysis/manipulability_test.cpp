// Manipulability ellipsoids against independent routes: the measure (from det J J^T) against
// the product of the semi-axes (from the eigen-decomposition), the planar 2R closed form
// |l1 l2 sin q2|, zero at the stretched-out pose, the static ellipsoid as the reciprocal of the
// kinematic one, and the dynamic ellipsoid against accelerations from forward / inverse
// dynamics of unit joint torques.
#include "../support/random_models.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <cmath>

namespace spart::test {
namespace {

ManipulabilityOptions<double> planar_options(int body, const Eigen::Vector3d& point, bool floating,
                                             bool with_yaw = false) {
  ManipulabilityOptions<double> o;
  o.body = body;
  o.point = point;
  o.rows << 0, 0, (with_yaw ? 1 : 0), 1, 1, 0;
  o.floating_base = floating;
  return o;
}

template <int N>
void set_pose(const Model<double, N>& model, KinematicsData<double, N>& kin, const VectorN<double, N>& q) {
  update_kinematics(model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q, Vector6<double>::Zero(),
                    VectorN<double, N>::Zero());
}

TEST(Manipulability, Planar2RClosedFormAndSingularity) {
  const auto arm = planar_arm<double, 2>();
  KinematicsData<double, 2> kin(arm.model);
  DynamicsData<double, 2> dyn(arm.model);
  Manipulability<double, 2> m(arm.model, planar_options(2, arm.end_effector.p, false));
  ASSERT_EQ(m.dimension(), 2);
  const double l1 = 0.5, l2 = 0.5;
  double worst = 0;
  for (double q2 : {-2.0, -1.0, -0.3, 0.2, 0.7, 1.5, 2.0}) {
    set_pose(arm.model, kin, Eigen::Vector2d(0.4, q2));
    const auto& e = m.kinematic(arm.model, kin, dyn);
    worst = std::max(worst, std::abs(e.measure - std::abs(l1 * l2 * std::sin(q2))));
    EXPECT_NEAR(e.measure, e.semi_axes.prod(), 1e-14) << q2;
  }
  // km = sqrt(det J J^T) = |det J| for a square J: exact up to round-off of O(1) numbers.
  EXPECT_LT(worst, 1e-14);
  set_pose(arm.model, kin, Eigen::Vector2d(0.4, 0.0));  // stretched out
  const auto& e = m.kinematic(arm.model, kin, dyn);
  // The SVD keeps the lost direction at round-off of |J| ~ 1 (the eigenvalues of J J^T would
  // give sqrt(eps) ~ 1e-8 here: that is why the SVD is used).
  EXPECT_LT(e.measure, 1e-15);
  EXPECT_LT(e.semi_axes(1), 1e-15);
  EXPECT_NEAR(e.semi_axes(0), std::hypot(l1 + l2, l2), 1e-12);  // both columns along the arm's normal
}

/// The selected rows (yaw, x, y) of the end-effector Jacobian, built here: Jm from jacobian(),
/// or J* = Jm - J0 H0^-1 H0m from the full H (not from FloatingBaseJacobian).
Eigen::Matrix<double, 3, 4> planar_jacobian(const DhModel<double, 4, 4>& arm, const KinematicsData<double, 4>& kin,
                                            DynamicsData<double, 4>& dyn, bool floating) {
  Eigen::Matrix<double, 6, 6> J0;
  Eigen::Matrix<double, 6, 4> Jm;
  jacobian(arm.model, kin, 4, point_on_body(kin, 4, arm.end_effector.p), J0, Jm);
  Eigen::Matrix<double, 10, 10> H;
  generalized_inertia(arm.model, kin, dyn, H);
  const Eigen::Matrix<double, 6, 4> J =
      floating ? Eigen::Matrix<double, 6, 4>(Jm - J0 * H.topLeftCorner<6, 6>().inverse() * H.topRightCorner<6, 4>()) : Jm;
  return J.middleRows<3>(2);
}

TEST(Manipulability, MeasureAndSemiAxesAgainstJJtAndStaticIsTheReciprocal) {
  const auto arm = nps_arm();
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (bool floating : {false, true}) {
    Manipulability<double, 4> m(arm.model, planar_options(4, arm.end_effector.p, floating, true));
    ASSERT_EQ(m.dimension(), 3);
    for (int k = 0; k < 20; ++k) {
      set_pose(arm.model, kin, Eigen::Vector4d(angle(rng), angle(rng), angle(rng), angle(rng)));
      const Ellipsoid<double> kinematic = m.kinematic(arm.model, kin, dyn);
      const Ellipsoid<double> force = m.static_force(arm.model, kin, dyn);
      const Eigen::Matrix<double, 3, 4> J = planar_jacobian(arm, kin, dyn, floating);
      const Eigen::Matrix3d JJt = J * J.transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(JJt);  // ascending
      // km = sqrt(det J J^T) (Eq. 51) = product of the semi-axes = sqrt(prod eig(J J^T));
      // both routes are exact up to round-off of O(1) numbers (semi-axes ~0.1 to 2).
      EXPECT_NEAR(kinematic.measure, std::sqrt(JJt.determinant()), 1e-12 * kinematic.measure);
      EXPECT_NEAR(kinematic.measure, kinematic.semi_axes.prod(), 1e-12 * kinematic.measure);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(kinematic.semi_axes(i) * kinematic.semi_axes(i), eig.eigenvalues()(2 - i), 1e-12);
        // each axis is an eigenvector of J J^T with the eigenvalue semi_axis^2 (Eq. 50)
        EXPECT_LT((JJt * kinematic.axes.col(i) - eig.eigenvalues()(2 - i) * kinematic.axes.col(i)).norm(), 1e-12);
        EXPECT_NEAR(force.semi_axes(i) * kinematic.semi_axes(2 - i), 1.0, 1e-12);
        EXPECT_NEAR(std::abs(force.axes.col(i).dot(kinematic.axes.col(2 - i))), 1.0, 1e-10);
      }
      EXPECT_NEAR(force.measure * kinematic.measure, 1.0, 1e-12);
      EXPECT_LT((kinematic.axes.transpose() * kinematic.axes - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      EXPECT_GE(kinematic.semi_axes(0), kinematic.semi_axes(1));
      EXPECT_GE(kinematic.semi_axes(1), kinematic.semi_axes(2));
    }
  }
}

TEST(Manipulability, FloatingBaseMovesLessThanFixedBase) {
  // The reacting base takes part of every joint motion: J* = Jm - J0 H0^-1 H0m has a smaller
  // measure than Jm at the same pose (the base's inertia is finite). Independent check of J*:
  // the floating km equals sqrt(det(S J* J*^T S^T)) with J* built from the full H.
  const auto arm = nps_arm();
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  Manipulability<double, 4> fixed(arm.model, planar_options(4, arm.end_effector.p, false, true));
  Manipulability<double, 4> floating(arm.model, planar_options(4, arm.end_effector.p, true, true));
  set_pose(arm.model, kin, Eigen::Vector4d(0.2, 1.0, 1.2, 0.8));
  const double km_fixed = fixed.kinematic(arm.model, kin, dyn).measure;
  const double km_floating = floating.kinematic(arm.model, kin, dyn).measure;
  EXPECT_LT(km_floating, km_fixed);
  const Eigen::Matrix<double, 3, 4> S = planar_jacobian(arm, kin, dyn, true);
  EXPECT_NEAR(km_floating, std::sqrt((S * S.transpose()).determinant()), 1e-12 * km_floating);
}

TEST(Manipulability, DynamicEllipsoidFromUnitTorques) {
  // Columns of J M^-1: the point's acceleration (selected rows) for a unit torque on each joint,
  // from rest. Floating base: forward dynamics (the base reacts), a = J0 u0dot + Jm qddot.
  // Base held: M = Hm assembled column by column from inverse dynamics with u0dot = 0.
  const auto arm = nps_arm();
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  const Eigen::Vector4d q(0.3, -0.7, 1.1, 0.4);
  set_pose(arm.model, kin, q);
  Eigen::Matrix<double, 6, 6> J0;
  Eigen::Matrix<double, 6, 4> Jm;
  jacobian(arm.model, kin, 4, point_on_body(kin, 4, arm.end_effector.p), J0, Jm);
  const std::array<int, 3> rows{2, 3, 4};
  Eigen::Matrix<double, 3, 4> JMinv_floating, Jsel;
  Eigen::Matrix4d Hm;
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector4d tau = Eigen::Vector4d::Unit(j);
    Vector6<double> u0dot;
    Eigen::Vector4d qddot;
    ASSERT_TRUE(forward_dynamics(arm.model, kin, dyn, Vector6<double>::Zero(), tau, Vector6<double>::Zero(),
                                 Matrix6N<double, 4>::Zero(), u0dot, qddot));
    const Vector6<double> a = J0 * u0dot + Jm * qddot;
    Vector6<double> tau0;
    Eigen::Vector4d taum;
    inverse_dynamics(arm.model, kin, dyn, Vector6<double>::Zero(), tau, Vector6<double>::Zero(),
                     Matrix6N<double, 4>::Zero(), tau0, taum);
    Hm.col(j) = taum;
    for (std::size_t r = 0; r < 3; ++r) {
      JMinv_floating(static_cast<int>(r), j) = a(rows[r]);
      Jsel(static_cast<int>(r), j) = Jm(rows[r], j);
    }
  }
  const Eigen::Matrix<double, 3, 4> JMinv_fixed = Jsel * Hm.inverse();
  for (bool floating : {false, true}) {
    Manipulability<double, 4> m(arm.model, planar_options(4, arm.end_effector.p, floating, true));
    const auto& e = m.dynamic(arm.model, kin, dyn);
    const Eigen::Matrix<double, 3, 4>& B = floating ? JMinv_floating : JMinv_fixed;
    const Eigen::Matrix3d A = B * B.transpose();
    const Eigen::Matrix3d from_ellipsoid =
        e.axes * e.semi_axes.array().square().matrix().asDiagonal() * e.axes.transpose();
    EXPECT_LT((from_ellipsoid - A).norm(), 1e-10 * A.norm()) << (floating ? "floating" : "fixed");
    EXPECT_NEAR(e.measure, std::sqrt(A.determinant()), 1e-10 * e.measure);
  }
}

}  // namespace
}  // namespace spart::test

namespace spart::test {
namespace {

TEST(Manipulability, MoreRowsThanJointsAndSquareAgainstEigenSvd) {
  // All six twist rows on the 4-joint arm: rank 4, so two semi-axes and the measure are 0; the
  // four others are J's singular values (Eigen's JacobiSVD on the Jacobian built here).
  const auto arm = nps_arm();
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  ManipulabilityOptions<double> o;
  o.body = 4;
  o.point = arm.end_effector.p;
  o.rows.setOnes();
  Manipulability<double, 4> m(arm.model, o);
  set_pose(arm.model, kin, Eigen::Vector4d(0.3, -0.7, 1.1, 0.4));
  const auto& e = m.kinematic(arm.model, kin, dyn);
  Eigen::Matrix<double, 6, 6> J0;
  Eigen::Matrix<double, 6, 4> Jm;
  jacobian(arm.model, kin, 4, point_on_body(kin, 4, arm.end_effector.p), J0, Jm);
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 4>> svd(Jm);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(e.semi_axes(i), svd.singularValues()(i), 1e-14);
  EXPECT_LT(e.semi_axes(4), 1e-15);  // the padded zero columns: exactly 0 here
  EXPECT_LT(e.semi_axes(5), 1e-15);
  EXPECT_LT(e.measure, 1e-15);
}

}  // namespace
}  // namespace spart::test
