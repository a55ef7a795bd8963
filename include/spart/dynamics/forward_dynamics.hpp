// spart/dynamics/forward_dynamics.hpp - forward dynamics in O(n) by the articulated-body
// recursion of the decoupled natural orthogonal complement (DeNOC; SPART: FD), and the
// dense route through H and a Cholesky solve for comparison.
#pragma once

#include "spart/dynamics/generalized_inertia.hpp"
#include "spart/dynamics/inverse_dynamics.hpp"
#include "spart/dynamics/solve_6x6.hpp"

#include <Eigen/Cholesky>

namespace spart {

/// Accelerations u0dot = [base-frame angular; inertial CoM linear] and umdot produced by the
/// base generalized force tau0 = [torque, base frame; force, inertial], the joint forces taum
/// and the external wrenches wF0, wFm (as for inverse_dynamics), i.e. the solution of
/// H udot = tau + N^T wF - C u, without forming or factorizing H: the articulated-body recursion
/// of the DeNOC form, with every quantity taken about one point o fixed in space
/// where the base CoM r0 is now, so that no inertia or wrench is shifted from body to body
/// (B_ij folds into the reference point). With V_i = [omega_i; rdot_i - omega_i x (r_i - o)] the
/// velocity of body i's point at o, Y_i its inertia about o and s_i its joint's twist vector there:
///  1. each body's bias force V_i x* (Y_i V_i) - wF_i (about o), and c_i = (V_i x s_i) qdot_i,
///     the velocity-product part of its spatial acceleration;
///  2. inward: articulated inertias Y^_i = Y_i + sum_c (Y^_c - U_c U_c^T / D_c) with U_c = Y^_c s_c,
///     D_c = s_c^T U_c, and their bias forces (a fixed joint passes Y^_c whole);
///  3. base: Y^_0 A_0 = P0 tau0 - (its bias) (6x6 L D L^T); outward: for each body
///     qddot_i = (tau_i - s_i^T p^_i - U_i^T (A_parent + c_i)) / D_i, A_i = A_parent + c_i + s_i qddot_i,
///     and the twist rate [A_i^omega; A_i^v + A_i^omega x (r_i - o) + omega_i x rdot_i].
/// O(n). Writes the twist rates into kin.twist_rate and the articulated quantities (about r0) into
/// dyn. Needs update_kinematics (or forward_kinematics, link_inertias and velocities). Returns
/// false when a pivot D_i or the base block is not positive (a joint that moves no inertia) or
/// the result is not finite; the outputs are then unreliable (a zero pivot makes every output NaN).
template <class Scalar, int N, int NB, class DT0, class DTm, class DF0, class DFm, class D0d, class DMd>
bool forward_dynamics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                      DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<DT0>& tau0,
                      const Eigen::MatrixBase<DTm>& taum,
                      const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm,
                      D0d&& u0dot, DMd&& umdot) noexcept {
  if constexpr (detail::Plain<DMd>::RowsAtCompileTime == Dynamic) umdot.derived().resize(model.num_coordinates());
  const int nb = model.num_bodies();
  detail::check_wrench_sizes(model, dyn, wF0, wFm);
  eigen_assert(taum.size() == model.num_coordinates());
  const VectorN<Scalar, N>& um = kin.joint_rates;
  const Vector3<Scalar> o = kin.r[0];
  bool ok = true;
  // 1. every body: inertia, motion, bias force and velocity-product acceleration, about o
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies[k];
    const auto w = kin.twist[k].template head<3>();
    const Vector3<Scalar> d = kin.r[k] - o;
    Vector6<Scalar> V;  // the velocity of the body's point at o
    V.template head<3>() = w;
    detail::assign_cross(V.template tail<3>(), d, w);
    V.template tail<3>() += kin.twist[k].template tail<3>();
    RigidInertia<Scalar>& Y = dyn.composite_about_base[k];
    detail::body_inertia_about(model, kin, i, o, Y);
    Y.matrix_to(dyn.articulated[k]);
    // bias force V x* (Y V) - wF: [w x h_w + v x h_v; w x h_v] minus the wrench moved to o
    Vector6<Scalar> h;
    Y.apply_to(V, h);
    Vector6<Scalar>& p = dyn.wrench[k];
    const Vector6<Scalar> wF = i == 0 ? Vector6<Scalar>(wF0) : Vector6<Scalar>(wFm.col(i - 1));
    const auto n = wF.template head<3>();
    const auto F = wF.template tail<3>();
    detail::assign_cross(p.template head<3>(), w, h.template head<3>());
    detail::add_cross(p.template head<3>(), V.template tail<3>(), h.template tail<3>(), Scalar(1));
    detail::add_cross(p.template head<3>(), F, d, Scalar(1));  // -(d x F)
    p.template head<3>() -= n;
    detail::assign_cross(p.template tail<3>(), w, h.template tail<3>());
    p.template tail<3>() -= F;
    Vector6<Scalar>& s = dyn.motion_about_base[k];
    detail::joint_motion_about(model, kin, i, o, s);
    Vector6<Scalar>& c = dyn.bias_acceleration[k];
    if (i > 0 && b.coordinate >= 0) {  // (V x s) qdot = [w x s_w; v x s_w + w x s_v] qdot
      const Scalar qd = um(b.coordinate);
      c.setZero();
      detail::add_cross(c.template head<3>(), w, s.template head<3>(), qd);
      detail::add_cross(c.template tail<3>(), V.template tail<3>(), s.template head<3>(), qd);
      detail::add_cross(c.template tail<3>(), w, s.template tail<3>(), qd);
    } else {
      c.setZero();
    }
  }
  // 2. inward: articulated inertias and bias forces
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies[k];
    const auto p = static_cast<std::size_t>(b.parent);
    const Matrix6<Scalar>& X = dyn.articulated[k];
    if (b.coordinate >= 0) {
      const Vector6<Scalar>& s = dyn.motion_about_base[k];
      const Vector6<Scalar>& c = dyn.bias_acceleration[k];
      Vector6<Scalar>& U = dyn.articulated_motion[k];
      U.noalias() = X * s;
      const Scalar D = s.dot(U);
      dyn.pivot[k] = D;
      ok = ok && D > Scalar(0);
      const Scalar u = taum(b.coordinate) - s.dot(dyn.wrench[k]);
      dyn.articulated_force[k] = u;
      // p^_parent += p^ + Y^ c + U (u - U^T c) / D;  Y^_parent += Y^ - U U^T / D
      dyn.wrench[p] += dyn.wrench[k];
      dyn.wrench[p].noalias() += X * c;
      dyn.wrench[p] += U * ((u - U.dot(c)) / D);
      dyn.articulated[p] += X;
      dyn.articulated[p].noalias() -= (U * (Scalar(1) / D)) * U.transpose();
    } else {
      dyn.wrench[p] += dyn.wrench[k];
      dyn.articulated[p] += X;
    }
  }
  // 3. base, then outward
  const Matrix3<Scalar>& R0 = kin.R[0];
  Vector6<Scalar> rhs;  // P0 tau0 minus the base's articulated bias force
  rhs.template head<3>().noalias() = R0 * tau0.template head<3>();
  rhs.template head<3>() -= dyn.wrench[0].template head<3>();
  rhs.template tail<3>() = tau0.template tail<3>() - dyn.wrench[0].template tail<3>();
  Vector6<Scalar>& A0 = dyn.acceleration_about_base[0];
  ok = detail::solve_positive_definite_6x6(dyn.articulated[0], rhs, A0) && ok;
  // base: A0 = [w0dot; r0ddot - w0 x r0dot] at its own CoM
  kin.twist_rate[0].template head<3>() = A0.template head<3>();
  kin.twist_rate[0].template tail<3>() = A0.template tail<3>();
  detail::add_cross(kin.twist_rate[0].template tail<3>(), kin.twist[0].template head<3>(),
                    kin.twist[0].template tail<3>(), Scalar(1));
  u0dot.template head<3>().noalias() = R0.transpose() * A0.template head<3>();
  u0dot.template tail<3>() = kin.twist_rate[0].template tail<3>();
  for (int i = 1; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies[k];
    const auto p = static_cast<std::size_t>(b.parent);
    Vector6<Scalar>& A = dyn.acceleration_about_base[k];
    A = dyn.acceleration_about_base[p] + dyn.bias_acceleration[k];
    if (b.coordinate >= 0) {
      const int c = b.coordinate;
      const Scalar qdd = (dyn.articulated_force[k] - dyn.articulated_motion[k].dot(A)) / dyn.pivot[k];
      umdot(c) = qdd;
      ok = ok && Eigen::numext::isfinite(qdd);
      A += dyn.motion_about_base[k] * qdd;
    }
    // the twist rate: [A_w; A_v + A_w x (r - o) + w x rdot]
    Vector6<Scalar>& td = kin.twist_rate[k];
    td = A;
    detail::add_cross(td.template tail<3>(), A.template head<3>(), kin.r[k] - o, Scalar(1));
    detail::add_cross(td.template tail<3>(), kin.twist[k].template head<3>(), kin.twist[k].template tail<3>(), Scalar(1));
  }
  return ok && A0.allFinite();
}

/// The same accelerations through the dense equation of motion: H by generalized_inertia,
/// C u - N^T wF by inverse_dynamics at zero acceleration, then a Cholesky solve of
/// H udot = tau - (C u - N^T wF) in `dense` (O(n^3), and (6 + n)^2 scalars of workspace). For
/// comparison and tests; prefer forward_dynamics. Writes the twist rates into kin.twist_rate.
/// Returns false when H is not positive definite or the result is not finite.
template <class Scalar, int N, int NB, class DT0, class DTm, class DF0, class DFm, class D0d, class DMd>
bool forward_dynamics_cholesky(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                               DynamicsData<Scalar, N, NB>& dyn, DenseDynamicsData<Scalar, N>& dense,
                               const Eigen::MatrixBase<DT0>& tau0, const Eigen::MatrixBase<DTm>& taum,
                               const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm, D0d&& u0dot,
                               DMd&& umdot) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<DMd>::RowsAtCompileTime == Dynamic) umdot.derived().resize(nq);
  eigen_assert(dense.rhs.size() == 6 + nq && taum.size() == nq);
  generalized_inertia(model, kin, dyn, dense.generalized_inertia);
  inverse_dynamics(model, kin, dyn, Vector6<Scalar>::Zero(), VectorN<Scalar, N>::Zero(nq), wF0, wFm,
                   dense.rhs.template head<6>(), dense.rhs.tail(nq));
  dense.rhs.template head<6>() = tau0 - dense.rhs.template head<6>();
  dense.rhs.tail(nq) = taum - dense.rhs.tail(nq);
  dense.cholesky.compute(dense.generalized_inertia);
  dense.cholesky.solveInPlace(dense.rhs);
  u0dot = dense.rhs.template head<6>();
  umdot = dense.rhs.tail(nq);
  accelerations(model, kin, u0dot, umdot);
  return dense.cholesky.info() == Eigen::Success && dense.rhs.allFinite();
}

}  // namespace spart
