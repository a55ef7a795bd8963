// spart/dynamics/momentum.hpp - linear and angular momentum and kinetic energy of the whole
// system (the quantities a free-floating system conserves).
#pragma once

#include "spart/kinematics/kinematics_data.hpp"
#include "spart/model/model.hpp"

namespace spart {

/// Linear momentum sum m_i v_i (inertial). Needs forward_kinematics and velocities.
template <class Scalar, int N, int NB>
Vector3<Scalar> linear_momentum(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin) noexcept {
  Vector3<Scalar> L = Vector3<Scalar>::Zero();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    L += model.bodies()[k].mass * kin.twist[k].template tail<3>();
  }
  return L;
}

/// Angular momentum about the fixed inertial point `point`: sum I_i omega_i + m_i (r_i - point) x v_i
/// (inertial). Pass center_of_mass(model, kin) for the momentum about the system CoM, or zero
/// for the inertial origin. Needs forward_kinematics, link_inertias and velocities.
template <class Scalar, int N, int NB, class Derived>
Vector3<Scalar> angular_momentum(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                 const Eigen::MatrixBase<Derived>& point) noexcept {
  Vector3<Scalar> h = Vector3<Scalar>::Zero();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    h.noalias() += kin.inertia[k] * kin.twist[k].template head<3>();
    h += (kin.r[k] - point).cross(model.bodies()[k].mass * kin.twist[k].template tail<3>());
  }
  return h;
}

/// Kinetic energy 1/2 sum (omega_i^T I_i omega_i + m_i |v_i|^2) = 1/2 u^T H u.
/// Needs forward_kinematics, link_inertias and velocities.
template <class Scalar, int N, int NB>
Scalar kinetic_energy(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin) noexcept {
  Scalar T(0);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto w = kin.twist[k].template head<3>();
    T += w.dot(kin.inertia[k] * w) + model.bodies()[k].mass * kin.twist[k].template tail<3>().squaredNorm();
  }
  return T / Scalar(2);
}

}  // namespace spart
