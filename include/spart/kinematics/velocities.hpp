// spart/kinematics/velocities.hpp - twists and twist rates of every body (SPART:
// DiffKinematics, Velocities, Accelerations; paper Eq. 10-11, 20-23).
#pragma once

#include "spart/kinematics/kinematics_data.hpp"
#include "spart/model/model.hpp"
#include "spart/spatial.hpp"

namespace spart {

/// Twist-propagation vector p_i of body i's joint (SPART pm(:,i), Eq. 11), into p: the twist of
/// body i per unit joint rate. Revolute [e; e x g], prismatic [0; e], fixed 0.
template <class Scalar, int N, int NB, class Out>
SPART_ALWAYS_INLINE void joint_twist_vector_to(const Model<Scalar, N, NB>& model,
                                               const KinematicsData<Scalar, N, NB>& data, int i, Out&& p) noexcept {
  const auto k = static_cast<std::size_t>(i);
  switch (model.bodies()[k].joint) {
    case JointType::revolute:
      p.template head<3>() = data.axis[k];
      detail::assign_cross(p.template tail<3>(), data.axis[k], data.joint_to_com[k]);
      break;
    case JointType::prismatic:
      p.template head<3>().setZero();
      p.template tail<3>() = data.axis[k];
      break;
    case JointType::fixed: p.setZero(); break;
  }
}

/// The same, returned.
template <class Scalar, int N, int NB>
Vector6<Scalar> joint_twist_vector(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& data,
                                   int i) noexcept {
  Vector6<Scalar> p;
  joint_twist_vector_to(model, data, i, p);
  return p;
}

/// P0 = diag(R0, 1) (Eq. 20): t0 = P0 u0 with u0 = [body-frame angular rate; inertial CoM velocity].
template <class Scalar, int N, int NB>
Matrix6<Scalar> base_twist_matrix(const KinematicsData<Scalar, N, NB>& data) noexcept {
  Matrix6<Scalar> P0 = Matrix6<Scalar>::Identity();
  P0.template topLeftCorner<3, 3>() = data.R[0];
  return P0;
}

/// Twists t_i = [omega_i; CoM velocity] of the base and every link (Eq. 21, 11), each
/// propagated from its actual parent (correct on any tree); keeps um in data.joint_rates for
/// the calls that need the rates again (accelerations, dynamics). Needs forward_kinematics.
template <class Scalar, int N, int NB, class Derived0, class DerivedM>
void velocities(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& data,
                const Eigen::MatrixBase<Derived0>& u0, const Eigen::MatrixBase<DerivedM>& um) noexcept {
  eigen_assert(um.size() == model.num_coordinates() && data.joint_rates.size() == model.num_coordinates());
  data.joint_rates = um;
  data.twist[0].template head<3>().noalias() = data.R[0] * u0.template head<3>();
  data.twist[0].template tail<3>() = u0.template tail<3>();
  for (int i = 1; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    const Vector3<Scalar> w_p = data.twist[p].template head<3>();
    Vector3<Scalar> w = w_p;
    // B_ij t_j: the angular velocity stays, the linear one gains omega x (r_i - r_j).
    Vector3<Scalar> v = data.twist[p].template tail<3>() + w_p.cross(data.r[k] - data.r[p]);
    if (b.joint == JointType::revolute) {
      const Scalar qd = um(b.coordinate);
      w += data.axis[k] * qd;
      v += data.axis[k].cross(data.joint_to_com[k]) * qd;
    } else if (b.joint == JointType::prismatic) {
      v += data.axis[k] * um(b.coordinate);
    }
    data.twist[k].template head<3>() = w;
    data.twist[k].template tail<3>() = v;
  }
}

/// Twist rates (Eq. 22-23) for the base acceleration u0dot = [body-frame angular acceleration;
/// inertial CoM acceleration] and joint accelerations umdot. Needs velocities(): the twists and
/// joint rates it stored are used here (SPART's Accelerations takes u0 and um again).
template <class Scalar, int N, int NB, class Derived0d, class DerivedMd>
void accelerations(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& data,
                   const Eigen::MatrixBase<Derived0d>& u0dot, const Eigen::MatrixBase<DerivedMd>& umdot) noexcept {
  eigen_assert(umdot.size() == model.num_coordinates());
  const VectorN<Scalar, N>& um = data.joint_rates;
  // Eq. (22): Omega_0 P_0 u0 = omega_0 x omega_0 = 0, so the base needs no velocity term.
  data.twist_rate[0].template head<3>().noalias() = data.R[0] * u0dot.template head<3>();
  data.twist_rate[0].template tail<3>() = u0dot.template tail<3>();
  for (int i = 1; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Body<Scalar>& b = model.bodies()[k];
    const auto p = static_cast<std::size_t>(b.parent);
    const Vector3<Scalar> w_p = data.twist[p].template head<3>();
    const Vector3<Scalar> dw_p = data.twist_rate[p].template head<3>();
    const Vector3<Scalar> w = data.twist[k].template head<3>();
    // B_ij tdot_j + Bdot_ij t_j
    Vector3<Scalar> dw = dw_p;
    Vector3<Scalar> a = data.twist_rate[p].template tail<3>() + dw_p.cross(data.r[k] - data.r[p]) +
                        w_p.cross(data.twist[k].template tail<3>() - data.twist[p].template tail<3>());
    // Omega_i p_i qdot_i + p_i qddot_i
    if (b.joint == JointType::revolute) {
      const Scalar qd = um(b.coordinate), qdd = umdot(b.coordinate);
      const Vector3<Scalar>& e = data.axis[k];
      const Vector3<Scalar> exg = e.cross(data.joint_to_com[k]);
      dw += w.cross(e) * qd + e * qdd;
      a += w.cross(exg) * qd + exg * qdd;
    } else if (b.joint == JointType::prismatic) {
      const Vector3<Scalar>& e = data.axis[k];
      a += w.cross(e) * um(b.coordinate) + e * umdot(b.coordinate);
    }
    data.twist_rate[k].template head<3>() = dw;
    data.twist_rate[k].template tail<3>() = a;
  }
}

}  // namespace spart
