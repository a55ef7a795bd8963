// spart/kinematics/jacobian.hpp - Jacobian of a point fixed on a link and its time
// derivative (SPART: Jacob, Jacobdot; paper Eq. 25-28).
#pragma once

#include "spart/kinematics/kinematics_data.hpp"
#include "spart/model/model.hpp"
#include "spart/spatial.hpp"

namespace spart {

/// Jacobian of the point `point` (inertial position) fixed on body `body`:
/// [omega; point velocity] = J0 u0 + Jm um (Eq. 27). Columns of joints that do not lie on
/// the body's path to the base are zero. body 0 gives the base-point Jacobian (Jm = 0).
/// Needs forward_kinematics. J0 is 6x6, Jm 6 x n (a Dynamic Jm is resized if needed).
template <class Scalar, int N, int NB, class Derived0, class DerivedM>
void jacobian(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& data, int body,
              const Vector3<Scalar>& point, Derived0&& J0,
              DerivedM&& Jm) noexcept {
  if constexpr (detail::Plain<DerivedM>::ColsAtCompileTime == Dynamic) Jm.derived().resize(6, model.num_coordinates());
  // J0 = [1 0; skew(r0 - p) 1] P0
  J0.setZero();
  J0.template topLeftCorner<3, 3>() = data.R[0];
  J0.template bottomLeftCorner<3, 3>().noalias() = skew(data.r[0] - point) * data.R[0];
  J0.template bottomRightCorner<3, 3>().setIdentity();
  Jm.setZero();
  for (int j = body; j > 0; j = model.bodies()[static_cast<std::size_t>(j)].parent) {
    const auto k = static_cast<std::size_t>(j);
    const Body<Scalar>& b = model.bodies()[k];
    if (b.joint == JointType::revolute) {
      Jm.col(b.coordinate).template head<3>() = data.axis[k];
      Jm.col(b.coordinate).template tail<3>() = data.axis[k].cross(point - data.r_joint[k]);
    } else if (b.joint == JointType::prismatic) {
      Jm.col(b.coordinate).template tail<3>() = data.axis[k];
    }
  }
}

/// Time derivative of jacobian() for the same point, fixed on `body` and moving with it.
/// Needs forward_kinematics and velocities.
template <class Scalar, int N, int NB, class Derived0, class DerivedM>
void jacobian_derivative(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& data, int body,
                         const Vector3<Scalar>& point, Derived0&& J0d,
                         DerivedM&& Jmd) noexcept {
  if constexpr (detail::Plain<DerivedM>::ColsAtCompileTime == Dynamic) Jmd.derived().resize(6, model.num_coordinates());
  const auto ib = static_cast<std::size_t>(body);
  const Vector3<Scalar> w_b = data.twist[ib].template head<3>();
  const Vector3<Scalar> v_point = data.twist[ib].template tail<3>() + w_b.cross(point - data.r[ib]);
  // d/dt [R0 0; skew(r0 - p) R0  1] with dR0/dt = skew(w0) R0
  const Matrix3<Scalar> dR0 = skew(data.twist[0].template head<3>()) * data.R[0];
  J0d.setZero();
  J0d.template topLeftCorner<3, 3>() = dR0;
  J0d.template bottomLeftCorner<3, 3>().noalias() =
      skew(data.r[0] - point) * dR0 + skew(data.twist[0].template tail<3>() - v_point) * data.R[0];
  Jmd.setZero();
  for (int j = body; j > 0; j = model.bodies()[static_cast<std::size_t>(j)].parent) {
    const auto k = static_cast<std::size_t>(j);
    const Body<Scalar>& b = model.bodies()[k];
    if (b.joint == JointType::fixed) continue;
    const Vector3<Scalar> w_j = data.twist[k].template head<3>();
    const Vector3<Scalar> de = w_j.cross(data.axis[k]);  // the axis turns with its link
    if (b.joint == JointType::revolute) {
      // velocity of the joint origin (on the axis, so the same on parent and child)
      const Vector3<Scalar> v_joint = data.twist[k].template tail<3>() - w_j.cross(data.joint_to_com[k]);
      Jmd.col(b.coordinate).template head<3>() = de;
      Jmd.col(b.coordinate).template tail<3>() =
          de.cross(point - data.r_joint[k]) + data.axis[k].cross(v_point - v_joint);
    } else {
      Jmd.col(b.coordinate).template tail<3>() = de;
    }
  }
}

}  // namespace spart

namespace spart {

/// Inertial position of a point given in body `body`'s CoM frame (e.g. a tool tip).
template <class Scalar, int N, int NB>
Vector3<Scalar> point_on_body(const KinematicsData<Scalar, N, NB>& data, int body,
                              const Vector3<Scalar>& local) noexcept {
  const auto k = static_cast<std::size_t>(body);
  return data.r[k] + data.R[k] * local;
}

}  // namespace spart
