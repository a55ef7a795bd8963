// spart/attitude.hpp - attitude representations as SPART's attitude_transformations.
//
// Conventions (written down once, docs/conventions.md):
//  * A DCM C here is SPART's: C = R^T, where R (active) maps body components to
//    reference components, v_ref = R v_body. SPART's R0 input to Kinematics is
//    Angles321_DCM(...) used directly as R.
//  * Quaternions are scalar-LAST q = [q1 q2 q3 q4] = [e sin(a/2); cos(a/2)], as SPART.
//    dcm_from_quaternion(q) is the transpose of Eigen's Quaternion(q4, q1, q2, q3) matrix:
//    to_eigen(q) gives the Eigen quaternion of the same rotation R = C^T.
#pragma once

#include "spart/config.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace spart {

template <class Scalar> using Quaternion4 = Eigen::Matrix<Scalar, 4, 1>;  ///< [q1 q2 q3 q4], q4 scalar

/// SPART Angles321_DCM: x-phi, y-theta, z-psi of a 3-2-1 sequence.
template <class Scalar>
Matrix3<Scalar> dcm_from_angles321(const Vector3<Scalar>& angles) noexcept {
  using std::cos;
  using std::sin;
  const Scalar cp = cos(angles(0)), sp = sin(angles(0)), ct = cos(angles(1)), st = sin(angles(1)),
               cs = cos(angles(2)), ss = sin(angles(2));
  Matrix3<Scalar> C;
  C << ct * cs, ct * ss, -st,
       sp * st * cs - cp * ss, sp * st * ss + cp * cs, sp * ct,
       cp * st * cs + sp * ss, cp * st * ss - sp * cs, cp * ct;
  return C;
}

/// SPART Angles123_DCM: C3(psi) C2(theta) C1(phi) for a 1-2-3 sequence.
template <class Scalar>
Matrix3<Scalar> dcm_from_angles123(const Vector3<Scalar>& angles) noexcept {
  using std::cos;
  using std::sin;
  const Scalar cp = cos(angles(0)), sp = sin(angles(0)), ct = cos(angles(1)), st = sin(angles(1)),
               cs = cos(angles(2)), ss = sin(angles(2));
  Matrix3<Scalar> C1, C2, C3;
  C1 << Scalar(1), Scalar(0), Scalar(0), Scalar(0), cp, sp, Scalar(0), -sp, cp;
  C2 << ct, Scalar(0), -st, Scalar(0), Scalar(1), Scalar(0), st, Scalar(0), ct;
  C3 << cs, ss, Scalar(0), -ss, cs, Scalar(0), Scalar(0), Scalar(0), Scalar(1);
  return C3 * C2 * C1;
}

/// SPART DCM_Angles321: inverse of dcm_from_angles321 (theta in [-pi/2, pi/2]).
template <class Scalar>
Vector3<Scalar> angles321_from_dcm(const Matrix3<Scalar>& C) noexcept {
  using std::asin;
  using std::atan2;
  using std::max;
  using std::min;
  const Scalar s = max(Scalar(-1), min(Scalar(1), -C(0, 2)));
  return {atan2(C(1, 2), C(2, 2)), asin(s), atan2(C(0, 1), C(0, 0))};
}

/// Inverse of dcm_from_angles123 (theta in [-pi/2, pi/2]).
template <class Scalar>
Vector3<Scalar> angles123_from_dcm(const Matrix3<Scalar>& C) noexcept {
  using std::asin;
  using std::atan2;
  using std::max;
  using std::min;
  const Scalar s = max(Scalar(-1), min(Scalar(1), C(2, 0)));
  return {atan2(-C(2, 1), C(2, 2)), asin(s), atan2(-C(1, 0), C(0, 0))};
}

/// SPART quat_DCM: DCM of a unit scalar-last quaternion.
template <class Scalar>
Matrix3<Scalar> dcm_from_quaternion(const Quaternion4<Scalar>& q) noexcept {
  const Scalar q1 = q(0), q2 = q(1), q3 = q(2), q4 = q(3);
  Matrix3<Scalar> C;
  C << Scalar(1) - Scalar(2) * (q2 * q2 + q3 * q3), Scalar(2) * (q1 * q2 + q3 * q4), Scalar(2) * (q1 * q3 - q2 * q4),
       Scalar(2) * (q2 * q1 - q3 * q4), Scalar(1) - Scalar(2) * (q1 * q1 + q3 * q3), Scalar(2) * (q2 * q3 + q1 * q4),
       Scalar(2) * (q3 * q1 + q2 * q4), Scalar(2) * (q3 * q2 - q1 * q4), Scalar(1) - Scalar(2) * (q1 * q1 + q2 * q2);
  return C;
}

/// SPART DCM_quat: unit scalar-last quaternion of a DCM (largest-component branch, q4 >= 0
/// when the rotation angle is below pi).
template <class Scalar>
Quaternion4<Scalar> quaternion_from_dcm(const Matrix3<Scalar>& C) noexcept {
  using std::sqrt;
  const Scalar tr = C.trace();
  const Scalar sq[4] = {(Scalar(1) + Scalar(2) * C(0, 0) - tr) / Scalar(4), (Scalar(1) + Scalar(2) * C(1, 1) - tr) / Scalar(4),
                        (Scalar(1) + Scalar(2) * C(2, 2) - tr) / Scalar(4), (Scalar(1) + tr) / Scalar(4)};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (sq[i] > sq[k]) k = i;
  const Scalar l = sqrt(sq[k]), f = Scalar(1) / (Scalar(4) * l);
  Quaternion4<Scalar> q;
  switch (k) {
    case 0: q << l, (C(0, 1) + C(1, 0)) * f, (C(2, 0) + C(0, 2)) * f, (C(1, 2) - C(2, 1)) * f; break;
    case 1: q << (C(0, 1) + C(1, 0)) * f, l, (C(1, 2) + C(2, 1)) * f, (C(2, 0) - C(0, 2)) * f; break;
    case 2: q << (C(2, 0) + C(0, 2)) * f, (C(1, 2) + C(2, 1)) * f, l, (C(0, 1) - C(1, 0)) * f; break;
    default: q << (C(1, 2) - C(2, 1)) * f, (C(2, 0) - C(0, 2)) * f, (C(0, 1) - C(1, 0)) * f, l; break;
  }
  return q;
}

/// SPART Euler_DCM: DCM of a rotation by `angle` about the unit Euler axis `axis`.
template <class Scalar>
Matrix3<Scalar> dcm_from_euler_axis(const Vector3<Scalar>& axis, Scalar angle) noexcept {
  using std::cos;
  using std::sin;
  Quaternion4<Scalar> q;
  q << axis * sin(angle / Scalar(2)), cos(angle / Scalar(2));
  return dcm_from_quaternion(q);
}

/// Euler axis and angle (in [0, pi]) of a DCM; the axis is +z when the angle is 0.
template <class Scalar>
void euler_axis_from_dcm(const Matrix3<Scalar>& C, Vector3<Scalar>& axis, Scalar& angle) noexcept {
  using std::atan2;
  const Quaternion4<Scalar> q = quaternion_from_dcm(C);
  const Scalar s = q.template head<3>().norm();
  angle = Scalar(2) * atan2(s, q(3));
  axis = s > Scalar(0) ? Vector3<Scalar>(q.template head<3>() / s) : Vector3<Scalar>::UnitZ();
}

/// Eigen quaternion (w, x, y, z) of the same rotation: to_eigen(q).toRotationMatrix() == R = C^T.
template <class Scalar>
Eigen::Quaternion<Scalar> to_eigen(const Quaternion4<Scalar>& q) noexcept {
  return Eigen::Quaternion<Scalar>(q(3), q(0), q(1), q(2));
}

/// SPART scalar-last quaternion of an Eigen quaternion.
template <class Scalar>
Quaternion4<Scalar> from_eigen(const Eigen::Quaternion<Scalar>& q) noexcept {
  return Quaternion4<Scalar>(q.x(), q.y(), q.z(), q.w());
}

}  // namespace spart
