// spart/dynamics/inverse_generalized_inertia.hpp - the inverse of the generalized inertia H
// by the articulated-body recursion, without forming or factorizing H.
#pragma once

#include "spart/dynamics/dynamics_data.hpp"
#include "spart/dynamics/solve_6x6.hpp"
#include "spart/kinematics/velocities.hpp"

namespace spart {

/// H^-1 for u = [u0; um] (u0 = [base-frame angular; inertial CoM linear]): the (6 + n) x (6 + n)
/// symmetric matrix whose column k is the acceleration udot that a unit generalized force on
/// coordinate k produces from rest, with no other load (forward_dynamics' three passes with the
/// velocity and external-load terms dropped):
///  1. inward, once: articulated inertias M^_i = M_i + sum_c B_ci^T (M^_c - psi_c psi_c^T / d_c) B_ci,
///     psi_c = M^_c p_c, d_c = p_c^T psi_c, and the inverse of the base block P0^T M^_0 P0;
///  2. per column: the bias wrenches of a unit force on joint j are zero off j's path to the
///     base, so the inward pass walks that path only: u_j = 1, u_i = -p_i^T eta_i on the path,
///     eta_parent = B^T (eta_i + psi_i u_i / d_i); then the base acceleration from the base block
///     and the outward pass qddot_i = (u_i - psi_i^T a_i) / d_i, a_i = B a_parent + p_i qddot_i
///     (a unit force on the base starts at the base solve).
/// O(n) per column, O(n (6 + n)) in all. The lower triangle is computed and mirrored, so the
/// result is symmetric to the last bit. Fills dyn.articulated, dyn.articulated_motion,
/// dyn.pivot and dyn.motion, and uses dyn.articulated_force and dyn.bias_acceleration as
/// scratch. Needs forward_kinematics and link_inertias (velocities are not read). Returns
/// false when a pivot d_i or the base block is not positive (a joint that moves no inertia) or
/// the result is not finite; Hinv is then unreliable. A Dynamic Hinv is resized if needed.
template <class Scalar, int N, int NB, class Derived>
bool inverse_generalized_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                 DynamicsData<Scalar, N, NB>& dyn, Derived&& Hinv) noexcept {
  const int nb = model.num_bodies(), nq = model.num_coordinates();
  if constexpr (detail::Plain<Derived>::RowsAtCompileTime == Dynamic || detail::Plain<Derived>::ColsAtCompileTime == Dynamic)
    Hinv.derived().resize(6 + nq, 6 + nq);
  eigen_assert(Hinv.rows() == 6 + nq && Hinv.cols() == 6 + nq);
  bool ok = true;
  // 1. articulated inertias (forward_dynamics' pass 2 without the bias wrenches)
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Matrix6<Scalar>& X = dyn.articulated[k];
    X.setZero();
    X.template topLeftCorner<3, 3>() = kin.inertia[k];
    X.template bottomRightCorner<3, 3>().diagonal().setConstant(model.bodies()[k].mass);
    dyn.articulated_force[k] = Scalar(0);
    if (i > 0) joint_twist_vector_to(model, kin, i, dyn.motion[k]);
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    const Matrix6<Scalar>& X = dyn.articulated[k];
    const Vector3<Scalar> to_parent = kin.r[p] - kin.r[k];
    if (b.coordinate >= 0) {
      Vector6<Scalar>& psi = dyn.articulated_motion[k];
      psi.noalias() = X * dyn.motion[k];
      const Scalar d = dyn.motion[k].dot(psi);
      dyn.pivot[k] = d;
      ok = ok && d > Scalar(0);
      const Scalar inverse_d = Scalar(1) / d;
      detail::add_shifted_inertia_of([&X, &psi, inverse_d](int r, int c) { return X(r, c) - psi(r) * psi(c) * inverse_d; },
                                     to_parent, dyn.articulated[p]);
    } else {
      add_shifted_inertia(X, to_parent, dyn.articulated[p]);
    }
  }
  const Matrix3<Scalar>& R0 = kin.R[0];
  const Matrix6<Scalar>& X0 = dyn.articulated[0];
  Matrix6<Scalar> A0;  // P0^T M^_0 P0
  A0.template topLeftCorner<3, 3>().noalias() = R0.transpose() * X0.template topLeftCorner<3, 3>() * R0;
  A0.template topRightCorner<3, 3>().noalias() = R0.transpose() * X0.template topRightCorner<3, 3>();
  A0.template bottomLeftCorner<3, 3>() = A0.template topRightCorner<3, 3>().transpose();
  A0.template bottomRightCorner<3, 3>() = X0.template bottomRightCorner<3, 3>();
  Matrix6<Scalar> W0;  // A0^-1: the base acceleration of a unit base force, and of any bias
  for (int c = 0; c < 6; ++c) {
    Vector6<Scalar> x;
    ok = detail::solve_positive_definite_6x6<Scalar>(A0, Vector6<Scalar>::Unit(c), x) && ok;
    W0.col(c) = x;
  }

  // 2. one column per unit force: the base's six, then each joint's (found body by body)
  for (int j = -5; j < nb; ++j) {
    int column = 0;
    Vector6<Scalar> rhs = Vector6<Scalar>::Zero();  // base generalized force left after the bias
    if (j <= 0) {
      column = j + 5;
      rhs(column) = Scalar(1);
    } else {
      const int cj = model.bodies()[static_cast<std::size_t>(j)].coordinate;
      if (cj < 0) continue;
      column = 6 + cj;
      Vector6<Scalar> eta = Vector6<Scalar>::Zero();  // bias wrench of body i about r_i
      for (int i = j; i > 0;) {
        const auto k = static_cast<std::size_t>(i);
        const Body<Scalar>& b = model.bodies()[k];
        Vector6<Scalar> z = eta;
        if (b.coordinate >= 0) {
          const Scalar u = i == j ? Scalar(1) : -dyn.motion[k].dot(eta);
          dyn.articulated_force[k] = u;
          z += dyn.articulated_motion[k] * (u / dyn.pivot[k]);
        }
        eta = shift_wrench(z, kin.r[k] - kin.r[static_cast<std::size_t>(b.parent)]);
        i = b.parent;
      }
      rhs.template head<3>().noalias() = -(R0.transpose() * eta.template head<3>());
      rhs.template tail<3>() = -eta.template tail<3>();
    }
    Vector6<Scalar> x;
    x.noalias() = W0 * rhs;
    // rows below the diagonal only: the base rows for a base column, then the joints'
    for (int r = column; r < 6; ++r) Hinv(r, column) = x(r);
    Vector6<Scalar>& a0 = dyn.bias_acceleration[0];
    a0.template head<3>().noalias() = R0 * x.template head<3>();
    a0.template tail<3>() = x.template tail<3>();
    for (int i = 1; i < nb; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Body<Scalar>& b = model.bodies()[k];
      const auto p = static_cast<std::size_t>(b.parent);
      Vector6<Scalar>& a = dyn.bias_acceleration[k];
      a = shift_twist(dyn.bias_acceleration[p], kin.r[k] - kin.r[p]);
      if (b.coordinate >= 0) {
        const Scalar qdd = (dyn.articulated_force[k] - dyn.articulated_motion[k].dot(a)) / dyn.pivot[k];
        if (6 + b.coordinate >= column) Hinv(6 + b.coordinate, column) = qdd;
        a += dyn.motion[k] * qdd;
      }
    }
    for (int i = j; i > 0; i = model.bodies()[static_cast<std::size_t>(i)].parent)  // the path's forces back to 0
      dyn.articulated_force[static_cast<std::size_t>(i)] = Scalar(0);
  }
  for (int c = 1; c < 6 + nq; ++c)
    for (int r = 0; r < c; ++r) Hinv(r, c) = Hinv(c, r);
  return ok && Hinv.allFinite();
}

}  // namespace spart
