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
