// spart/dynamics/generalized_inertia.hpp - the generalized inertia matrix H by the
// composite-body recursion (SPART: GIM; paper Eq. 39, 44), never as N^T M N.
#pragma once

#include "spart/dynamics/composite_inertia.hpp"

namespace spart {

/// Blocks of H = [H0 H0m; H0m^T Hm] (Eq. 44) for u = [u0; um]:
///   H0 = P0^T M~_0 P0,  H0m(:, j) = P0^T B_j0^T M~_j p_j,  Hm(i, j) = p_i^T B_ji^T M~_j p_j
/// for i on the path from j to the base (zero otherwise). Each column starts from the wrench
/// F = M~_j p_j and walks it to the base, shifting it body by body: O(n * depth).
/// Fills dyn.composite and dyn.motion (composite_inertias). Needs forward_kinematics and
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
  H0 = base_inertia(R0, dyn.composite[0]);
  for (int j = 1; j < model.num_bodies(); ++j) {
    const auto kj = static_cast<std::size_t>(j);
    const int cj = model.bodies[kj].coordinate;
    if (cj < 0) continue;
    Vector6<Scalar> F = dyn.composite[kj].apply(dyn.motion[kj]);
    Hm(cj, cj) = dyn.motion[kj].dot(F);
    int i = j;
    while (i > 0) {
      const auto ki = static_cast<std::size_t>(i);
      const int parent = model.bodies[ki].parent;
      const auto kp = static_cast<std::size_t>(parent);
      F = shift_wrench(F, kin.r[ki] - kin.r[kp]);
      if (parent > 0 && model.bodies[kp].coordinate >= 0) {
        const int cp = model.bodies[kp].coordinate;
        Hm(cp, cj) = Hm(cj, cp) = dyn.motion[kp].dot(F);
      }
      i = parent;
    }
    H0m.col(cj).template head<3>().noalias() = R0.transpose() * F.template head<3>();
    H0m.col(cj).template tail<3>() = F.template tail<3>();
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
    H0m.col(cj).template head<3>().noalias() = R0.transpose() * F.template head<3>();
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
  generalized_inertia(model, kin, dyn, H.template topLeftCorner<6, 6>(), H.topRightCorner(6, nq),
                      H.bottomRightCorner(nq, nq));
  H.bottomLeftCorner(nq, 6) = H.topRightCorner(6, nq).transpose();
}

}  // namespace spart
