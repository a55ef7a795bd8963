// spart/model/body_shape.hpp - what a body's numbers let the kinematics skip (a joint frame
// that is the identity or a turn about x, y or z; a joint axis along x, y or z; a CoM frame
// parallel to the moved joint frame; a diagonal inertia), read off once, when the model is built.
#pragma once

#include "spart/spatial.hpp"  // detail::coordinate_axis

namespace spart {

/// The shape of one body (Model::shape, recorded by Model::set_body and Model::record_shapes),
/// for forward_kinematics and link_inertias. Exact comparisons only: a shape is what the numbers
/// state, so the shortcuts taken with it compute the same products (up to rounding order).
struct BodyShape {
  static constexpr signed char general = -1;  ///< joint_frame or axis: no shortcut
  static constexpr signed char identity = 3;  ///< joint_frame: R_joint = 1 (for axis, 3 is -x)
  bool recorded = false;                ///< false: forward_kinematics looks at the body on every call
  signed char joint_frame = general;    ///< identity, a rotation about x, y or z only (0, 1, 2), or general
  signed char axis = general;           ///< joint axis +x, +y, +z (0, 1, 2), -x, -y, -z (3, 4, 5), or general
  bool com_frame_parallel = false;      ///< R_com = 1
  bool inertia_diagonal = false;        ///< the inertia about the CoM has zeros off its diagonal

  friend bool operator==(const BodyShape& a, const BodyShape& b) noexcept {
    return a.recorded == b.recorded && a.joint_frame == b.joint_frame && a.axis == b.axis &&
           a.com_frame_parallel == b.com_frame_parallel && a.inertia_diagonal == b.inertia_diagonal;
  }
  friend bool operator!=(const BodyShape& a, const BodyShape& b) noexcept { return !(a == b); }
};

namespace detail {
/// True when every entry off the diagonal is exactly zero (an inertia about principal axes).
template <class Scalar>
bool off_diagonal_zero(const Matrix3<Scalar>& M) noexcept {
  return M(0, 1) == Scalar(0) && M(0, 2) == Scalar(0) && M(1, 0) == Scalar(0) && M(1, 2) == Scalar(0) &&
         M(2, 0) == Scalar(0) && M(2, 1) == Scalar(0);
}

/// BodyShape::identity for R = 1; a (0, 1, 2) when R turns only about coordinate axis a, that is
/// row and column a are e_a and, with (a, i, j) cyclic, R(i, i) = R(j, j) = c and
/// R(j, i) = -R(i, j) = s; BodyShape::general otherwise.
template <class Scalar>
signed char rotation_shape(const Matrix3<Scalar>& R) noexcept {
  if (R == Matrix3<Scalar>::Identity()) return BodyShape::identity;
  for (int a = 0; a < 3; ++a) {
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    if (R(a, a) == Scalar(1) && R(a, i) == Scalar(0) && R(a, j) == Scalar(0) && R(i, a) == Scalar(0) &&
        R(j, a) == Scalar(0) && R(i, i) == R(j, j) && R(j, i) == -R(i, j))
      return static_cast<signed char>(a);
  }
  return BodyShape::general;
}

/// The shape of a body given by its joint frame, joint axis, CoM frame rotation and inertia.
template <class Scalar>
BodyShape shape_of(const Matrix3<Scalar>& R_joint, const Vector3<Scalar>& axis, const Matrix3<Scalar>& R_com,
                   const Matrix3<Scalar>& inertia) noexcept {
  BodyShape s;
  s.recorded = true;
  s.joint_frame = rotation_shape(R_joint);
  s.axis = static_cast<signed char>(coordinate_axis(axis));
  s.com_frame_parallel = R_com == Matrix3<Scalar>::Identity();
  s.inertia_diagonal = off_diagonal_zero(inertia);
  return s;
}
}  // namespace detail

}  // namespace spart
