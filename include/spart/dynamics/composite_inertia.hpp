// spart/dynamics/composite_inertia.hpp - composite-body inertias (SPART: MCB; the
// M_tilde recursion that H and C are built from).
#pragma once

#include "spart/dynamics/dynamics_data.hpp"
#include "spart/kinematics/kinematics_data.hpp"
#include "spart/kinematics/velocities.hpp"

namespace spart {

/// Composite inertia of every subtree about its root body's CoM, into dyn.composite:
/// M~_i = M_i + sum over children c of B_ci^T M~_c B_ci, one inward pass (each child is
/// folded into its parent before the parent is used, on any tree). Also stores each joint's
/// twist-propagation vector p_i in dyn.motion. Needs forward_kinematics and link_inertias.
template <class Scalar, int N, int NB>
void composite_inertias(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                        DynamicsData<Scalar, N, NB>& dyn) noexcept {
  const int nb = model.num_bodies();
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    dyn.composite[k] = RigidInertia<Scalar>::at_center_of_mass(model.bodies[k].mass, kin.inertia[k]);
    dyn.motion[k] = i == 0 ? Vector6<Scalar>::Zero() : joint_twist_vector(model, kin, i);
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(model.bodies[k].parent);
    dyn.composite[p].add_shifted(dyn.composite[k], kin.r[k] - kin.r[p]);
  }
}

/// The base block of H, P0^T M P0 with P0 = diag(R0, 1), for an inertia M about the base CoM
/// (H0 of Eq. 44 when M is the whole system's composite inertia M~_0).
template <class Scalar>
Matrix6<Scalar> base_inertia(const Matrix3<Scalar>& R0, const RigidInertia<Scalar>& M) noexcept {
  Matrix6<Scalar> H0;
  const Matrix3<Scalar> A = R0.transpose() * M.rotational * R0;
  H0.template topLeftCorner<3, 3>() = (A + A.transpose()) / Scalar(2);  // symmetric to the last bit
  H0.template topRightCorner<3, 3>().noalias() = R0.transpose() * skew(M.first_moment);
  H0.template bottomLeftCorner<3, 3>() = H0.template topRightCorner<3, 3>().transpose();
  H0.template bottomRightCorner<3, 3>() = Matrix3<Scalar>::Identity() * M.mass;
  return H0;
}

}  // namespace spart
