// spart/dynamics/generalized_inertia.hpp - the generalized inertia matrix H by the
// composite-body recursion (SPART: GIM; paper Eq. 39, 44), never as N^T M N.
#pragma once

#include "spart/dynamics/composite_inertia.hpp"

namespace spart {

/// Blocks of H = [H0 H0m; H0m^T Hm] (Eq. 44) for u = [u0; um]:
///   H0 = P0^T M~_0 P0,  H0m(:, j) = P0^T B_j0^T M~_j p_j,  Hm(i, j) = p_i^T B_ji^T M~_j p_j
/// for i on the path from j to the base (zero otherwise). Column j's wrench F_j = M~_j p_j is
/// formed about r_j and shifted once to the base CoM r0; every p_i is carried once to r0 too,
/// so that Hm(i, j) = (B_i0 p_i)^T (B_j0^T F_j) is one dot product (a rigid shift keeps the
/// power p^T F): O(n) shifts and n * depth dot products, no walk. The diagonal p_j^T F_j stays
/// about r_j: a joint that moves no inertia gets exactly 0 there (and F_j = 0 exactly, so
/// its whole column is 0), which the Cholesky route reports as singular.
/// Fills dyn.composite, dyn.motion and dyn.motion_at_base. Needs forward_kinematics and
/// link_inertias. H0 is 6x6, H0m 6 x n, Hm n x n (Dynamic outputs are resized if needed).
template <class Scalar, int N, int NB, class D0, class D0m, class Dm>
void generalized_inertia(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                         DynamicsData<Scalar, N, NB>& dyn, D0&& H0,
                         D0m&& H0m, Dm&& Hm) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<D0m>::ColsAtCompileTime == Dynamic) H0m.derived().resize(6, nq);
  if constexpr (detail::Plain<Dm>::RowsAtCompileTime == Dynamic || detail::Plain<Dm>::ColsAtCompileTime == Dynamic) Hm.derived().resize(nq, nq);
  composite_inertias(model, kin, dyn);
  Hm.setZero();  // joints on different branches do not couple
  const Matrix3<Scalar>& R0 = kin.R[0];
  base_inertia_to(R0, dyn.composite[0], H0);
  for (int j = 1; j < model.num_bodies(); ++j) {
    const auto kj = static_cast<std::size_t>(j);
    const int cj = model.bodies[kj].coordinate;
    if (cj < 0) continue;
    const Vector6<Scalar>& p = dyn.motion[kj];
    Vector6<Scalar> F;
    dyn.composite[kj].apply_to(p, F);
    Hm(cj, cj) = detail::dot6(p, F);
    // carry p_j and F_j to r0
    const Vector3<Scalar> d = kin.r[kj] - kin.r[0];
    dyn.motion_at_base[kj] = shift_twist(p, -d);
    const Vector6<Scalar> F0 = shift_wrench(F, d);
    for (int i = model.bodies[kj].parent; i > 0; i = model.bodies[static_cast<std::size_t>(i)].parent) {
      const auto ki = static_cast<std::size_t>(i);
      const int ci = model.bodies[ki].coordinate;
      if (ci >= 0) Hm(ci, cj) = Hm(cj, ci) = detail::dot6(dyn.motion_at_base[ki], F0);
    }
    detail::multiply_to(R0.transpose(), F0.template head<3>(), H0m.col(cj).template head<3>());
    H0m.col(cj).template tail<3>() = F0.template tail<3>();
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
    const int cj = model.bodies[kj].coordinate;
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
