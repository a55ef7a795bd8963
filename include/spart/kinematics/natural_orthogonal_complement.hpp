// spart/kinematics/natural_orthogonal_complement.hpp - N and its time derivative as dense
// matrices (SPART: NOC, NOCdot; paper Eq. 16-19, 24). For analysis and tests: the O(n)
// algorithms never build them.
#pragma once

#include "spart/kinematics/jacobian.hpp"
#include "spart/kinematics/velocities.hpp"

namespace spart {

/// (6 + 6 NB) x (6 + N) matrix type of N for a model.
template <class Scalar, int N, int NB>
using NocMatrix = Eigen::Matrix<Scalar, twist_stack_size(NB, 6), add_size(N, 6)>;

/// N: [t0; t1; ...; tNB] = N [u0; um] (Eq. 16). Block row i is the Jacobian of body i's CoM.
/// Needs forward_kinematics. A Dynamic output is resized if needed.
template <class Scalar, int N, int NB, class Derived>
void natural_orthogonal_complement(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& data,
                                   Derived&& Nm) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<Derived>::RowsAtCompileTime == Dynamic || detail::Plain<Derived>::ColsAtCompileTime == Dynamic)
    Nm.derived().resize(6 * model.num_bodies(), 6 + nq);
  Nm.setZero();
  Nm.template topLeftCorner<6, 6>() = base_twist_matrix(data);
  for (int i = 1; i < model.num_bodies(); ++i)
    jacobian(model, data, i, data.r[static_cast<std::size_t>(i)], Nm.template block<6, 6>(6 * i, 0),
             Nm.block(6 * i, 6, 6, nq));
}

/// dN/dt (Eq. 24: tdot = N qddot + Ndot qdot). Needs forward_kinematics and velocities.
template <class Scalar, int N, int NB, class Derived>
void natural_orthogonal_complement_derivative(const Model<Scalar, N, NB>& model,
                                              const KinematicsData<Scalar, N, NB>& data,
                                              Derived&& Nd) noexcept {
  const int nq = model.num_coordinates();
  if constexpr (detail::Plain<Derived>::RowsAtCompileTime == Dynamic || detail::Plain<Derived>::ColsAtCompileTime == Dynamic)
    Nd.derived().resize(6 * model.num_bodies(), 6 + nq);
  Nd.setZero();
  Nd.template topLeftCorner<3, 3>().noalias() = skew(data.twist[0].template head<3>()) * data.R[0];  // Omega_0 P_0
  for (int i = 1; i < model.num_bodies(); ++i)
    jacobian_derivative(model, data, i, data.r[static_cast<std::size_t>(i)], Nd.template block<6, 6>(6 * i, 0),
                        Nd.block(6 * i, 6, 6, nq));
}

}  // namespace spart
