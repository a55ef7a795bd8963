// spart/spatial.hpp - small 3-D helpers used by the kinematics and dynamics.
#pragma once

#include "spart/config.hpp"

#include <Eigen/Geometry>

namespace spart {

/// Skew-symmetric (cross-product) matrix: skew(a) * b == a.cross(b). SPART: SkewSym.
template <class Derived>
Matrix3<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& a) noexcept {
  using S = typename Derived::Scalar;
  Matrix3<S> m;
  m << S(0), -a(2), a(1),
       a(2), S(0), -a(0),
       -a(1), a(0), S(0);
  return m;
}

/// Rotation matrix (active: child-to-parent components) of `angle` about the unit `axis`.
template <class Scalar>
Matrix3<Scalar> axis_angle_rotation(const Vector3<Scalar>& axis, Scalar angle) noexcept {
  return Eigen::AngleAxis<Scalar>(angle, axis).toRotationMatrix();
}

/// A twist [omega; v_a] given at point a, re-expressed at point b (SPART's B_ba t, Eq. 10):
/// the angular velocity stays, the linear one gains omega x (b - a). `b_minus_a` = b - a.
template <class Derived, class DerivedD>
Vector6<typename Derived::Scalar> shift_twist(const Eigen::MatrixBase<Derived>& t,
                                              const Eigen::MatrixBase<DerivedD>& b_minus_a) noexcept {
  Vector6<typename Derived::Scalar> out;
  out.template head<3>() = t.template head<3>();
  out.template tail<3>() = t.template tail<3>() + t.template head<3>().cross(b_minus_a);
  return out;
}

/// A wrench [torque; force] applied at point a, re-expressed about point b (SPART's
/// B_ab^T w): the force stays, the torque gains (a - b) x force. `a_minus_b` = a - b.
template <class Derived, class DerivedD>
Vector6<typename Derived::Scalar> shift_wrench(const Eigen::MatrixBase<Derived>& w,
                                               const Eigen::MatrixBase<DerivedD>& a_minus_b) noexcept {
  Vector6<typename Derived::Scalar> out;
  out.template head<3>() = w.template head<3>() + a_minus_b.cross(w.template tail<3>());
  out.template tail<3>() = w.template tail<3>();
  return out;
}

}  // namespace spart

namespace spart {

/// A rigid transform (SPART's 4x4 homogeneous T): maps child components to parent,
/// x_parent = R * x_child + p.
template <class Scalar>
struct Pose {
  Matrix3<Scalar> R = Matrix3<Scalar>::Identity();
  Vector3<Scalar> p = Vector3<Scalar>::Zero();

  Pose operator*(const Pose& b) const noexcept { return {R * b.R, R * b.p + p}; }
  Pose inverse() const noexcept { return {R.transpose(), -(R.transpose() * p)}; }
  Vector3<Scalar> apply(const Vector3<Scalar>& x) const noexcept { return R * x + p; }
  Eigen::Matrix<Scalar, 4, 4> matrix() const noexcept {
    Eigen::Matrix<Scalar, 4, 4> T = Eigen::Matrix<Scalar, 4, 4>::Identity();
    T.template topLeftCorner<3, 3>() = R;
    T.template topRightCorner<3, 1>() = p;
    return T;
  }
};

}  // namespace spart
