// spart/dynamics/inverse_dynamics.hpp - recursive Newton-Euler inverse dynamics for a flying
// base (base actuated) and a floating base (base free) (SPART: ID, Floating_ID; paper Eq. 31, 37).
#pragma once

#include "spart/dynamics/composite_inertia.hpp"
#include "spart/dynamics/force_frames.hpp"
#include "spart/dynamics/solve_6x6.hpp"

namespace spart {

namespace detail {

/// Inward pass of the Newton-Euler equations (Eq. 31): each body's wrench
/// M_i tdot_i + Mdot_i t_i - wF_i, summed over its subtree about its CoM into dyn.wrench;
/// then tau_j = p_j^T (that sum) for every joint and tau0 = P0^T (the sum at the base).
/// Needs the twists and twist rates in kin.
template <class Scalar, int N, int NB, class DF0, class DFm, class DT0, class DTm>
void newton_euler_inward(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                         DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<DF0>& wF0,
                         const Eigen::MatrixBase<DFm>& wFm, Eigen::MatrixBase<DT0>& tau0,
                         Eigen::MatrixBase<DTm>& taum) noexcept {
  const int nb = model.num_bodies();
  detail::check_wrench_sizes(model, dyn, wF0, wFm);
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vector3<Scalar> w = kin.twist[k].template head<3>();
    Vector6<Scalar>& f = dyn.wrench[k];
    // [I wdot + w x I w; m a] - wF
    Vector3<Scalar> Iw;
    detail::multiply_to(kin.inertia[k], kin.twist_rate[k].template head<3>(), f.template head<3>());
    detail::multiply_to(kin.inertia[k], w, Iw);
    f.template head<3>() += w.cross(Iw);
    f.template tail<3>() = model.bodies()[k].mass * kin.twist_rate[k].template tail<3>();
    if (i == 0) f -= wF0;
    else f -= wFm.col(i - 1);
  }
  for (int i = nb - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    if (b.coordinate >= 0) taum(b.coordinate) = joint_twist_vector(model, kin, i).dot(dyn.wrench[k]);
    dyn.wrench[p] += shift_wrench(dyn.wrench[k], kin.r[k] - kin.r[p]);
  }
  detail::multiply_to(kin.R[0].transpose(), dyn.wrench[0].template head<3>(), tau0.template head<3>());
  tau0.template tail<3>() = dyn.wrench[0].template tail<3>();
}

}  // namespace detail

/// Flying base: the base generalized force tau0 = [torque, base frame; force, inertial] and the
/// joint forces taum that produce the accelerations u0dot = [base-frame angular; inertial CoM
/// linear], umdot under the external wrenches wF0 (6, on the base) and wFm (6 x n_links, one
/// column per link, fixed-joint links included), each [torque; force] at the CoM, inertial:
/// [tau0; taum] = H udot + C u - N^T wF. One outward pass (accelerations, Eq. 22-23) and one
/// inward pass, O(n). Writes the twist rates into kin.twist_rate and each joint's transmitted
/// wrench into dyn.wrench. Needs update_kinematics (or forward_kinematics, link_inertias and
/// velocities).
/// Non-finite input propagates to the outputs.
template <class Scalar, int N, int NB, class D0d, class DMd, class DF0, class DFm, class DT0, class DTm>
void inverse_dynamics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                      DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<D0d>& u0dot,
                      const Eigen::MatrixBase<DMd>& umdot,
                      const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm,
                      DT0&& tau0, DTm&& taum) noexcept {
  if constexpr (detail::Plain<DTm>::RowsAtCompileTime == Dynamic) taum.derived().resize(model.num_coordinates());
  accelerations(model, kin, u0dot, umdot);
  detail::newton_euler_inward(model, kin, dyn, wF0, wFm, tau0, taum);
}

/// inverse_dynamics with the applied forces in the given frames (ForceFrames): the external
/// wrenches wF0, wFm as given (inertial, or fixed in their bodies), and tau0's force part
/// returned in the frame asked for (R0^T times the inertial force for ForceFrame::body). The
/// wrenches are turned into inertial components (dyn.inertial_*) with the rotations of
/// update_kinematics.
template <class Scalar, int N, int NB, class D0d, class DMd, class DF0, class DFm, class DT0, class DTm>
void inverse_dynamics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                      DynamicsData<Scalar, N, NB>& dyn, ForceFrames frames, const Eigen::MatrixBase<D0d>& u0dot,
                      const Eigen::MatrixBase<DMd>& umdot, const Eigen::MatrixBase<DF0>& wF0,
                      const Eigen::MatrixBase<DFm>& wFm, DT0&& tau0, DTm&& taum) noexcept {
  if (frames.wrenches == ForceFrame::inertial) {
    inverse_dynamics(model, kin, dyn, u0dot, umdot, wF0, wFm, tau0, std::forward<DTm>(taum));
  } else {
    detail::inertial_forces(model, kin, dyn, frames, Vector6<Scalar>::Zero(), wF0, wFm);
    inverse_dynamics(model, kin, dyn, u0dot, umdot, dyn.inertial_base_wrench, dyn.inertial_link_wrenches, tau0,
                     std::forward<DTm>(taum));
  }
  if (frames.base_force == ForceFrame::body) {
    const Vector3<Scalar> f = tau0.template tail<3>();
    detail::multiply_to(kin.R[0].transpose(), f, tau0.template tail<3>());
  }
}

/// Floating base (tau0 = 0, SPART's Floating_ID): the base acceleration u0dot and the joint
/// forces taum that give the joint accelerations umdot under the wrenches wF0, wFm.
/// Inverse dynamics is affine in u0dot, so one pass with u0dot = 0 gives the base force b0;
/// then H0 u0dot = -b0 (H0 = P0^T M~_0 P0, 6x6 L D L^T) and taum += H0m^T u0dot, where
/// H0m^T u0dot is p_j^T M~_j (the base acceleration carried rigidly to body j). O(n).
/// Writes the resulting twist rates into kin.twist_rate and composite inertias into dyn.
/// Returns false (outputs then unreliable) when H0 is not positive definite or the result is
/// not finite. Needs update_kinematics.
template <class Scalar, int N, int NB, class DMd, class DF0, class DFm, class D0d, class DTm>
bool floating_inverse_dynamics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                               DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<DMd>& umdot,
                               const Eigen::MatrixBase<DF0>& wF0,
                               const Eigen::MatrixBase<DFm>& wFm, D0d&& u0dot,
                               DTm&& taum) noexcept {
  if constexpr (detail::Plain<DTm>::RowsAtCompileTime == Dynamic) taum.derived().resize(model.num_coordinates());
  Vector6<Scalar> b0;
  accelerations(model, kin, Vector6<Scalar>::Zero(), umdot);
  detail::newton_euler_inward(model, kin, dyn, wF0, wFm, b0, taum);
  composite_inertias(model, kin, dyn);
  const Matrix3<Scalar>& R0 = kin.R[0];
  Vector6<Scalar> x;
  const bool positive = detail::solve_positive_definite_6x6(base_inertia(R0, dyn.composite[0]), Vector6<Scalar>(-b0), x);
  u0dot = x;
  // the base acceleration P0 u0dot, carried rigidly to each body
  Vector6<Scalar> t0dot;
  t0dot.template head<3>().noalias() = R0 * x.template head<3>();
  t0dot.template tail<3>() = x.template tail<3>();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vector6<Scalar> a = shift_twist(t0dot, kin.r[k] - kin.r[0]);
    kin.twist_rate[k] += a;
    const int c = model.bodies()[k].coordinate;
    if (i > 0 && c >= 0) taum(c) += dyn.motion[k].dot(dyn.composite[k].apply(a));
  }
  return positive && x.allFinite();
}

/// floating_inverse_dynamics with the external wrenches in the given frame (frames.wrenches;
/// tau0 is zero, so frames.base_force has no effect).
template <class Scalar, int N, int NB, class DMd, class DF0, class DFm, class D0d, class DTm>
bool floating_inverse_dynamics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                               DynamicsData<Scalar, N, NB>& dyn, ForceFrames frames, const Eigen::MatrixBase<DMd>& umdot,
                               const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm, D0d&& u0dot,
                               DTm&& taum) noexcept {
  if (frames.wrenches == ForceFrame::inertial)
    return floating_inverse_dynamics(model, kin, dyn, umdot, wF0, wFm, std::forward<D0d>(u0dot), std::forward<DTm>(taum));
  detail::inertial_forces(model, kin, dyn, frames, Vector6<Scalar>::Zero(), wF0, wFm);
  return floating_inverse_dynamics(model, kin, dyn, umdot, dyn.inertial_base_wrench, dyn.inertial_link_wrenches,
                                   std::forward<D0d>(u0dot), std::forward<DTm>(taum));
}

}  // namespace spart
