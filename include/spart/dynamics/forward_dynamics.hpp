// spart/dynamics/forward_dynamics.hpp - forward dynamics in O(n) by the articulated-body
// recursion of the decoupled natural orthogonal complement (DeNOC; SPART: FD), and the
// dense route through H and a Cholesky solve for comparison.
#pragma once

#include "spart/dynamics/force_frames.hpp"
#include "spart/dynamics/generalized_inertia.hpp"
#include "spart/dynamics/inverse_dynamics.hpp"
#include "spart/dynamics/solve_6x6.hpp"

#include <Eigen/Cholesky>

namespace spart {

/// Accelerations u0dot = [base-frame angular; inertial CoM linear] and umdot produced by the
/// base generalized force tau0 = [torque, base frame; force, inertial], the joint forces taum
/// and the external wrenches wF0, wFm (as for inverse_dynamics), i.e. the solution of
/// H udot = tau + N^T wF - C u, without forming or factorizing H. Three passes over the tree:
///  1. outward: the velocity-product part of each twist rate, beta_i = Bdot_ip t_p + Omega_i p_i qdot_i
///     (Eq. 23 without the accelerations), and each body's own M_i, Mdot_i t_i - wF_i;
///  2. inward: articulated inertias M^_i = M_i + sum_c B_ci^T (M^_c - psi_c psi_c^T / d_c) B_ci with
///     psi_c = M^_c p_c, d_c = p_c^T psi_c, and their bias wrenches (fixed joints pass M^_c whole);
///  3. base: (P0^T M^_0 P0) u0dot = tau0 - P0^T eta_0 (6x6 L D L^T: solve_positive_definite_6x6);
///     outward: for each body
///     qddot_i = (tau_i - p_i^T eta_i - psi_i^T (B_ip tdot_p + beta_i)) / d_i, tdot_i = ... + p_i qddot_i.
/// B and Bdot are applied as shifts (cross products); O(n). Writes the twist rates into
/// kin.twist_rate and the articulated quantities into dyn. Needs update_kinematics (or
/// forward_kinematics, link_inertias and velocities). Returns false when a pivot d_i or the base block is
/// not positive (a joint that moves no inertia) or the result is not finite; the outputs are
/// then unreliable (a zero pivot makes every output NaN).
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
  bool ok = true;
  // 1. outward: own inertia and bias of every body, velocity-product accelerations
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const Vector3<Scalar> w = kin.twist[k].template head<3>();
    Matrix6<Scalar>& X = dyn.articulated[k];
    X.setZero();
    X.template topLeftCorner<3, 3>() = kin.inertia[k];
    X.template bottomRightCorner<3, 3>().diagonal().setConstant(b.mass);
    Vector6<Scalar>& eta = dyn.wrench[k];
    Vector3<Scalar> Iw;
    detail::multiply_to(kin.inertia[k], w, Iw);
    eta.template head<3>() = w.cross(Iw);
    eta.template tail<3>().setZero();
    if (i == 0) {
      eta -= wF0;
      continue;
    }
    eta -= wFm.col(i - 1);
    const auto p = static_cast<std::size_t>(b.parent);
    dyn.motion[k] = joint_twist_vector(model, kin, i);
    Vector6<Scalar>& beta = dyn.bias_acceleration[k];
    beta.template head<3>().setZero();
    beta.template tail<3>() =
        kin.twist[p].template head<3>().cross(kin.twist[k].template tail<3>() - kin.twist[p].template tail<3>());
    if (b.coordinate >= 0) {
      const Scalar qd = um(b.coordinate);
      beta.template head<3>() += w.cross(dyn.motion[k].template head<3>()) * qd;
      beta.template tail<3>() += w.cross(dyn.motion[k].template tail<3>()) * qd;
    }
  }
  // 2. inward: articulated inertias and bias wrenches
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    const Matrix6<Scalar>& X = dyn.articulated[k];
    Vector6<Scalar> z = dyn.wrench[k];
    z.noalias() += X * dyn.bias_acceleration[k];
    if (b.coordinate >= 0) {
      const int c = b.coordinate;
      Vector6<Scalar>& psi = dyn.articulated_motion[k];
      psi.noalias() = X * dyn.motion[k];
      const Scalar d = dyn.motion[k].dot(psi);
      dyn.pivot[k] = d;
      ok = ok && d > Scalar(0);
      const Scalar u = taum(c) - dyn.motion[k].dot(dyn.wrench[k]);
      dyn.articulated_force[k] = u;
      z += psi * ((u - psi.dot(dyn.bias_acceleration[k])) / d);
      const Scalar inverse_d = Scalar(1) / d;  // X - psi psi^T / d, shifted without forming it
      detail::add_shifted_inertia_of([&X, &psi, inverse_d](int r, int cl) { return X(r, cl) - psi(r) * psi(cl) * inverse_d; },
                                     Vector3<Scalar>(kin.r[p] - kin.r[k]), dyn.articulated[p]);
    } else {
      add_shifted_inertia(X, Vector3<Scalar>(kin.r[p] - kin.r[k]), dyn.articulated[p]);
    }
    dyn.wrench[p] += shift_wrench(z, kin.r[k] - kin.r[p]);
  }
  // 3. base, then outward
  const Matrix3<Scalar>& R0 = kin.R[0];
  const Matrix6<Scalar>& X0 = dyn.articulated[0];
  Matrix6<Scalar> A0;
  A0.template topLeftCorner<3, 3>().noalias() = R0.transpose() * X0.template topLeftCorner<3, 3>() * R0;
  A0.template topRightCorner<3, 3>().noalias() = R0.transpose() * X0.template topRightCorner<3, 3>();
  A0.template bottomLeftCorner<3, 3>() = A0.template topRightCorner<3, 3>().transpose();
  A0.template bottomRightCorner<3, 3>() = X0.template bottomRightCorner<3, 3>();
  Vector6<Scalar> rhs = tau0;
  rhs.template head<3>().noalias() -= R0.transpose() * dyn.wrench[0].template head<3>();
  rhs.template tail<3>() -= dyn.wrench[0].template tail<3>();
  Vector6<Scalar> x;
  ok = detail::solve_positive_definite_6x6(A0, rhs, x) && ok;
  u0dot = x;
  kin.twist_rate[0].template head<3>().noalias() = R0 * x.template head<3>();
  kin.twist_rate[0].template tail<3>() = x.template tail<3>();
  for (int i = 1; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    Vector6<Scalar> a = shift_twist(kin.twist_rate[p], kin.r[k] - kin.r[p]) + dyn.bias_acceleration[k];
    if (b.coordinate >= 0) {
      const int c = b.coordinate;
      const Scalar qdd = (dyn.articulated_force[k] - dyn.articulated_motion[k].dot(a)) / dyn.pivot[k];
      umdot(c) = qdd;
      ok = ok && detail::is_finite(qdd);
      a += dyn.motion[k] * qdd;
    }
    kin.twist_rate[k] = a;
  }
  return ok && x.allFinite();
}

/// forward_dynamics with the applied forces in the given frames: tau0's force part and the
/// external wrenches each either inertial or fixed in their bodies (ForceFrames). They are
/// turned into inertial components (dyn.inertial_*) with the rotations of update_kinematics,
/// then forward_dynamics runs on them. Returns false as forward_dynamics does.
template <class Scalar, int N, int NB, class DT0, class DTm, class DF0, class DFm, class D0d, class DMd>
bool forward_dynamics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                      DynamicsData<Scalar, N, NB>& dyn, ForceFrames frames, const Eigen::MatrixBase<DT0>& tau0,
                      const Eigen::MatrixBase<DTm>& taum, const Eigen::MatrixBase<DF0>& wF0,
                      const Eigen::MatrixBase<DFm>& wFm, D0d&& u0dot, DMd&& umdot) noexcept {
  if (frames.all_inertial())
    return forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, std::forward<D0d>(u0dot), std::forward<DMd>(umdot));
  detail::inertial_forces(model, kin, dyn, frames, tau0, wF0, wFm);
  return forward_dynamics(model, kin, dyn, dyn.inertial_base_force, taum, dyn.inertial_base_wrench,
                          dyn.inertial_link_wrenches, std::forward<D0d>(u0dot), std::forward<DMd>(umdot));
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
