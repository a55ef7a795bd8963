// spart/dynamics/generalized_inertia.hpp - the generalized inertia matrix H by the
// composite-body recursion (SPART: GIM; paper Eq. 39, 44), never as N^T M N.
#pragma once

#include "spart/dynamics/composite_inertia.hpp"

namespace spart {

namespace detail {
/// How the coordinates lie on the tree, for the entries of H between joints: `serial`, one arm
/// (every body's parent the body before it, coordinates in body order, fixed joints allowed);
/// `runs_from_base`, serial arms that each branch off the base, coordinates numbered arm by
/// arm; `tree`, anything else. Integer work only, O(n).
enum class CoordinateLayout { serial, runs_from_base, tree };

template <class Scalar, int N, int NB>
CoordinateLayout coordinate_layout(const Model<Scalar, N, NB>& model) noexcept {
  bool branched = false;
  int seen = 0;
  for (int j = 1; j < model.num_bodies(); ++j) {
    const Body<Scalar>& b = model.bodies()[static_cast<std::size_t>(j)];
    if (b.parent != j - 1 && b.parent != 0) return CoordinateLayout::tree;
    if (b.coordinate >= 0 && b.coordinate != seen++) return CoordinateLayout::tree;
    branched = branched || (j > 1 && b.parent == 0);
  }
  return branched ? CoordinateLayout::runs_from_base : CoordinateLayout::serial;
}

/// Hm above the diagonal for `runs_from_base`: column c's rows are the coordinates of its arm
/// before c, one product of those rows of p_at_base (each p at r0) with F_at_base's column c
/// (F_c at r0); the rest of the column is 0.
template <class Scalar, int N, int NB, class DP, class D0m, class Dm>
SPART_NEVER_INLINE void upper_entries_by_runs(const Model<Scalar, N, NB>& model, const DP& p_at_base, const D0m& F_at_base,
                                              Dm& Hm) noexcept {
  for (int c = 1; c < model.num_coordinates(); ++c) Hm.col(c).head(c).setZero();
  int first = 0, seen = 0;  // the arm's first coordinate, the coordinates before body j
  for (int j = 1; j < model.num_bodies(); ++j) {
    const Body<Scalar>& b = model.bodies()[static_cast<std::size_t>(j)];
    if (b.parent == 0) first = seen;
    if (b.coordinate < 0) continue;
    const int c = b.coordinate;
    if (c > first)
      Hm.col(c).segment(first, c - first).noalias() = p_at_base.middleRows(first, c - first).lazyProduct(F_at_base.col(c));
    ++seen;
  }
}

/// Hm off the diagonal on any tree: each ancestor i of j found by walking the parents,
/// Hm(i, j) = Hm(j, i) = p_at_base.row(i) F_at_base(:, j); 0 between joints on different branches.
template <class Scalar, int N, int NB, class DP, class D0m, class Dm>
SPART_NEVER_INLINE void off_diagonal_entries_by_walk(const Model<Scalar, N, NB>& model, const DP& p_at_base, const D0m& F_at_base,
                                                     Dm& Hm) noexcept {
  const int nq = model.num_coordinates();
  for (int c = 0; c < nq; ++c)
    for (int r = 0; r < nq; ++r)
      if (r != c) Hm(r, c) = Scalar(0);
  for (int j = 1; j < model.num_bodies(); ++j) {
    const auto kj = static_cast<std::size_t>(j);
    const int cj = model.bodies()[kj].coordinate;
    if (cj < 0) continue;
    for (int i = model.bodies()[kj].parent; i > 0; i = model.bodies()[static_cast<std::size_t>(i)].parent) {
      const int ci = model.bodies()[static_cast<std::size_t>(i)].coordinate;
      if (ci >= 0) Hm(ci, cj) = Hm(cj, ci) = p_at_base.row(ci).dot(F_at_base.col(cj));
    }
  }
}
}  // namespace detail

/// Blocks of H = [H0 H0m; H0m^T Hm] (Eq. 44) for u = [u0; um]:
///   H0 = P0^T M~_0 P0,  H0m(:, j) = P0^T B_j0^T M~_j p_j,  Hm(i, j) = p_i^T B_ji^T M~_j p_j
/// for i on the path from j to the base (zero otherwise). Column j's wrench F_j = M~_j p_j is
/// formed about r_j and shifted once to the base CoM r0; every p_i is carried once to r0 too
/// (row i of dyn.joint_motion_at_base), so that Hm(i, j) = (B_i0 p_i)^T (B_j0^T F_j): a rigid
/// shift keeps the power p^T F. O(n) shifts and n * depth products, no walk of wrenches. On one
/// serial arm (or arms that each branch off the base) the joints on j's path are the
/// coordinates just before j, and those entries are one matrix-vector product over that run of
/// rows; on any other tree each ancestor is found by walking the parents. The diagonal
/// p_j^T F_j stays about r_j: a joint that moves no inertia gets exactly 0 there (and F_j = 0
/// exactly, so its whole column is 0), which the Cholesky route reports as singular.
/// Fills dyn.composite, dyn.motion and dyn.joint_motion_at_base. Needs forward_kinematics and
/// link_inertias. H0 is 6x6, H0m 6 x n, Hm n x n (Dynamic outputs are resized if needed).
/// (Inlined: called out of line with H's blocks, every access went through the caller's block
/// objects, about 8 of the 180 ns of this call on the 7-joint chain.)
template <class Scalar, int N, int NB, class D0, class D0m, class Dm>
SPART_ALWAYS_INLINE void generalized_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                             DynamicsData<Scalar, N, NB>& dyn, D0&& H0, D0m&& H0m, Dm&& Hm) noexcept {
  // (N when fixed: the loops over coordinates below then have their bounds at compile time)
  const int nq = N == Dynamic ? model.num_coordinates() : N;
  if constexpr (detail::Plain<D0m>::ColsAtCompileTime == Dynamic) H0m.derived().resize(6, nq);
  if constexpr (detail::Plain<Dm>::RowsAtCompileTime == Dynamic || detail::Plain<Dm>::ColsAtCompileTime == Dynamic) Hm.derived().resize(nq, nq);
  composite_inertias(model, kin, dyn);
  const Matrix3<Scalar>& R0 = kin.R[0];
  base_inertia_to(R0, dyn.composite[0], H0);
  auto& p_at_base = dyn.joint_motion_at_base;  // row c: coordinate c's p at r0
  // F_j about r_j (the diagonal) and at r0 (H0m's column, turned by R0^T at the end), p_j at
  // r0. `off_chain` stays 0 on one serial arm of moving joints (parent j - 1, coordinate j - 1):
  // coordinate_layout's answer for that case without its pass (29 of H's ~2,700 instructions).
  int off_chain = 0;
  for (int j = 1; j < model.num_bodies(); ++j) {
    const auto kj = static_cast<std::size_t>(j);
    const int cj = model.bodies()[kj].coordinate;
    off_chain |= (model.bodies()[kj].parent - (j - 1)) | (cj - (j - 1));
    if (cj < 0) continue;
    const Vector6<Scalar>& p = dyn.motion[kj];
    Vector6<Scalar> F;
    dyn.composite[kj].apply_to(p, F);
    Hm(cj, cj) = detail::dot6(p, F);
    const Vector3<Scalar> d = kin.r[kj] - kin.r[0];
    const Vector6<Scalar> p0 = shift_twist(p, -d), F0 = shift_wrench(F, d);
    for (int c = 0; c < 6; ++c) p_at_base(cj, c) = p0(c);
    for (int c = 0; c < 6; ++c) H0m(c, cj) = F0(c);
  }
  const detail::CoordinateLayout layout = off_chain == 0 ? detail::CoordinateLayout::serial : detail::coordinate_layout(model);
  if (layout == detail::CoordinateLayout::tree) {
    detail::off_diagonal_entries_by_walk(model, p_at_base, H0m, Hm);
  } else {
    if (layout == detail::CoordinateLayout::serial)
      // (upper_entries_by_runs with one run from coordinate 0, written out: bounds at compile time)
      for (int c = 1; c < nq; ++c) Hm.col(c).head(c).noalias() = p_at_base.topRows(c).lazyProduct(H0m.col(c));
    else
      detail::upper_entries_by_runs(model, p_at_base, H0m, Hm);
    Hm.template triangularView<Eigen::StrictlyLower>() = Hm.transpose();  // reads only above the diagonal
  }
  for (int c = 0; c < nq; ++c) {
    const Vector3<Scalar> top = H0m.col(c).template head<3>();
    detail::multiply_to(R0.transpose(), top, H0m.col(c).template head<3>());
  }
}

/// Only the base rows of H, [H0 H0m], in O(n) (what the momentum map M' = H0 u0 + H0m um of the
/// floating-base controllers needs): a wrench shifted body by body to the base equals the wrench
/// shifted once, so H0m(:, j) = P0^T (M~_j p_j shifted from r_j to r0) needs no walk.
/// Fills dyn.composite and dyn.motion. Needs forward_kinematics and link_inertias.
template <class Scalar, int N, int NB, class D0, class D0m>
void generalized_inertia_base_rows(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                   DynamicsData<Scalar, N, NB>& dyn, D0&& H0, D0m&& H0m) noexcept {
  if constexpr (detail::Plain<D0m>::ColsAtCompileTime == Dynamic) H0m.derived().resize(6, model.num_coordinates());
  composite_inertias(model, kin, dyn);
  const Matrix3<Scalar>& R0 = kin.R[0];
  H0 = base_inertia(R0, dyn.composite[0]);
  for (int j = 1; j < model.num_bodies(); ++j) {
    const auto kj = static_cast<std::size_t>(j);
    const int cj = model.bodies()[kj].coordinate;
    if (cj < 0) continue;
    const Vector6<Scalar> F = shift_wrench(dyn.composite[kj].apply(dyn.motion[kj]), kin.r[kj] - kin.r[0]);
    detail::multiply_to(R0.transpose(), F.template head<3>(), H0m.col(cj).template head<3>());
    H0m.col(cj).template tail<3>() = F.template tail<3>();
  }
}

/// The full symmetric (6 + n) x (6 + n) H (a Dynamic output is resized if needed).
template <class Scalar, int N, int NB, class Derived>
void generalized_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                         DynamicsData<Scalar, N, NB>& dyn, Derived&& H) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<Derived>::RowsAtCompileTime == Dynamic || detail::Plain<Derived>::ColsAtCompileTime == Dynamic)
    H.derived().resize(6 + nq, 6 + nq);
  if constexpr (N != Dynamic && detail::Plain<Derived>::RowsAtCompileTime == 6 + N) {
    // fixed-size blocks: the zeroing and the mirrored copy unroll (no loops over runtime sizes)
    generalized_inertia(model, kin, dyn, H.template topLeftCorner<6, 6>(), H.template topRightCorner<6, N>(),
                        H.template bottomRightCorner<N, N>());
    H.template bottomLeftCorner<N, 6>() = H.template topRightCorner<6, N>().transpose();
  } else {
    generalized_inertia(model, kin, dyn, H.template topLeftCorner<6, 6>(), H.topRightCorner(6, nq),
                        H.bottomRightCorner(nq, nq));
    H.bottomLeftCorner(nq, 6) = H.topRightCorner(6, nq).transpose();
  }
}

}  // namespace spart
