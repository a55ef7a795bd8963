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
/// The joint frame after the joint's motion: R_joint turned about the axis for a revolute joint
/// (`which` from coordinate_axis), R_joint itself otherwise.
template <class Scalar, class DerivedC>
void move_joint_frame(const Matrix3<Scalar>& R_joint, const Body<Scalar>& b, int which,
                      const Eigen::MatrixBase<DerivedC>& joint_cos, const Eigen::MatrixBase<DerivedC>& joint_sin,
                      Matrix3<Scalar>& moved) noexcept {
  if (b.joint == JointType::revolute) {
    multiply_by_axis_rotation(R_joint, b.axis, which, joint_cos(b.coordinate), joint_sin(b.coordinate), moved);
  } else {
    moved = R_joint;
  }
}
}  // namespace detail

/// Poses of every joint and link for the base pose (R0: base frame -> inertial, r0: base
/// CoM, inertial) and joint variables qm. Outward pass over the tree, Eq. (2)-(3), (8).
/// Non-finite inputs propagate as NaN to the outputs; nothing else happens.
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
    const Body<Scalar>& b = model.bodies[k];
    const auto p = static_cast<std::size_t>(b.parent);
    // Joint frame, fixed on the parent link (Eq. 2).
    detail::multiply_to(data.R[p], b.R_joint, data.R_joint[k]);
    detail::multiply_to(data.R[p], b.p_joint, data.r_joint[k]);
    data.r_joint[k] += data.r[p];
    const int which = detail::coordinate_axis(b.axis);
    if (which < 0) detail::multiply_to(data.R_joint[k], b.axis, data.axis[k]);  // Eq. (8)
    else if (which < 3) data.axis[k] = data.R_joint[k].col(which);
    else data.axis[k] = -data.R_joint[k].col(which - 3);
    // Link CoM frame after the joint motion (Eq. 3). A CoM frame parallel to the joint frame
    // (R_com = 1: DH links, most URDF links) needs no product: the moved joint frame is written
    // straight into R (a copy from a temporary would be read back wider than it was written).
    Vector3<Scalar> offset = b.p_com;
    if (b.joint == JointType::prismatic) offset += b.axis * qm(b.coordinate);
    if (b.R_com == Matrix3<Scalar>::Identity()) {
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
/// forward_kinematics. Symmetric to the last bit (detail::rotate_symmetric_to).
template <class Scalar, int N, int NB>
void link_inertias(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& data) noexcept {
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    detail::rotate_symmetric_to(data.R[k], model.bodies[k].inertia, data.inertia[k]);
  }
}

/// System centre of mass, Eq. (7). Needs forward_kinematics. A massless model gives NaN.
template <class Scalar, int N, int NB>
Vector3<Scalar> center_of_mass(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& data) noexcept {
  Vector3<Scalar> sum = Vector3<Scalar>::Zero();
  Scalar mass(0);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    sum += model.bodies[k].mass * data.r[k];
    mass += model.bodies[k].mass;
  }
  return sum / mass;
}

}  // namespace spart
