// spart/kinematics/kinematics_data.hpp - the workspace that one kinematics pass fills and
// every later quantity (velocities, Jacobians, dynamics) reads.
#pragma once

#include "spart/config.hpp"
#include "spart/model/model.hpp"

namespace spart {

/// Per-body quantities, all projected in the inertial frame, index 0 = base
/// (for the base, joint entries are unused). SPART names in brackets.
template <class Scalar, int N, int NB = N>
struct KinematicsData {
  static constexpr int NBodies = add_size(NB, 1);
  Array<Matrix3<Scalar>, NBodies> R_joint{};  ///< joint frame rotation, frame -> inertial [RJ]
  Array<Vector3<Scalar>, NBodies> r_joint{};  ///< joint origin [rJ]
  Array<Vector3<Scalar>, NBodies> axis{};     ///< joint axis [e]
  Array<Matrix3<Scalar>, NBodies> R{};        ///< CoM frame rotation (body 0: R0) [RL]
  Array<Vector3<Scalar>, NBodies> r{};        ///< centre of mass (body 0: r0) [rL]
  Array<Vector3<Scalar>, NBodies> joint_to_com{};  ///< r - r_joint [g]
  Array<Vector6<Scalar>, NBodies> twist{};    ///< [angular velocity; CoM velocity] [t0, tL]
  Array<Vector6<Scalar>, NBodies> twist_rate{};  ///< time derivative of the twist [t0dot, tLdot]
  Array<Matrix3<Scalar>, NBodies> inertia{};  ///< inertia about the CoM, inertial frame [I0, Im]
  VectorN<Scalar, N> joint_rates;             ///< the um given to velocities() [um]
  /// cos and sin of each coordinate (a revolute joint's angle; unused for a prismatic one),
  /// from forward_kinematics
  VectorN<Scalar, N> joint_cos, joint_sin;

  /// Fixed sizes: ready to use. Dynamic: empty, construct from the model instead.
  KinematicsData() {
    if constexpr (NB != Dynamic && N != Dynamic) resize(NBodies, N);
  }
  /// Sized for the model (allocates only when the model is Dynamic).
  explicit KinematicsData(const Model<Scalar, N, NB>& model) { resize(model.num_bodies(), model.num_coordinates()); }

  void resize(int num_bodies, int num_coordinates) {
    joint_rates.setZero(num_coordinates);
    joint_cos.setOnes(num_coordinates);
    joint_sin.setZero(num_coordinates);
    detail::resize_if_dynamic<Matrix3<Scalar>, NBodies>(R_joint, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(r_joint, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(axis, num_bodies);
    detail::resize_if_dynamic<Matrix3<Scalar>, NBodies>(R, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(r, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(joint_to_com, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(twist, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(twist_rate, num_bodies);
    detail::resize_if_dynamic<Matrix3<Scalar>, NBodies>(inertia, num_bodies);
    for (int i = 0; i < num_bodies; ++i) {
      const auto k = static_cast<std::size_t>(i);
      R_joint[k].setIdentity(); r_joint[k].setZero(); axis[k].setZero();
      R[k].setIdentity(); r[k].setZero(); joint_to_com[k].setZero();
      twist[k].setZero(); twist_rate[k].setZero(); inertia[k].setZero();
    }
  }
};

}  // namespace spart
