// spart/dynamics/forward_dynamics_derivatives.hpp - the partial derivatives of forward
// dynamics with respect to the configuration, the velocities and the generalized forces.
#pragma once

#include "spart/dynamics/force_frames.hpp"
#include "spart/dynamics/forward_dynamics.hpp"
#include "spart/dynamics/inverse_dynamics_derivatives.hpp"
#include "spart/dynamics/inverse_generalized_inertia.hpp"

namespace spart {

namespace detail {
/// dudot = -H^-1 dtau for inverse-dynamics derivatives dtau (by q or by u), whose columns of
/// dr0 and of the base's linear velocity are zero (inverse_dynamics_derivatives): so are dudot's,
/// and the products run over the other 3 + n columns.
template <int N, class DI, class DT, class DD>
void minus_inverse_inertia_times(const DI& Hinv, const DT& dtau, int nq, DD& dudot) noexcept {
  detail::dense_product<N, detail::Product::assign_negated>(Hinv, dtau.template leftCols<3>(), dudot.template leftCols<3>());
  dudot.template middleCols<3>(3).setZero();
  if constexpr (N == Dynamic) {
    detail::dense_product<N, detail::Product::assign_negated>(Hinv, dtau.rightCols(nq), dudot.rightCols(nq));
  } else {
    (void)nq;
    detail::dense_product<N, detail::Product::assign_negated>(Hinv, dtau.template rightCols<N>(), dudot.template rightCols<N>());
  }
}

/// forward_dynamics_derivatives with the forces in inertial components; wrench_frame as for
/// detail::inverse_dynamics_derivatives.
template <class Scalar, int N, int NB, class DT0, class DTm, class DF0, class DFm, class DQ, class DU, class DT>
bool forward_dynamics_derivatives(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                  DynamicsData<Scalar, N, NB>& dyn, DerivativesData<Scalar, N, NB>& work,
                                  const Eigen::MatrixBase<DT0>& tau0, const Eigen::MatrixBase<DTm>& taum,
                                  const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm,
                                  ForceFrame wrench_frame, DQ& dudot_dq, DU& dudot_du, DT& dudot_dtau) noexcept {
  const int nq = model.num_coordinates(), nu = 6 + nq;
  if constexpr (detail::Plain<DQ>::RowsAtCompileTime == Dynamic || detail::Plain<DQ>::ColsAtCompileTime == Dynamic)
    dudot_dq.derived().resize(nu, nu);
  if constexpr (detail::Plain<DU>::RowsAtCompileTime == Dynamic || detail::Plain<DU>::ColsAtCompileTime == Dynamic)
    dudot_du.derived().resize(nu, nu);
  eigen_assert(dudot_dq.rows() == nu && dudot_dq.cols() == nu && dudot_du.rows() == nu && dudot_du.cols() == nu);
  bool ok;
  {
    auto umdot = detail::joint_part<N>(work.udot, nq);
    ok = forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, work.udot.template head<6>(), umdot);
  }
  detail::inverse_dynamics_derivatives(model, kin, dyn, work, work.udot.template head<6>(), detail::joint_part<N>(work.udot, nq),
                                       wF0, wFm, wrench_frame, work.dtau_dq, work.dtau_du,
                                       static_cast<JointSpaceMatrix<Scalar, N>*>(nullptr));
  // H^-1 from the articulated inertias forward dynamics left in dyn (inverse dynamics does not
  // touch them): inverse_generalized_inertia without its first pass
  if constexpr (detail::Plain<DT>::RowsAtCompileTime == Dynamic || detail::Plain<DT>::ColsAtCompileTime == Dynamic)
    dudot_dtau.derived().resize(nu, nu);
  Matrix6<Scalar> W0;
  ok = detail::articulated_base_inverse(kin, dyn, W0) && ok;
  ok = detail::inverse_inertia_from_articulated(model, kin, dyn, work.inverse_inertia, W0, dudot_dtau) && ok;
  detail::minus_inverse_inertia_times<N>(dudot_dtau, work.dtau_dq, nq, dudot_dq);
  detail::minus_inverse_inertia_times<N>(dudot_dtau, work.dtau_du, nq, dudot_du);
  return ok;
}

}  // namespace detail

/// The derivatives of udot = [u0dot; umdot] = forward_dynamics(q, u, tau, wF) with respect to
/// the configuration increment delta = [dtheta; dr0; dqm], to u and to tau = [tau0; taum], each
/// (6 + n) x (6 + n), coordinates ordered as in inverse_dynamics_derivatives. Inverse dynamics
/// holds H udot + C u - N^T wF = tau at every state, so at udot = FD:
/// dudot/dq = -H^-1 dtau/dq, dudot/du = -H^-1 dtau/du and dudot/dtau = H^-1, with H^-1 by
/// inverse_generalized_inertia's passes on the articulated inertias forward dynamics formed.
/// dudot_dq's columns of dr0 and dudot_du's of the base's linear velocity are zero: nothing in
/// free flight depends on where the system is, nor on a velocity all its bodies share.
/// A floating base (tau0 = 0, not an input) is the same call with tau0 = 0: its dudot/dtaum is
/// the last n columns of dudot_dtau.
/// Writes udot into work.udot, the inverse-dynamics derivatives into work.dtau_dq and
/// work.dtau_du, the twist rates at udot into kin.twist_rate, and into dyn
/// forward dynamics' articulated inertias and inverse dynamics' joint wrenches (dyn.wrench).
/// Needs update_kinematics.
/// Returns false when forward dynamics or H^-1 fails (a joint that moves no inertia, a
/// non-finite result); the outputs are then unreliable. Dynamic outputs are resized if needed.
template <class Scalar, int N, int NB, class DT0, class DTm, class DF0, class DFm, class DQ, class DU, class DT>
bool forward_dynamics_derivatives(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                  DynamicsData<Scalar, N, NB>& dyn, DerivativesData<Scalar, N, NB>& work,
                                  const Eigen::MatrixBase<DT0>& tau0, const Eigen::MatrixBase<DTm>& taum,
                                  const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm,
                                  DQ&& dudot_dq, DU&& dudot_du, DT&& dudot_dtau) noexcept {
  return detail::forward_dynamics_derivatives(model, kin, dyn, work, tau0, taum, wF0, wFm, ForceFrame::inertial, dudot_dq,
                                              dudot_du, dudot_dtau);
}

/// forward_dynamics_derivatives with the applied forces in the given frames (ForceFrames), as
/// forward_dynamics with ForceFrames; the columns of dudot_dtau are those of tau as given. With
/// tau_inertial = T(q) tau (T turns tau0's force by R0 when it is fixed in the base),
/// H udot = T tau - (C u - N^T wF) gives dudot/dq = H^-1 (dT/dq tau - dtau_ID/dq), where the
/// inverse-dynamics derivatives let the wrenches fixed in their bodies turn with them, and
/// dudot/dtau = H^-1 T. The workspace's inverse-dynamics derivatives (work.tau, work.dtau_dq,
/// ...) are those of the inertial components, without the dT/dq term.
template <class Scalar, int N, int NB, class DT0, class DTm, class DF0, class DFm, class DQ, class DU, class DT>
bool forward_dynamics_derivatives(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                  DynamicsData<Scalar, N, NB>& dyn, DerivativesData<Scalar, N, NB>& work,
                                  ForceFrames frames, const Eigen::MatrixBase<DT0>& tau0,
                                  const Eigen::MatrixBase<DTm>& taum, const Eigen::MatrixBase<DF0>& wF0,
                                  const Eigen::MatrixBase<DFm>& wFm, DQ&& dudot_dq, DU&& dudot_du, DT&& dudot_dtau) noexcept {
  if (frames.all_inertial())
    return detail::forward_dynamics_derivatives(model, kin, dyn, work, tau0, taum, wF0, wFm, ForceFrame::inertial, dudot_dq,
                                                dudot_du, dudot_dtau);
  detail::inertial_forces(model, kin, dyn, frames, tau0, wF0, wFm);
  const bool ok = detail::forward_dynamics_derivatives(model, kin, dyn, work, dyn.inertial_base_force, taum,
                                                       dyn.inertial_base_wrench, dyn.inertial_link_wrenches,
                                                       frames.wrenches, dudot_dq, dudot_du, dudot_dtau);
  if (frames.base_force == ForceFrame::inertial) return ok;
  // T's rotation: d(R0 f_b)/dtheta_c = R0 (e_c x f_b), through H^-1's force columns; then
  // those columns times R0
  const Matrix3<Scalar>& R0 = kin.R[0];
  const Vector3<Scalar> fb = tau0.template tail<3>();
  Matrix3<Scalar> turn;  // column c: R0 (e_c x f_b)
  for (int c = 0; c < 3; ++c) detail::multiply_to(R0, Vector3<Scalar>(Vector3<Scalar>::Unit(c).cross(fb)), turn.col(c));
  for (Eigen::Index r = 0; r < dudot_dtau.rows(); ++r) {
    const Eigen::Matrix<Scalar, 1, 3> force_columns = dudot_dtau.row(r).template segment<3>(3);
    dudot_dq.row(r).template head<3>() += force_columns * turn;
    dudot_dtau.row(r).template segment<3>(3) = force_columns * R0;
  }
  return ok;
}

}  // namespace spart
