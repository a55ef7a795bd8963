// spart/dynamics/derivatives_data.hpp - the workspace of the dynamics' derivatives: per-body
// quantities in one fixed frame (inertial axes, reference point at the base's centre of mass),
// the H^-1 workspace, and the inverse-dynamics derivatives that forward dynamics' derivatives
// are formed from. Built once (allocates only for a Dynamic model); the algorithms never resize it.
#pragma once

#include "spart/dynamics/dynamics_data.hpp"
#include "spart/dynamics/inverse_inertia_data.hpp"

namespace spart {

template <class Scalar, int N, int NB = N>
struct DerivativesData {
  static constexpr int NBodies = add_size(NB, 1);
  /// Spatial twist and its rate at the reference point o (the base CoM): [omega; velocity of the
  /// body point at o], [omega_dot; its rate] (inertial frame).
  Array<Vector6<Scalar>, NBodies> twist{}, twist_rate{};
  /// Subtree sums about o: the inertia M; wrench_by_twist, the angular 3x3 block of B, the
  /// derivative of the subtree's inertial wrench M tdot + t x* M t along its twist
  /// (docs/dynamics.md, "Derivatives"); the linear momentum; and of the external loads held in
  /// the inertial frame, sum([n x] + [(r - o) x][f x]) and sum(f) (E's blocks; a load that turns
  /// with its body adds nothing to them).
  Array<RigidInertia<Scalar>, NBodies> inertia{};
  Array<Matrix3<Scalar>, NBodies> wrench_by_twist{};
  Array<Vector3<Scalar>, NBodies> momentum{};
  Array<Matrix3<Scalar>, NBodies> load_moment{};
  Array<Vector3<Scalar>, NBodies> load_force{};
  /// Per joint: its motion vector s at o, and the derivatives of its subtree's twist and twist
  /// rate along its coordinate in the subtree's own frame (twist_by_q: Psi_dot = t_parent x s;
  /// twist_rate_by_q: Psi_ddot = tdot_parent x s + t_parent x Psi_dot).
  Array<Vector6<Scalar>, NBodies> motion{}, twist_by_q{}, twist_rate_by_q{};
  /// Per joint: the subtree's wrench derivatives along its own coordinate and rate (the columns
  /// that the joints above it read), and the factors of the joint's own rows, by which each entry
  /// of those rows is a few dot products: row_inertia = M_i s_i, row_wrench_by_twist = B_i^T s_i
  /// (its angular part; the linear part is zero), row_load = E_i^T s_i.
  Array<Vector6<Scalar>, NBodies> wrench_by_q{}, wrench_by_u{}, row_inertia{};
  Array<Vector3<Scalar>, NBodies> row_wrench_by_twist{}, row_load{};
  /// Inverse dynamics' [tau0; taum] at the state (inverse_dynamics_derivatives) and forward
  /// dynamics' [u0dot; umdot] (forward_dynamics_derivatives).
  JointSpaceVector<Scalar, N> tau, udot;
  /// forward_dynamics_derivatives: the inverse-dynamics derivatives at udot = FD.
  JointSpaceMatrix<Scalar, N> dtau_dq, dtau_du;
  InverseInertiaData<Scalar, N, NB> inverse_inertia;

  /// Fixed sizes: ready to use. Dynamic: empty, construct from the model instead.
  DerivativesData() {
    if constexpr (NB != Dynamic) resize(NBodies, N);
  }
  /// Sized for the model (allocates only when the model is Dynamic).
  explicit DerivativesData(const Model<Scalar, N, NB>& model) {
    resize(model.num_bodies(), model.num_coordinates());
  }

  void resize(int num_bodies, int num_coordinates) {
    const int nu = 6 + num_coordinates;
    tau.setZero(nu); udot.setZero(nu);
    dtau_dq.setZero(nu, nu); dtau_du.setZero(nu, nu);
    inverse_inertia.resize(num_bodies, num_coordinates);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(twist, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(twist_rate, num_bodies);
    detail::resize_if_dynamic<RigidInertia<Scalar>, NBodies>(inertia, num_bodies);
    detail::resize_if_dynamic<Matrix3<Scalar>, NBodies>(wrench_by_twist, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(momentum, num_bodies);
    detail::resize_if_dynamic<Matrix3<Scalar>, NBodies>(load_moment, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(load_force, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(motion, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(twist_by_q, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(twist_rate_by_q, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(wrench_by_q, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(wrench_by_u, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(row_inertia, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(row_wrench_by_twist, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(row_load, num_bodies);
    for (int i = 0; i < num_bodies; ++i) {
      const auto k = static_cast<std::size_t>(i);
      twist[k].setZero(); twist_rate[k].setZero(); inertia[k] = RigidInertia<Scalar>{};
      wrench_by_twist[k].setZero(); momentum[k].setZero(); load_moment[k].setZero(); load_force[k].setZero();
      motion[k].setZero(); twist_by_q[k].setZero(); twist_rate_by_q[k].setZero();
      wrench_by_q[k].setZero(); wrench_by_u[k].setZero(); row_inertia[k].setZero();
      row_wrench_by_twist[k].setZero(); row_load[k].setZero();
    }
  }
};

}  // namespace spart
