// spart/kinematics/forward_kinematics.hpp - poses of joints and links, joint axes,
// inertias in the inertial frame and the system centre of mass (SPART: Kinematics, I_I,
// Center_of_Mass; paper Eq. 2-3, 7-9).
#pragma once

#include "spart/kinematics/kinematics_data.hpp"
#include "spart/model/model.hpp"
#include "spart/spatial.hpp"
#include "spart/trigonometry.hpp"

namespace spart {

namespace detail {
/// out = A R_joint for R_joint of the given shape (detail::rotation_shape): a copy for the
/// identity, two columns turned for a rotation about a coordinate axis (R_joint(i, i) and
/// R_joint(j, i) its cosine and sine), a 3x3 product otherwise. (Tests in this order, not a
/// switch: 19 fewer instructions on the 7-joint chain, whose joint frames turn about x.)
template <class Scalar>
SPART_ALWAYS_INLINE void multiply_by_joint_frame(const Matrix3<Scalar>& A, const Matrix3<Scalar>& R_joint, signed char shape,
                                                 Matrix3<Scalar>& out) noexcept {
  if (shape == 0) turn_columns<0>(A, R_joint(1, 1), R_joint(2, 1), out);
  else if (shape == BodyShape::identity) out = A;
  else if (shape == 1) turn_columns<1>(A, R_joint(2, 2), R_joint(0, 2), out);
  else if (shape == 2) turn_columns<2>(A, R_joint(0, 0), R_joint(1, 0), out);
  else multiply_to(A, R_joint, out);
}

/// A body's shape as forward_kinematics uses it: the recorded one, or else the joint axis and the
/// CoM frame examined on this call (the joint frame is then not examined: per call,
/// recognizing it would cost about what it saves).
template <class Scalar, int N, int NB>
SPART_ALWAYS_INLINE BodyShape shape_for_call(const Model<Scalar, N, NB>& model, int i) noexcept {
  const Body<Scalar>& b = model.body(i);
  BodyShape s = model.shape(i);
  eigen_assert(model.shape_holds(i));  // a body written behind its record
  if (EIGEN_PREDICT_FALSE(!s.recorded)) {
    s.axis = static_cast<signed char>(coordinate_axis(b.axis));
    s.com_frame_parallel = b.R_com == Matrix3<Scalar>::Identity();
  }
  return s;
}

/// The joint frame after the joint's motion: R_joint turned about the axis for a revolute joint
/// (`which` from coordinate_axis; a coordinate axis inline, any other out of line), R_joint
/// itself otherwise.
template <class Scalar, class DerivedC>
SPART_ALWAYS_INLINE void move_joint_frame(const Matrix3<Scalar>& R_joint, const Body<Scalar>& b, int which,
                                          const Eigen::MatrixBase<DerivedC>& joint_cos,
                                          const Eigen::MatrixBase<DerivedC>& joint_sin, Matrix3<Scalar>& moved) noexcept {
  if (b.joint == JointType::revolute) {
    const Scalar c = joint_cos(b.coordinate), s = joint_sin(b.coordinate);
    if (which >= 0) turn_about_coordinate_axis(R_joint, which, c, s, moved);
    else multiply_by_axis_rotation(R_joint, b.axis, which, c, s, moved);
  } else {
    moved = R_joint;
  }
}
}  // namespace detail

/// Poses of every joint and link for the base pose (R0: base frame -> inertial, r0: base
/// CoM, inertial) and joint variables qm. Outward pass over the tree, Eq. (2)-(3), (8).
/// Non-finite inputs propagate (as NaN or infinity) to the outputs that depend on them; nothing
/// else happens. Uses each body's recorded shape (spart/model/body_shape.hpp) where it has one.
template <class Scalar, int N, int NB, class DerivedR, class Derivedr, class DerivedQ>
void forward_kinematics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& data,
                        const Eigen::MatrixBase<DerivedR>& R0, const Eigen::MatrixBase<Derivedr>& r0,
                        const Eigen::MatrixBase<DerivedQ>& qm) noexcept {
  data.R[0] = R0;
  data.r[0] = r0;
  const int nb = model.num_bodies();
  // the angles first, each independent of the others and four at a time (inside the outward
  // pass each would wait for its parent's pose); a prismatic joint's are computed and unused
  if constexpr (DerivedQ::SizeAtCompileTime == Dynamic)
    sin_cos_each(qm.head(model.num_coordinates()), data.joint_sin, data.joint_cos);
  else
    sin_cos_each(qm, data.joint_sin, data.joint_cos);
  for (int i = 1; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    const BodyShape shape = detail::shape_for_call(model, i);
    // Joint frame, fixed on the parent link (Eq. 2).
    detail::multiply_by_joint_frame(data.R[p], b.R_joint, shape.joint_frame, data.R_joint[k]);
    detail::multiply_to(data.R[p], b.p_joint, data.r_joint[k]);
    data.r_joint[k] += data.r[p];
    const int which = shape.axis;
    if (which < 0) detail::multiply_to(data.R_joint[k], b.axis, data.axis[k]);  // Eq. (8)
    else if (which < 3) data.axis[k] = data.R_joint[k].col(which);
    else data.axis[k] = -data.R_joint[k].col(which - 3);
    // Link CoM frame after the joint motion (Eq. 3). A CoM frame parallel to the joint frame
    // (R_com = 1: DH links, most URDF links) needs no product: the moved joint frame is written
    // straight into R (a copy from a temporary would be read back wider than it was written).
    Vector3<Scalar> offset = b.p_com;
    if (b.joint == JointType::prismatic) offset += b.axis * qm(b.coordinate);
    if (shape.com_frame_parallel) {
      detail::move_joint_frame(data.R_joint[k], b, which, data.joint_cos, data.joint_sin, data.R[k]);
      detail::multiply_to(data.R[k], offset, data.joint_to_com[k]);
    } else {
      Matrix3<Scalar> moved;
      detail::move_joint_frame(data.R_joint[k], b, which, data.joint_cos, data.joint_sin, moved);
      detail::multiply_to(moved, b.R_com, data.R[k]);
      detail::multiply_to(moved, offset, data.joint_to_com[k]);
    }
    data.r[k] = data.r_joint[k] + data.joint_to_com[k];
  }
}

/// Inertias about each CoM projected in the inertial frame, R I R^T, Eq. (9). Needs
/// forward_kinematics. Symmetric to the last bit (detail::rotate_symmetric_to); a body recorded
/// with a diagonal inertia (BodyShape::inertia_diagonal) skips the zeros.
template <class Scalar, int N, int NB>
void link_inertias(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& data) noexcept {
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Matrix3<Scalar>& inertia = model.bodies()[k].inertia;
    eigen_assert(model.shape_holds(i));  // a body written behind its record
    if (model.shape(i).inertia_diagonal) detail::rotate_diagonal_to(data.R[k], inertia, data.inertia[k]);
    else detail::rotate_symmetric_to(data.R[k], inertia, data.inertia[k]);
  }
}

/// System centre of mass, Eq. (7). Needs forward_kinematics. A massless model gives NaN.
template <class Scalar, int N, int NB>
Vector3<Scalar> center_of_mass(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& data) noexcept {
  Vector3<Scalar> sum = Vector3<Scalar>::Zero();
  Scalar mass(0);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    sum += model.bodies()[k].mass * data.r[k];
    mass += model.bodies()[k].mass;
  }
  return sum / mass;
}

}  // namespace spart
