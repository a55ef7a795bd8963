// spart/dynamics/convective_inertia.hpp - the convective inertia matrix C = N^T (M Ndot + Mdot N)
// by a recursion over the tree (SPART: CIM; paper Eq. 40, 45), never forming N or Ndot.
#pragma once

#include "spart/dynamics/composite_inertia.hpp"

namespace spart {

namespace detail {

/// Subtree sums about each body i (root of the subtree, CoM r_i, velocity v_i) that column
/// j of C needs: l_i = sum m (v - v_i), G_i = sum m (v - v_i)(r - r_i)^T, K_i = sum [omega x] I.
/// One inward pass; composite_inertias must have run.
template <class Scalar, int N, int NB>
void velocity_composites(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                         DynamicsData<Scalar, N, NB>& dyn) noexcept {
  const int nb = model.num_bodies();
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    dyn.relative_momentum[k].setZero();
    dyn.velocity_moment[k].setZero();
    const Vector3<Scalar> w = kin.twist[k].template head<3>();
    for (int c = 0; c < 3; ++c) assign_cross(dyn.spin_inertia[k].col(c), w, kin.inertia[k].col(c));  // [w x] I
    // Omega_i p_i
    assign_cross(dyn.motion_rate[k].template head<3>(), w, dyn.motion[k].template head<3>());
    assign_cross(dyn.motion_rate[k].template tail<3>(), w, dyn.motion[k].template tail<3>());
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(model.bodies[k].parent);
    const Vector3<Scalar> d = kin.r[k] - kin.r[p];
    const Vector3<Scalar> nu = kin.twist[k].template tail<3>() - kin.twist[p].template tail<3>();
    const RigidInertia<Scalar>& c = dyn.composite[k];
    // shift the child's sums from (r_k, v_k) to (r_p, v_p), each entry written once
    const Vector3<Scalar> h = c.first_moment + c.mass * d;
    const Vector3<Scalar>& l = dyn.relative_momentum[k];
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row)
        dyn.velocity_moment[p](row, col) += dyn.velocity_moment[k](row, col) + l(row) * d(col) + nu(row) * h(col);
    dyn.relative_momentum[p] += l + c.mass * nu;
    dyn.spin_inertia[p] += dyn.spin_inertia[k];
  }
}

/// Q_i = K_i + tr(G_i) 1 - G_i: the torque per unit p^omega of the terms
/// sum [omega x] I p^omega + sum m (r - r_i) x (p^omega x (v - v_i)).
template <class Scalar, int N, int NB>
Matrix3<Scalar> convective_moment(const DynamicsData<Scalar, N, NB>& dyn, std::size_t k) noexcept {
  Matrix3<Scalar> Q = dyn.spin_inertia[k] - dyn.velocity_moment[k];
  Q.diagonal().array() += dyn.velocity_moment[k].trace();
  return Q;
}

/// Sum over the subtree of body k of the wrenches (M Ndot + Mdot N) for one column of N whose
/// twist at r_k has rate-of-direction a (angular), b (linear) and direction c (angular):
/// per body [I a + [omega x] I c; m (b + a x (r - r_k) + c x (v - v_k))], summed about r_k.
template <class Scalar>
Vector6<Scalar> convective_wrench(const RigidInertia<Scalar>& M, const Matrix3<Scalar>& Q, const Vector3<Scalar>& l,
                                  const Vector3<Scalar>& a, const Vector3<Scalar>& b,
                                  const Vector3<Scalar>& c) noexcept {
  Vector6<Scalar> w;
  w.template head<3>().noalias() = M.rotational * a + Q * c;
  add_cross(w.template head<3>(), M.first_moment, b, Scalar(1));
  w.template tail<3>() = M.mass * b;
  add_cross(w.template tail<3>(), a, M.first_moment, Scalar(1));
  add_cross(w.template tail<3>(), c, l, Scalar(1));
  return w;
}

}  // namespace detail

/// Blocks of C = [C0 C0m; Cm0 Cm] (Eq. 40, 45) with SPART's Mdot_i = diag(omega_i x I_i, 0)
/// (Eq. 32), so that C u is the exact velocity-product force and Hdot = C + C^T.
/// Column j of N is the twist p_j carried rigidly to every body of j's subtree; its rate
/// involves only p_j, Omega_j p_j and the velocities relative to body j, so each column's wrench
/// sum over a subtree follows from the subtree sums (mass, first moment, inertia,
/// velocity_composites). Entry (i, j), i an ancestor of j: that wrench walked down to i;
/// i a descendant: body i's subtree sums with j's column carried to i. O(n * depth).
/// The base's translation columns are zero (P0's lower block is constant).
/// Fills the composite fields of dyn. Needs forward_kinematics, link_inertias and velocities.
template <class Scalar, int N, int NB, class D0, class D0m, class Dm0, class Dm>
void convective_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                        DynamicsData<Scalar, N, NB>& dyn, D0&& C0,
                        D0m&& C0m, Dm0&& Cm0,
                        Dm&& Cm) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<D0m>::ColsAtCompileTime == Dynamic) C0m.derived().resize(6, nq);
  if constexpr (detail::Plain<Dm0>::RowsAtCompileTime == Dynamic) Cm0.derived().resize(nq, 6);
  if constexpr (detail::Plain<Dm>::RowsAtCompileTime == Dynamic || detail::Plain<Dm>::ColsAtCompileTime == Dynamic) Cm.derived().resize(nq, nq);
  composite_inertias(model, kin, dyn);
  detail::velocity_composites(model, kin, dyn);
  const Matrix3<Scalar>& R0 = kin.R[0];
  const Vector3<Scalar> w0 = kin.twist[0].template head<3>();
  const auto vel = [&kin](std::size_t k) -> Vector3<Scalar> { return kin.twist[k].template tail<3>(); };

  // Base columns: p = [R0 e_l; 0] (l < 3), rate [omega_0 x R0 e_l; 0]; translation columns vanish.
  C0.setZero();
  Cm0.setZero();
  Cm.setZero();
  {
    const Matrix3<Scalar> Q = detail::convective_moment(dyn, 0);
    for (int l = 0; l < 3; ++l) {
      const Vector3<Scalar> c = R0.col(l), a = w0.cross(c);
      const Vector6<Scalar> W = detail::convective_wrench(dyn.composite[0], Q, dyn.relative_momentum[0], a,
                                                          Vector3<Scalar>::Zero().eval(), c);
      C0.col(l).template head<3>().noalias() = R0.transpose() * W.template head<3>();
      C0.col(l).template tail<3>() = W.template tail<3>();
    }
  }
  for (int k = 1; k < model.num_bodies(); ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const int ck = model.bodies[kk].coordinate;
    if (ck < 0) continue;
    const RigidInertia<Scalar>& M = dyn.composite[kk];
    const Matrix3<Scalar> Q = detail::convective_moment(dyn, kk);
    const Vector3<Scalar>& l = dyn.relative_momentum[kk];
    const Vector3<Scalar> pw = dyn.motion[kk].template head<3>(), pv = dyn.motion[kk].template tail<3>();
    // Row k against a column s carried to k: C(k, s) = alpha.a + beta.b' + gamma.c
    const Vector6<Scalar> alpha_beta = M.apply(dyn.motion[kk]);
    const Vector3<Scalar> alpha = alpha_beta.template head<3>(), beta = alpha_beta.template tail<3>();
    const Vector3<Scalar> gamma = Q.transpose() * pw + l.cross(pv);
    // Column k: its wrench about r_k, walked towards the base.
    Vector6<Scalar> W = detail::convective_wrench(M, Q, l, Vector3<Scalar>(dyn.motion_rate[kk].template head<3>()),
                                                  Vector3<Scalar>(dyn.motion_rate[kk].template tail<3>()), pw);
    Cm(ck, ck) = dyn.motion[kk].dot(W);
    int i = k;
    while (i > 0) {
      const auto ki = static_cast<std::size_t>(i);
      const int s = model.bodies[ki].parent;
      const auto ks = static_cast<std::size_t>(s);
      detail::add_cross(W.template head<3>(), kin.r[ki] - kin.r[ks], W.template tail<3>(), Scalar(1));  // shift_wrench, in place
      if (s == 0) {
        C0m.col(ck).template head<3>().noalias() = R0.transpose() * W.template head<3>();
        C0m.col(ck).template tail<3>() = W.template tail<3>();
        // Base column l: a = w0 x e_l, c = e_l (e_l = R0 column l), b' = a x dr + e_l x dv, so
        // C(k, l) = a.(alpha + dr x beta) + e_l.(gamma + dv x beta) = e_l.(x x w0 + y): one row.
        const Vector3<Scalar> x = alpha + (kin.r[kk] - kin.r[0]).cross(beta);
        const Vector3<Scalar> y = gamma + (vel(kk) - vel(0)).cross(beta);
        Cm0.row(ck).template head<3>().noalias() = (R0.transpose() * (x.cross(w0) + y)).transpose();
      } else if (model.bodies[ks].coordinate >= 0) {
        const int cs = model.bodies[ks].coordinate;
        Cm(cs, ck) = dyn.motion[ks].dot(W);
        const Vector3<Scalar> dr = kin.r[kk] - kin.r[ks], dv = vel(kk) - vel(ks);
        const Vector3<Scalar> a = dyn.motion_rate[ks].template head<3>(), c = dyn.motion[ks].template head<3>();
        const Vector3<Scalar> b = dyn.motion_rate[ks].template tail<3>() + a.cross(dr) + c.cross(dv);
        Cm(ck, cs) = alpha.dot(a) + beta.dot(b) + gamma.dot(c);
      }
      i = s;
    }
  }
}

/// The full (6 + n) x (6 + n) C (a Dynamic output is resized if needed).
template <class Scalar, int N, int NB, class Derived>
void convective_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                        DynamicsData<Scalar, N, NB>& dyn, Derived&& C) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<Derived>::RowsAtCompileTime == Dynamic || detail::Plain<Derived>::ColsAtCompileTime == Dynamic)
    C.derived().resize(6 + nq, 6 + nq);
  convective_inertia(model, kin, dyn, C.template topLeftCorner<6, 6>(), C.topRightCorner(6, nq),
                     C.bottomLeftCorner(nq, 6), C.bottomRightCorner(nq, nq));
}

}  // namespace spart
