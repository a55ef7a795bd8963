// spart/control/floating_base_jacobian.hpp - the momentum map of a free-floating system and
// the generalized (floating-base) Jacobian J* = Jm - J0 H0^-1 H0m of a point (SPART paper
// Sec. 4.1, Eq. 46-47): what every floating-base controller is built on.
#pragma once

#include "spart/dynamics/generalized_inertia.hpp"
#include "spart/kinematics/jacobian.hpp"

#include <Eigen/Cholesky>

namespace spart {

/// For a point fixed on a body: J0, Jm (t = J0 u0 + Jm um), H0, H0m and, with the system's
/// generalized momentum M' = H0 u0 + H0m um (angular part about the base CoM in the base frame,
/// linear part inertial; Eq. 46),
///   u0 = H0^-1 (M' - H0m um),      t = J* um + J0 H0^-1 M',   J* = Jm - J0 H0^-1 H0m.
/// update() once per control step, then the accessors; no allocation after construction.
template <class Scalar, int N, int NB = N>
class FloatingBaseJacobian {
 public:
  /// Fixed sizes: ready to use. Dynamic: construct from the model.
  FloatingBaseJacobian() {
    if constexpr (N != Dynamic) resize(N);
  }
  explicit FloatingBaseJacobian(const Model<Scalar, N, NB>& model) { resize(model.num_coordinates()); }

  /// Recomputes everything for `point` (inertial position) on `body`. Needs update_kinematics.
  /// Returns false when H0 is not positive definite (then the results are unreliable).
  bool update(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
              DynamicsData<Scalar, N, NB>& dyn, int body, const Vector3<Scalar>& point) noexcept {
    generalized_inertia_base_rows(model, kin, dyn, H0_, H0m_);  // O(n): Hm is not needed
    jacobian(model, kin, body, point, J0_, Jm_);
    H0_llt_.compute(H0_);
    H0inv_H0m_ = H0m_;
    detail::solve_in_place_by_columns(H0_llt_, H0inv_H0m_);
    J_star_ = Jm_;
    J_star_.noalias() -= J0_ * H0inv_H0m_;
    return H0_llt_.info() == Eigen::Success && J_star_.allFinite();
  }

  const Matrix6<Scalar>& J0() const noexcept { return J0_; }
  const Matrix6N<Scalar, N>& Jm() const noexcept { return Jm_; }
  const Matrix6<Scalar>& H0() const noexcept { return H0_; }
  const Matrix6N<Scalar, N>& H0m() const noexcept { return H0m_; }
  /// H0^-1 H0m: minus the base velocity per unit joint rate at zero momentum.
  const Matrix6N<Scalar, N>& base_response() const noexcept { return H0inv_H0m_; }
  /// J* = Jm - J0 H0^-1 H0m.
  const Matrix6N<Scalar, N>& generalized() const noexcept { return J_star_; }

  /// M' = H0 u0 + H0m um.
  template <class D0, class DM>
  Vector6<Scalar> momentum(const Eigen::MatrixBase<D0>& u0, const Eigen::MatrixBase<DM>& um) const noexcept {
    Vector6<Scalar> M = H0_ * u0;
    M.noalias() += H0m_ * um;
    return M;
  }
  /// u0 = H0^-1 (M' - H0m um).
  template <class DP, class DM>
  Vector6<Scalar> base_velocity(const Eigen::MatrixBase<DP>& momentum, const Eigen::MatrixBase<DM>& um) const noexcept {
    Vector6<Scalar> u0 = H0_llt_.solve(momentum);
    u0.noalias() -= H0inv_H0m_ * um;
    return u0;
  }
  /// H0^-1 M': the base velocity the momentum alone gives (um = 0).
  template <class DP>
  Vector6<Scalar> base_drift(const Eigen::MatrixBase<DP>& momentum) const noexcept {
    return H0_llt_.solve(momentum);
  }

 private:
  void resize(int nq) {
    H0_.setZero();
    J0_.setZero();
    H0m_.setZero(6, nq);
    Jm_.setZero(6, nq);
    H0inv_H0m_.setZero(6, nq);
    J_star_.setZero(6, nq);
    H0_llt_.compute(Matrix6<Scalar>::Identity());
  }

  Matrix6<Scalar> H0_, J0_;
  Matrix6N<Scalar, N> H0m_, Jm_, H0inv_H0m_, J_star_;
  Eigen::LLT<Matrix6<Scalar>> H0_llt_;
};

}  // namespace spart
