// spart/dynamics/inverse_generalized_inertia.hpp - the inverse of the generalized inertia H
// by the articulated-body recursion, without forming or factorizing H.
#pragma once

#include "spart/dynamics/dynamics_data.hpp"
#include "spart/dynamics/inverse_inertia_data.hpp"
#include "spart/dynamics/solve_6x6.hpp"
#include "spart/kinematics/velocities.hpp"

namespace spart {

namespace detail {
/// Articulated inertias M^_i, psi_i = M^_i p_i and pivots d_i (forward_dynamics' pass 2
/// without the bias wrenches, the same operations) into dyn. Returns false when a pivot is not
/// positive.
template <class Scalar, int N, int NB>
bool articulated_inertias(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                          DynamicsData<Scalar, N, NB>& dyn) noexcept {
  const int nb = model.num_bodies();
  bool ok = true;
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Matrix6<Scalar>& X = dyn.articulated[k];
    X.setZero();
    X.template topLeftCorner<3, 3>() = kin.inertia[k];
    X.template bottomRightCorner<3, 3>().diagonal().setConstant(model.bodies()[k].mass);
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
      add_shifted_inertia_of([&X, &psi, inverse_d](int r, int c) { return X(r, c) - psi(r) * psi(c) * inverse_d; },
                             to_parent, dyn.articulated[p]);
    } else {
      add_shifted_inertia(X, to_parent, dyn.articulated[p]);
    }
  }
  return ok;
}

/// The inverse of the base block P0^T M^_0 P0 of the articulated inertias in dyn; false when it
/// is not positive definite.
template <class Scalar, int N, int NB>
bool articulated_base_inverse(const KinematicsData<Scalar, N, NB>& kin, const DynamicsData<Scalar, N, NB>& dyn,
                              Matrix6<Scalar>& base_inverse) noexcept {
  const Matrix3<Scalar>& R0 = kin.R[0];
  const Matrix6<Scalar>& X0 = dyn.articulated[0];
  Matrix6<Scalar> A0;  // P0^T M^_0 P0
  A0.template topLeftCorner<3, 3>().noalias() = R0.transpose() * X0.template topLeftCorner<3, 3>() * R0;
  A0.template topRightCorner<3, 3>().noalias() = R0.transpose() * X0.template topRightCorner<3, 3>();
  A0.template bottomLeftCorner<3, 3>() = A0.template topRightCorner<3, 3>().transpose();
  A0.template bottomRightCorner<3, 3>() = X0.template bottomRightCorner<3, 3>();
  return invert_positive_definite_6x6(A0, base_inverse);
}

/// H^-1 below the diagonal, one column at a time, for coordinates in any order: column k is the
/// u_dot of a unit force on coordinate k from rest. The bias wrenches of a unit force on joint j
/// are zero off j's path to the base, so the inward pass walks that path only; the outward pass
/// is forward dynamics' step 3. O(n) per column. Uses dyn.articulated_force and
/// dyn.bias_acceleration as scratch.
template <class Scalar, int N, int NB, class Derived>
SPART_NEVER_INLINE void inverse_inertia_by_columns(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                                   DynamicsData<Scalar, N, NB>& dyn, const Matrix6<Scalar>& W0,
                                                   Derived& Hinv) noexcept {
  const int nb = model.num_bodies();
  const Matrix3<Scalar>& R0 = kin.R[0];
  for (int i = 0; i < nb; ++i) dyn.articulated_force[static_cast<std::size_t>(i)] = Scalar(0);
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
}
}  // namespace detail

namespace detail {
/// inverse_generalized_inertia's passes 2 and 3, given the articulated inertias, psi_i, d_i
/// and p_i in dyn (from articulated_inertias or forward_dynamics, which leave the same numbers)
/// and the inverse W0 of the base block. Returns whether H^-1 is finite.
template <class Scalar, int N, int NB, class Derived>
bool inverse_inertia_from_articulated(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                      DynamicsData<Scalar, N, NB>& dyn, InverseInertiaData<Scalar, N, NB>& work,
                                      const Matrix6<Scalar>& W0, Derived& Hinv) noexcept {
  const int nb = model.num_bodies(), nq = model.num_coordinates(), nu = 6 + nq;
  eigen_assert(Hinv.rows() == nu && Hinv.cols() == nu);
  eigen_assert(static_cast<int>(work.columns.size()) == nb && work.columns[0].cols() == nu);
  bool body_order = true;
  for (int j = 1, seen = 0; j < nb; ++j) {
    const int c = model.bodies()[static_cast<std::size_t>(j)].coordinate;
    if (c >= 0) body_order = body_order && c == seen++;
  }
  if (!body_order) {
    detail::inverse_inertia_by_columns(model, kin, dyn, W0, Hinv);
    for (int c = 1; c < nu; ++c)
      for (int r = 0; r < c; ++r) Hinv(r, c) = Hinv(c, r);
  } else {
    // first_i: H^-1's first column that body i's passes touch (its own coordinate's, or that of
    // the next coordinate in body order): no force on a coordinate before it acts in its subtree
    for (int i = 0, seen = 0; i < nb; ++i) {
      work.columns[static_cast<std::size_t>(i)].rightCols(nu - 6 - seen).setZero();
      if (i > 0 && model.bodies()[static_cast<std::size_t>(i)].coordinate >= 0) ++seen;
    }
    // 2. inward: bias wrenches of every unit force inside the subtree, h_i into H^-1's column
    int next = nq;  // coordinates of bodies i.. start at 6 + next
    for (int i = nb - 1; i > 0; --i) {
      const auto k = static_cast<std::size_t>(i);
      const Body<Scalar>& b = model.bodies()[k];
      if (b.coordinate >= 0) next = b.coordinate;
      const int first = 6 + next;
      if (first == nu) continue;  // no coordinate in the subtree
      auto& F = work.columns[k];
      auto& Fp = work.columns[static_cast<std::size_t>(b.parent)];
      const Vector3<Scalar> to_child = kin.r[k] - kin.r[static_cast<std::size_t>(b.parent)];
      if (b.coordinate >= 0) {
        const Vector6<Scalar>& p = dyn.motion[k];
        const Vector6<Scalar>& psi = dyn.articulated_motion[k];
        const Scalar inverse_d = Scalar(1) / dyn.pivot[k];
        for (int c = first; c < nu; ++c) {
          Vector6<Scalar> f = F.col(c);
          const Scalar h = ((c == first ? Scalar(1) : Scalar(0)) - detail::dot6(p, f)) * inverse_d;
          Hinv(c, first) = h;
          f += psi * h;
          Fp.col(c) += shift_wrench(f, to_child);
        }
      } else {
        for (int c = first; c < nu; ++c) Fp.col(c) += shift_wrench(F.col(c), to_child);
      }
    }
    // base rows, stored below the diagonal: H^-1(joints, base) = (-W0 P0^T F_0)^T
    const Matrix3<Scalar>& R0 = kin.R[0];
    const auto& F0 = work.columns[0];
    for (int c = 0; c < nq; ++c) {
      Vector6<Scalar> g;  // P0^T F_0's column
      g.template head<3>().noalias() = R0.transpose() * F0.col(6 + c).template head<3>();
      g.template tail<3>() = F0.col(6 + c).template tail<3>();
      Vector6<Scalar> x;
      x.noalias() = W0 * g;
      Hinv.row(6 + c).template head<6>() = -x.transpose();
      Hinv.col(6 + c).template head<6>() = -x;
    }
    Hinv.template topLeftCorner<6, 6>() = W0;
    // 3. outward: A_0 = P0 (base rows), then each joint's entries on and below the diagonal
    auto A0 = work.columns[0].rightCols(nq);
    A0.template topRows<3>().noalias() = R0.lazyProduct(Hinv.bottomLeftCorner(nq, 6).template leftCols<3>().transpose());
    A0.template bottomRows<3>() = Hinv.bottomLeftCorner(nq, 6).template rightCols<3>().transpose();
    next = 0;
    for (int i = 1; i < nb; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Body<Scalar>& b = model.bodies()[k];
      const int first = 6 + next;
      if (b.coordinate >= 0) ++next;
      if (first == nu) continue;
      auto& A = work.columns[k];
      const auto& Ap = work.columns[static_cast<std::size_t>(b.parent)];
      const Vector3<Scalar> to_child = kin.r[k] - kin.r[static_cast<std::size_t>(b.parent)];
      if (b.coordinate >= 0) {
        const Vector6<Scalar>& p = dyn.motion[k];
        const Vector6<Scalar>& psi = dyn.articulated_motion[k];
        const Scalar inverse_d = Scalar(1) / dyn.pivot[k];
        for (int c = first; c < nu; ++c) {
          Vector6<Scalar> a = shift_twist(Ap.col(c), to_child);
          const Scalar h = Hinv(c, first) - detail::dot6(psi, a) * inverse_d;
          Hinv(c, first) = Hinv(first, c) = h;
          A.col(c) = a + p * h;
        }
      } else {
        for (int c = first; c < nu; ++c) A.col(c) = shift_twist(Ap.col(c), to_child);
      }
    }
  }
  return Hinv.allFinite();
}
}  // namespace detail

/// H^-1 for u = [u0; um] (u0 = [base-frame angular; inertial CoM linear]): the (6 + n) x (6 + n)
/// symmetric matrix whose column k is the acceleration u_dot that a unit generalized force on
/// coordinate k produces from rest, with no other load (forward_dynamics' three passes with the
/// velocity and external-load terms dropped), for all columns at once:
///  1. inward, once: articulated inertias M^_i = M_i + sum_c B_ci^T (M^_c - psi_c psi_c^T / d_c) B_ci,
///     psi_c = M^_c p_c, d_c = p_c^T psi_c, and the inverse W0 of the base block P0^T M^_0 P0;
///  2. inward over the unit forces: F_i, the bias wrenches of body i (one column per force; only
///     forces inside i's subtree reach it), gives h_i = (e_i - F_i^T p_i) / d_i, and
///     F_parent += B^T (F_i + psi_i h_i^T); at the base, H^-1's base rows -W0 P0^T F_0 and W0;
///  3. outward: the accelerations A_i = B A_parent (A_0 = P0 times the base rows) give joint i's
///     entries h_i - A_i^T psi_i / d_i, and A_i += p_i (those entries).
/// With the coordinates in body order (each body's coordinate after those of the bodies before
/// it) only the entries on and below the diagonal are formed, each a short product over 6 rows:
/// O(n^2), like Pinocchio's computeMinverse. Coordinates in any other order take one column at a
/// time (the same passes per unit force, O(n) each). Each entry below the diagonal is also
/// written above it, so the result is symmetric to the last bit. Fills dyn.articulated,
/// dyn.articulated_motion, dyn.pivot and dyn.motion (and uses dyn.articulated_force and dyn.bias_acceleration as scratch
/// for coordinates out of body order). Needs forward_kinematics and link_inertias (velocities
/// are not read). Returns false when a pivot d_i or the base block is not positive (a joint
/// that moves no inertia) or the result is not finite; Hinv is then unreliable. A Dynamic Hinv
/// is resized if needed.
template <class Scalar, int N, int NB, class Derived>
bool inverse_generalized_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                 DynamicsData<Scalar, N, NB>& dyn, InverseInertiaData<Scalar, N, NB>& work,
                                 Derived&& Hinv) noexcept {
  const int nu = 6 + model.num_coordinates();
  if constexpr (detail::Plain<Derived>::RowsAtCompileTime == Dynamic || detail::Plain<Derived>::ColsAtCompileTime == Dynamic)
    Hinv.derived().resize(nu, nu);
  Matrix6<Scalar> W0;
  bool ok = detail::articulated_inertias(model, kin, dyn);
  ok = detail::articulated_base_inverse(kin, dyn, W0) && ok;
  return detail::inverse_inertia_from_articulated(model, kin, dyn, work, W0, Hinv) && ok;
}

}  // namespace spart
