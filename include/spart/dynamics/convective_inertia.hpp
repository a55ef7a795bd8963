// spart/dynamics/convective_inertia.hpp - the convective inertia matrix C = N^T (M Ndot + Mdot N)
// by a recursion over the tree (SPART: CIM; paper Eq. 40, 45), never forming N or Ndot.
#pragma once

#include "spart/dynamics/composite_inertia.hpp"

namespace spart {

namespace detail {

/// Subtree sums about each body i (root of the subtree, CoM r_i, velocity v_i) that column
/// j of C needs: l_i = sum m (v - v_i) and Q_i = K_i + tr(G_i) 1 - G_i, the torque per unit
/// p^omega of the terms sum [omega x] I p^omega + sum m (r - r_i) x (p^omega x (v - v_i)),
/// with G_i = sum m (v - v_i)(r - r_i)^T and K_i = sum [omega x] I. Q is linear in (K, G), so it
/// is summed directly: a child's G gains D = l d^T + nu h^T when shifted to its parent, and Q
/// gains tr(D) 1 - D. One inward pass; composite_inertias must have run.
template <class Scalar, int N, int NB>
void velocity_composites(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                         DynamicsData<Scalar, N, NB>& dyn) noexcept {
  const int nb = model.num_bodies();
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    dyn.relative_momentum[k].setZero();
    const Vector3<Scalar> w = kin.twist[k].template head<3>();
    for (int c = 0; c < 3; ++c) assign_cross(dyn.convective_moment[k].col(c), w, kin.inertia[k].col(c));  // [w x] I
    // Omega_i p_i
    assign_cross(dyn.motion_rate[k].template head<3>(), w, dyn.motion[k].template head<3>());
    assign_cross(dyn.motion_rate[k].template tail<3>(), w, dyn.motion[k].template tail<3>());
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const auto p = static_cast<std::size_t>(model.bodies()[k].parent);
    const Vector3<Scalar> d = kin.r[k] - kin.r[p];
    const Vector3<Scalar> nu = kin.twist[k].template tail<3>() - kin.twist[p].template tail<3>();
    const RigidInertia<Scalar>& c = dyn.composite[k];
    // shift the child's sums from (r_k, v_k) to (r_p, v_p), each entry written once
    const Vector3<Scalar> h = c.first_moment + c.mass * d;
    const Vector3<Scalar>& l = dyn.relative_momentum[k];
    const Scalar trace = l(0) * d(0) + l(1) * d(1) + l(2) * d(2) + nu(0) * h(0) + nu(1) * h(1) + nu(2) * h(2);
    for (int col = 0; col < 3; ++col)
      for (int row = 0; row < 3; ++row)
        dyn.convective_moment[p](row, col) += dyn.convective_moment[k](row, col) - l(row) * d(col) - nu(row) * h(col) +
                                              (row == col ? trace : Scalar(0));
    dyn.relative_momentum[p] += l + c.mass * nu;
  }
}

/// Sum over the subtree of body k of the wrenches (M Ndot + Mdot N) for one column of N whose
/// twist at r_k has rate-of-direction a (angular), b (linear) and direction c (angular):
/// per body [I a + [omega x] I c; m (b + a x (r - r_k) + c x (v - v_k))], summed about r_k.
template <class Scalar>
SPART_ALWAYS_INLINE Vector6<Scalar> convective_wrench(const RigidInertia<Scalar>& M, const Matrix3<Scalar>& Q,
                                                      const Vector3<Scalar>& l, const Vector3<Scalar>& a,
                                                      const Vector3<Scalar>& b, const Vector3<Scalar>& c) noexcept {
  const Matrix3<Scalar>& I = M.rotational;
  const Vector3<Scalar>& h = M.first_moment;
  Vector6<Scalar> w;  // coefficient by coefficient (see assign_cross)
  for (int r = 0; r < 3; ++r) {
    const int r1 = (r + 1) % 3, r2 = (r + 2) % 3;
    w(r) = I(r, 0) * a(0) + I(r, 1) * a(1) + I(r, 2) * a(2) + Q(r, 0) * c(0) + Q(r, 1) * c(1) + Q(r, 2) * c(2) +
           (h(r1) * b(r2) - h(r2) * b(r1));
    w(3 + r) = M.mass * b(r) + (a(r1) * h(r2) - a(r2) * h(r1)) + (c(r1) * l(r2) - c(r2) * l(r1));
  }
  return w;
}

}  // namespace detail

/// Blocks of C = [C0 C0m; Cm0 Cm] (Eq. 40, 45) with SPART's Mdot_i = diag(omega_i x I_i, 0)
/// (Eq. 32), so that C u is the exact velocity-product force and Hdot = C + C^T.
/// Column j of N is the twist p_j carried rigidly to every body of j's subtree; its rate
/// involves only p_j, Omega_j p_j and the velocities relative to body j, so each column's wrench
/// sum over a subtree follows from the subtree sums (mass, first moment, inertia,
/// velocity_composites). Entry (i, j), i an ancestor of j: that wrench, shifted to the base
/// CoM, against p_i carried there; i a descendant: body i's subtree sums with j's column
/// carried to i, split at the base CoM too. O(n) shifts and n * depth short dot products.
/// The base's translation columns are zero (P0's lower block is constant).
/// Fills the composite fields of dyn and motion_at_base, motion_rate_at_base. Needs
/// forward_kinematics, link_inertias and velocities.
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
    const Matrix3<Scalar>& Q = dyn.convective_moment[0];
    for (int l = 0; l < 3; ++l) {
      const Vector3<Scalar> c = R0.col(l), a = w0.cross(c);
      const Vector6<Scalar> W = detail::convective_wrench(dyn.composite[0], Q, dyn.relative_momentum[0], a,
                                                          Vector3<Scalar>::Zero().eval(), c);
      detail::multiply_to(R0.transpose(), W.template head<3>(), C0.col(l).template head<3>());
      C0.col(l).template tail<3>() = W.template tail<3>();
    }
  }
  for (int k = 1; k < model.num_bodies(); ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const int ck = model.bodies()[kk].coordinate;
    if (ck < 0) continue;
    const RigidInertia<Scalar>& M = dyn.composite[kk];
    const Matrix3<Scalar>& Q = dyn.convective_moment[kk];
    const Vector3<Scalar>& l = dyn.relative_momentum[kk];
    const Vector6<Scalar>& p = dyn.motion[kk];
    const Vector3<Scalar> pw = p.template head<3>(), pv = p.template tail<3>();
    const Vector3<Scalar> a_k = dyn.motion_rate[kk].template head<3>(), b_k = dyn.motion_rate[kk].template tail<3>();
    const Vector3<Scalar> dr = kin.r[kk] - kin.r[0], dv = vel(kk) - vel(0);
    // Column k carried to r0 (its twist and the rate of that twist), for the rows below k.
    dyn.motion_at_base[kk] = shift_twist(p, -dr);
    Vector6<Scalar>& rate0 = dyn.motion_rate_at_base[kk];
    rate0.template head<3>() = a_k;
    rate0.template tail<3>() = b_k + dr.cross(a_k) + dv.cross(pw);
    // Column k: its wrench about r_k; C(k, k) there, the rows above k from it shifted to r0
    // (a rigid shift keeps the power, so C(s, k) = (p_s at r0) . (W at r0)).
    const Vector6<Scalar> W = detail::convective_wrench(M, Q, l, a_k, b_k, pw);
    Cm(ck, ck) = detail::dot6(p, W);
    const Vector6<Scalar> W0 = shift_wrench(W, dr);
    detail::multiply_to(R0.transpose(), W0.template head<3>(), C0m.col(ck).template head<3>());
    C0m.col(ck).template tail<3>() = W0.template tail<3>();
    // Row k against a column s carried to k, with a, b', c its rate and direction:
    // C(k, s) = alpha.a + beta.b' + gamma.c, b' = b + a x (r_k - r_s) + c x (v_k - v_s). Split at
    // r0: C(k, s) = a.x + c.y + beta.b0 with x, y from row k and b0 the linear rate of column s
    // carried to r0 (rate0 above): nine products per entry.
    const Vector6<Scalar> alpha_beta = M.apply(p);
    const Vector3<Scalar> alpha = alpha_beta.template head<3>(), beta = alpha_beta.template tail<3>();
    const Vector3<Scalar> gamma = Q.transpose() * pw + l.cross(pv);
    const Vector3<Scalar> x = alpha + dr.cross(beta), y = gamma + dv.cross(beta);
    // Base column l: a = w0 x e_l, c = e_l (e_l = R0 column l), b0 = 0: C(k, l) = e_l.(x x w0 + y).
    Cm0.row(ck).template head<3>().noalias() = (R0.transpose() * (x.cross(w0) + y)).transpose();
    for (int s = model.bodies()[kk].parent; s > 0; s = model.bodies()[static_cast<std::size_t>(s)].parent) {
      const auto ks = static_cast<std::size_t>(s);
      const int cs = model.bodies()[ks].coordinate;
      if (cs < 0) continue;
      const Vector6<Scalar>& p0 = dyn.motion_at_base[ks];
      const Vector6<Scalar>& q0 = dyn.motion_rate_at_base[ks];
      Cm(cs, ck) = detail::dot6(p0, W0);
      Cm(ck, cs) = q0(0) * x(0) + q0(1) * x(1) + q0(2) * x(2) + q0(3) * beta(0) + q0(4) * beta(1) +
                   q0(5) * beta(2) + p0(0) * y(0) + p0(1) * y(1) + p0(2) * y(2);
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
