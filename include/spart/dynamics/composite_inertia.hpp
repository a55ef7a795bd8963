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
    RigidInertia<Scalar>& Y = dyn.composite[k];  // written in place (see detail::assign_cross)
    Y.mass = model.bodies()[k].mass;
    Y.first_moment.setZero();
    Y.rotational = kin.inertia[k];
    if (i == 0) dyn.motion[k].setZero();
    else joint_twist_vector_to(model, kin, i, dyn.motion[k]);
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(model.bodies()[k].parent);
    dyn.composite[p].add_shifted(dyn.composite[k], kin.r[k] - kin.r[p]);
  }
}

/// The base block of H, P0^T M P0 with P0 = diag(R0, 1), for an inertia M about the base CoM
/// (H0 of Eq. 44 when M is the whole system's composite inertia M~_0), into H0 (6x6).
template <class Scalar, class Out>
void base_inertia_to(const Matrix3<Scalar>& R0, const RigidInertia<Scalar>& M, Out&& H0) noexcept {
  detail::rotate_symmetric_to(R0.transpose(), M.rotational, H0);  // R0^T I R0
  // R0^T [h x]: entry (r, c) = R0.col(r) . (h x e_c); and its transpose below
  const Scalar h0 = M.first_moment(0), h1 = M.first_moment(1), h2 = M.first_moment(2);
  for (int r = 0; r < 3; ++r) {
    H0(3, r) = H0(r, 3) = R0(1, r) * h2 - R0(2, r) * h1;
    H0(4, r) = H0(r, 4) = R0(2, r) * h0 - R0(0, r) * h2;
    H0(5, r) = H0(r, 5) = R0(0, r) * h1 - R0(1, r) * h0;
  }
  for (int c = 3; c < 6; ++c)
    for (int r = 3; r < 6; ++r) H0(r, c) = r == c ? M.mass : Scalar(0);
}

/// The same, returned.
template <class Scalar>
Matrix6<Scalar> base_inertia(const Matrix3<Scalar>& R0, const RigidInertia<Scalar>& M) noexcept {
  Matrix6<Scalar> H0;
  base_inertia_to(R0, M, H0);
  return H0;
}

}  // namespace spart
