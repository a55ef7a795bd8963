// spart/dynamics/inverse_dynamics_derivatives.hpp - the partial derivatives of flying-base
// inverse dynamics with respect to the configuration, the velocities and the accelerations,
// by the chain rule through the Newton-Euler passes, O(n^2).
#pragma once

#include "spart/dynamics/derivatives_data.hpp"
#include "spart/dynamics/force_frames.hpp"
#include "spart/dynamics/inverse_dynamics.hpp"

namespace spart {

namespace detail {
/// The joint-force vector [tau0; taum]'s two parts as the expressions inverse_dynamics writes.
template <int N, class Derived>
auto joint_part(Eigen::MatrixBase<Derived>& v, int nq) noexcept {
  if constexpr (N == Dynamic) return v.segment(6, nq);
  else { (void)nq; return v.template segment<N>(6); }
}

/// The subtree wrench derivatives of one motion column (docs/dynamics.md, "Derivatives"):
/// M psi_ddot + B psi_dot - E omega (along a coordinate) and M d + B s (along its rate), with
/// B = [wrench_by_twist, 0; -2 [momentum x], 0] and E = [load_moment; [load_force x]] of the subtree.
template <class Scalar, int N, int NB>
struct SubtreeWrenchRates {
  const DerivativesData<Scalar, N, NB>& d;
  std::size_t k;
  Vector6<Scalar> by_twist(const Vector6<Scalar>& psi) const noexcept {
    Vector6<Scalar> out;
    out.template head<3>().noalias() = d.wrench_by_twist[k] * psi.template head<3>();
    out.template tail<3>() = Scalar(-2) * d.momentum[k].cross(psi.template head<3>());
    return out;
  }
  Vector6<Scalar> load(const Vector3<Scalar>& w) const noexcept {
    Vector6<Scalar> out;
    out.template head<3>().noalias() = d.load_moment[k] * w;
    out.template tail<3>() = d.load_force[k].cross(w);
    return out;
  }
  /// Row factors of the subtree's own joint rows: M s, B^T s (angular part; its linear part is
  /// zero) and E^T s.
  void row_factors(const Vector6<Scalar>& s, Vector6<Scalar>& Ms, Vector3<Scalar>& Bs, Vector3<Scalar>& Es) const noexcept {
    d.inertia[k].apply_to(s, Ms);
    Bs.noalias() = d.wrench_by_twist[k].transpose() * s.template head<3>();
    Bs += Scalar(2) * d.momentum[k].cross(s.template tail<3>());
    Es.noalias() = d.load_moment[k].transpose() * s.template head<3>();
    Es -= d.load_force[k].cross(s.template tail<3>());
  }
};
}  // namespace detail

namespace detail {
/// inverse_dynamics_derivatives with the external wrenches wF0, wFm in inertial components, and
/// the frame they are fixed in: ForceFrame::body when they were turned from their bodies' frames
/// at this configuration, so that in a frame moving with a subtree they do not change and add
/// nothing to E.
template <class Scalar, int N, int NB, class D0d, class DMd, class DF0, class DFm, class DQ, class DU, class DH>
void inverse_dynamics_derivatives(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                  DynamicsData<Scalar, N, NB>& dyn, DerivativesData<Scalar, N, NB>& work,
                                  const Eigen::MatrixBase<D0d>& u0dot, const Eigen::MatrixBase<DMd>& umdot,
                                  const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm,
                                  ForceFrame wrench_frame, DQ& dtau_dq, DU& dtau_du, DH* dtau_dudot) noexcept {
  const int nb = model.num_bodies(), nq = model.num_coordinates(), nu = 6 + nq;
  if constexpr (detail::Plain<DQ>::RowsAtCompileTime == Dynamic || detail::Plain<DQ>::ColsAtCompileTime == Dynamic)
    dtau_dq.derived().resize(nu, nu);
  if constexpr (detail::Plain<DU>::RowsAtCompileTime == Dynamic || detail::Plain<DU>::ColsAtCompileTime == Dynamic)
    dtau_du.derived().resize(nu, nu);
  if constexpr (detail::Plain<DH>::RowsAtCompileTime == Dynamic || detail::Plain<DH>::ColsAtCompileTime == Dynamic)
    if (dtau_dudot) dtau_dudot->derived().resize(nu, nu);
  eigen_assert(dtau_dq.rows() == nu && dtau_dq.cols() == nu && dtau_du.rows() == nu && dtau_du.cols() == nu);
  eigen_assert(!dtau_dudot || (dtau_dudot->rows() == nu && dtau_dudot->cols() == nu));
  eigen_assert(static_cast<int>(work.twist.size()) == nb && work.tau.size() == nu);
  {
    auto taum = detail::joint_part<N>(work.tau, nq);
    inverse_dynamics(model, kin, dyn, u0dot, umdot, wF0, wFm, work.tau.template head<6>(), taum);
  }
  const Vector3<Scalar> o = kin.r[0];
  // 1. each body about o: twist, twist rate, inertia, B's 3x3 block, momentum, loads
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Scalar m = model.bodies()[k].mass;
    const Vector3<Scalar> c = kin.r[k] - o;
    const Vector3<Scalar> w = kin.twist[k].template head<3>(), vc = kin.twist[k].template tail<3>();
    const Vector3<Scalar> dw = kin.twist_rate[k].template head<3>();
    Vector6<Scalar>& t = work.twist[k];
    t.template head<3>() = w;
    t.template tail<3>() = vc + c.cross(w);
    work.twist_rate[k].template head<3>() = dw;
    work.twist_rate[k].template tail<3>() = kin.twist_rate[k].template tail<3>() + vc.cross(w) + c.cross(dw);
    RigidInertia<Scalar>& M = work.inertia[k];
    M.mass = m;
    M.first_moment = m * c;
    M.rotational = kin.inertia[k];  // + m (|c|^2 1 - c c^T): the inertia about o
    M.rotational.noalias() -= M.first_moment * c.transpose();
    M.rotational.diagonal().array() += m * c.squaredNorm();
    // B = [w x]* M - M [w x] + [. x]* (M t): with h = m c and v = t's linear part, its only
    // nonzero blocks are [w x] J - J [w x] - [v x][h x] - [h x][v x] - [(J w + h x v) x] and
    // -2 [m vc x] below it (the derivative of M tdot + t x* M t along the twist). J is
    // symmetric, so the first two are X + X^T with X = [w x] J, and [a x][b x] = b a^T - (a.b) 1.
    const Vector3<Scalar> v = t.template tail<3>(), h = M.first_moment;
    Matrix3<Scalar>& Bk = work.wrench_by_twist[k];
    for (int col = 0; col < 3; ++col) detail::assign_cross(Bk.col(col), w, M.rotational.col(col));
    Bk += Bk.transpose().eval();
    Bk.noalias() -= h * v.transpose();
    Bk.noalias() -= v * h.transpose();
    Bk.diagonal().array() += Scalar(2) * v.dot(h);
    Bk -= skew(Vector3<Scalar>(M.rotational * w + h.cross(v)));
    work.momentum[k] = m * vc;
    // E's top block [n x] + [(r - o) x][f x] = [n x] + f c^T - (c.f) 1; loads fixed in their
    // bodies move with them and add nothing
    const Vector6<Scalar> load = wrench_frame == ForceFrame::body ? Vector6<Scalar>::Zero()
                                 : i == 0              ? Vector6<Scalar>(wF0)
                                                       : Vector6<Scalar>(wFm.col(i - 1));
    const Vector3<Scalar> f = load.template tail<3>();
    work.load_moment[k] = skew(Vector3<Scalar>(load.template head<3>()));
    work.load_moment[k].noalias() += f * c.transpose();
    work.load_moment[k].diagonal().array() -= c.dot(f);
    work.load_force[k] = f;
  }
  // 2. inward: subtree sums (all about the one point o)
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i), p = static_cast<std::size_t>(model.bodies()[k].parent);
    work.inertia[p].mass += work.inertia[k].mass;
    work.inertia[p].first_moment += work.inertia[k].first_moment;
    work.inertia[p].rotational += work.inertia[k].rotational;
    work.wrench_by_twist[p] += work.wrench_by_twist[k];
    work.momentum[p] += work.momentum[k];
    work.load_moment[p] += work.load_moment[k];
    work.load_force[p] += work.load_force[k];
  }
  // 3. each joint: its motion vector about o, the derivatives of its subtree's motion, the
  //    subtree's wrench changes (its column below the diagonal) and its row factors
  for (int i = 1; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    if (b.coordinate < 0) continue;
    const auto p = static_cast<std::size_t>(b.parent);
    const Vector6<Scalar> s = shift_twist(joint_twist_vector(model, kin, i), Vector3<Scalar>(o - kin.r[k]));
    work.motion[k] = s;
    const Vector6<Scalar> psi_dot = cross_motion(work.twist[p], s);
    const Vector6<Scalar> psi_ddot = cross_motion(work.twist_rate[p], s) + cross_motion(work.twist[p], psi_dot);
    work.twist_by_q[k] = psi_dot;
    work.twist_rate_by_q[k] = psi_ddot;
    const detail::SubtreeWrenchRates<Scalar, N, NB> subtree{work, k};
    const Vector6<Scalar> F = shift_wrench(dyn.wrench[k], Vector3<Scalar>(kin.r[k] - o));
    work.wrench_by_q[k] = work.inertia[k].apply(psi_ddot) + subtree.by_twist(psi_dot) - subtree.load(s.template head<3>()) +
                          cross_force(s, F);
    work.wrench_by_u[k] = Scalar(2) * work.inertia[k].apply(psi_dot) + subtree.by_twist(s);
    subtree.row_factors(s, work.row_inertia[k], work.row_wrench_by_twist[k], work.row_load[k]);
  }
  // the base's six columns: S0 = diag(R0, 1) about o = r0; a turn dtheta moves the system
  // about r0 (Psi_dot = [0; v0 x w], Psi_ddot = [0; a0 x w], rate column [w0 x w; 2 v0 x w],
  // w = R0 dtheta), a shift dr0 changes nothing in the system's own frame, nor does a change of
  // the base's linear velocity (every body's moves by the same vector): the columns of dr0 and
  // v0 are zero. By x . (a x w) = w . (x x a), a row's entries in the turn's columns are
  // R0^T times one 3-vector: for row factors (Ms, Bs, Es), dq: Ms_lin x a0 - Es and
  // du: Ms_ang x w0 + 2 Ms_lin x v0 + Bs.
  const Matrix3<Scalar>& R0 = kin.R[0];
  const Vector3<Scalar> w0 = work.twist[0].template head<3>(), v0 = kin.twist[0].template tail<3>();
  const Vector3<Scalar> a0 = u0dot.template tail<3>();
  const auto turn_columns = [&](const Vector6<Scalar>& Ms, const Vector3<Scalar>& Bs, const Vector3<Scalar>& Es,
                                Vector3<Scalar>& by_q, Vector3<Scalar>& by_u) {
    Vector3<Scalar> g, h, t;
    detail::assign_cross(g, Ms.template tail<3>(), a0);
    g -= Es;
    detail::assign_cross(h, Ms.template head<3>(), w0);
    detail::assign_cross(t, Ms.template tail<3>(), v0);
    h += Scalar(2) * t + Bs;
    by_q.noalias() = R0.transpose() * g;
    by_u.noalias() = R0.transpose() * h;
  };
  dtau_dq.setZero();  // entries between joints on different branches stay zero
  dtau_du.setZero();
  if (dtau_dudot) dtau_dudot->setZero();
  // 4. the entries: rows i against the columns on i's path (and, mirrored in the index pair,
  //    those rows against column i)
  for (int i = 1; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int ci = model.bodies()[k].coordinate;
    if (ci < 0) continue;
    const int ri = 6 + ci;
    const Vector6<Scalar>& Ms = work.row_inertia[k];
    const Vector3<Scalar>& Bs = work.row_wrench_by_twist[k];
    const Vector3<Scalar>& Es = work.row_load[k];
    for (int j = i; j > 0; j = model.bodies()[static_cast<std::size_t>(j)].parent) {
      const auto kj = static_cast<std::size_t>(j);
      const int cj = model.bodies()[kj].coordinate;
      if (cj < 0) continue;
      const int rj = 6 + cj;
      const Vector6<Scalar>& s = work.motion[kj];
      const Vector6<Scalar>& psi_dot = work.twist_by_q[kj];
      dtau_dq(ri, rj) = detail::dot6(Ms, work.twist_rate_by_q[kj]) + Bs.dot(psi_dot.template head<3>()) -
                        Es.dot(s.template head<3>());
      dtau_du(ri, rj) = Scalar(2) * detail::dot6(Ms, psi_dot) + Bs.dot(s.template head<3>());
      if (dtau_dudot) (*dtau_dudot)(ri, rj) = (*dtau_dudot)(rj, ri) = detail::dot6(Ms, s);
      if (j != i) {
        dtau_dq(rj, ri) = detail::dot6(s, work.wrench_by_q[k]);
        dtau_du(rj, ri) = detail::dot6(s, work.wrench_by_u[k]);
      }
    }
    // the base columns of row i, and the base rows of column i: S0^T times the subtree's
    // wrench changes
    Vector3<Scalar> by_q, by_u;
    turn_columns(Ms, Bs, Es, by_q, by_u);
    dtau_dq.row(ri).template head<3>() = by_q.transpose();
    dtau_du.row(ri).template head<3>() = by_u.transpose();
    const Vector6<Scalar>& Fq = work.wrench_by_q[k];
    const Vector6<Scalar>& Fu = work.wrench_by_u[k];
    dtau_dq.col(ri).template head<3>().noalias() = R0.transpose() * Fq.template head<3>();
    dtau_dq.col(ri).template segment<3>(3) = Fq.template tail<3>();
    dtau_du.col(ri).template head<3>().noalias() = R0.transpose() * Fu.template head<3>();
    dtau_du.col(ri).template segment<3>(3) = Fu.template tail<3>();
    if (dtau_dudot) {
      Vector3<Scalar> turned;
      turned.noalias() = R0.transpose() * Ms.template head<3>();
      dtau_dudot->row(ri).template head<3>() = turned.transpose();
      dtau_dudot->col(ri).template head<3>() = turned;
      dtau_dudot->row(ri).template segment<3>(3) = Ms.template tail<3>().transpose();
      dtau_dudot->col(ri).template segment<3>(3) = Ms.template tail<3>();
    }
  }
  // 5. the base rows against the base columns, row r by the row factors of S0's column r; the
  //    linear rows also turn with the base: d(force)/dtheta gains w x F0's force
  const detail::SubtreeWrenchRates<Scalar, N, NB> system{work, 0};
  for (int r = 0; r < 6; ++r) {
    Vector6<Scalar> s = Vector6<Scalar>::Zero(), Ms;
    if (r < 3) s.template head<3>() = R0.col(r);
    else s(r) = Scalar(1);
    Vector3<Scalar> Bs, Es, by_q, by_u;
    system.row_factors(s, Ms, Bs, Es);
    turn_columns(Ms, Bs, Es, by_q, by_u);
    dtau_dq.row(r).template head<3>() = by_q.transpose();
    dtau_du.row(r).template head<3>() = by_u.transpose();
    if (dtau_dudot) {
      Vector3<Scalar> turned;
      turned.noalias() = R0.transpose() * Ms.template head<3>();
      dtau_dudot->row(r).template head<3>() = turned.transpose();
      dtau_dudot->row(r).template segment<3>(3) = Ms.template tail<3>().transpose();
    }
  }
  const Vector3<Scalar> f0 = dyn.wrench[0].template tail<3>();
  for (int c = 0; c < 3; ++c) {
    Vector3<Scalar> t;
    detail::assign_cross(t, R0.col(c), f0);
    dtau_dq.col(c).template segment<3>(3) += t;
  }
}

}  // namespace detail

/// Flying base: the derivatives of [tau0; taum] = inverse_dynamics(q, u, udot, wF) (tau0 =
/// [torque, base frame; force, inertial]) with respect to the configuration increment
/// delta = [dtheta; dr0; dqm] (R0 <- R0 exp([dtheta x]), dtheta in the base frame; r0 <- r0 + dr0;
/// qm <- qm + dqm), to u = [u0; um] and to udot (= H), each (6 + n) x (6 + n), with the external
/// wrenches wF0, wFm held fixed in the inertial frame at the centres of mass. The columns of
/// dr0 (in dtau_dq) and of the base's linear velocity (in dtau_du) are zero.
/// In one fixed frame (inertial axes, point o = r0), perturbing coordinate j moves j's subtree
/// rigidly along its motion vector s_j: in the subtree's own frame the twists change by
/// Psi_dot_j = t_parent x s_j and the twist rates by Psi_ddot_j + Psi_dot_j x t, so that the
/// subtree's wrench changes by M Psi_ddot + B Psi_dot - E omega_j, with M, B, E the subtree sums.
/// Entry (i, j), j on i's path to the base: s_i . (that, summed over i's subtree); j below i:
/// s_i . (j's subtree change + s_j x* F_j) (F_j: the wrench j's joint transmits). The velocity
/// columns are alike (docs/dynamics.md, "Derivatives"). O(n) per body, then a few 6-vector
/// products per entry along each joint's path: O(n depth).
/// Also writes tau into work.tau, the twist rates into kin.twist_rate and dyn as inverse_dynamics
/// does. Needs update_kinematics. Non-finite input propagates to the outputs. Dynamic outputs
/// are resized if needed.
template <class Scalar, int N, int NB, class D0d, class DMd, class DF0, class DFm, class DQ, class DU, class DH>
void inverse_dynamics_derivatives(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                  DynamicsData<Scalar, N, NB>& dyn, DerivativesData<Scalar, N, NB>& work,
                                  const Eigen::MatrixBase<D0d>& u0dot, const Eigen::MatrixBase<DMd>& umdot,
                                  const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm,
                                  DQ&& dtau_dq, DU&& dtau_du, DH&& dtau_dudot) noexcept {
  detail::inverse_dynamics_derivatives(model, kin, dyn, work, u0dot, umdot, wF0, wFm, ForceFrame::inertial, dtau_dq, dtau_du, &dtau_dudot);
}

/// inverse_dynamics_derivatives with the applied forces in the given frames (ForceFrames), as
/// inverse_dynamics with ForceFrames: wrenches fixed in their bodies turn with them as the
/// configuration changes, and with frames.base_force = body the rows of tau0's force are those
/// of R0^T f (which also turns with dtheta: d(R0^T f)/dtheta gains [(R0^T f) x]); dtau_dudot's
/// force rows are then R0^T times H's, no longer symmetric. work.tau holds [tau0; taum] in the
/// frames asked for.
template <class Scalar, int N, int NB, class D0d, class DMd, class DF0, class DFm, class DQ, class DU, class DH>
void inverse_dynamics_derivatives(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                  DynamicsData<Scalar, N, NB>& dyn, DerivativesData<Scalar, N, NB>& work,
                                  ForceFrames frames, const Eigen::MatrixBase<D0d>& u0dot,
                                  const Eigen::MatrixBase<DMd>& umdot, const Eigen::MatrixBase<DF0>& wF0,
                                  const Eigen::MatrixBase<DFm>& wFm, DQ&& dtau_dq, DU&& dtau_du, DH&& dtau_dudot) noexcept {
  if (frames.wrenches == ForceFrame::inertial) {
    detail::inverse_dynamics_derivatives(model, kin, dyn, work, u0dot, umdot, wF0, wFm, ForceFrame::inertial, dtau_dq, dtau_du,
                                         &dtau_dudot);
  } else {
    detail::inertial_forces(model, kin, dyn, frames, Vector6<Scalar>::Zero(), wF0, wFm);
    detail::inverse_dynamics_derivatives(model, kin, dyn, work, u0dot, umdot, dyn.inertial_base_wrench,
                                         dyn.inertial_link_wrenches, ForceFrame::body, dtau_dq, dtau_du, &dtau_dudot);
  }
  if (frames.base_force == ForceFrame::inertial) return;
  // the force rows of R0^T f: each column turned by R0^T; the turn dtheta adds f_b x e_c
  const Matrix3<Scalar> Rt = kin.R[0].transpose();
  const auto turn_rows = [&](auto& m) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      const Vector3<Scalar> v = m.col(c).template segment<3>(3);
      detail::multiply_to(Rt, v, m.col(c).template segment<3>(3));
    }
  };
  turn_rows(dtau_dq);
  turn_rows(dtau_du);
  turn_rows(dtau_dudot);
  const Vector3<Scalar> f = work.tau.template segment<3>(3);
  Vector3<Scalar> fb;
  detail::multiply_to(Rt, f, fb);
  work.tau.template segment<3>(3) = fb;
  for (int c = 0; c < 3; ++c) dtau_dq.col(c).template segment<3>(3) += fb.cross(Vector3<Scalar>::Unit(c));
}

}  // namespace spart
