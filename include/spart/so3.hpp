// spart/so3.hpp - the rotation group on unit quaternions: the exponential of a rotation vector,
// the matrices of the quaternion product, and the right Jacobian of the exponential (what the
// integrators and their linearization use to move and differentiate an attitude).
// Quaternions are Eigen's (w, x, y, z); their coefficient vector is [x, y, z, w].
#pragma once

#include "spart/spatial.hpp"

#include <cmath>

namespace spart {

/// The unit quaternion of the rotation vector phi: the turn by |phi| about phi / |phi|,
/// exp([phi x]). The identity for phi = 0; a non-finite phi gives NaN coefficients.
template <class Scalar>
Eigen::Quaternion<Scalar> rotation_quaternion(const Vector3<Scalar>& phi) noexcept {
  using std::sqrt;
  const Scalar angle = sqrt(phi.squaredNorm());
  if (angle == Scalar(0)) return Eigen::Quaternion<Scalar>::Identity();
  return Eigen::Quaternion<Scalar>(Eigen::AngleAxis<Scalar>(angle, phi / angle));
}

/// L(q), the 4x4 matrix of the product q * p = L(q) p on the coefficient vector [x, y, z, w].
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> quaternion_left_matrix(const Eigen::Quaternion<Scalar>& q) noexcept {
  Eigen::Matrix<Scalar, 4, 4> L;
  L.template topLeftCorner<3, 3>() = Matrix3<Scalar>::Identity() * q.w() + skew(q.vec());
  L.template topRightCorner<3, 1>() = q.vec();
  L.template bottomLeftCorner<1, 3>() = -q.vec().transpose();
  L(3, 3) = q.w();
  return L;
}

/// R(p), the 4x4 matrix of the product q * p = R(p) q on the coefficient vector [x, y, z, w].
template <class Scalar>
Eigen::Matrix<Scalar, 4, 4> quaternion_right_matrix(const Eigen::Quaternion<Scalar>& p) noexcept {
  Eigen::Matrix<Scalar, 4, 4> R;
  R.template topLeftCorner<3, 3>() = Matrix3<Scalar>::Identity() * p.w() - skew(p.vec());
  R.template topRightCorner<3, 1>() = p.vec();
  R.template bottomLeftCorner<1, 3>() = -p.vec().transpose();
  R(3, 3) = p.w();
  return R;
}

/// The right Jacobian of the exponential: exp([(phi + d) x]) = exp([phi x]) exp([(J_r(phi) d) x])
/// to first order in d. A series below |phi| = 1e-2, where the closed form's cancellation would
/// cost digits.
template <class Scalar>
Matrix3<Scalar> so3_right_jacobian(const Vector3<Scalar>& phi) noexcept {
  using std::sin;
  using std::sqrt;
  const Scalar a2 = phi.squaredNorm(), a = sqrt(a2);
  Scalar c1, c2;  // (1 - cos a) / a^2 and (a - sin a) / a^3
  if (a < Scalar(1e-2)) {
    c1 = Scalar(0.5) - a2 / Scalar(24) + a2 * a2 / Scalar(720);
    c2 = Scalar(1) / Scalar(6) - a2 / Scalar(120) + a2 * a2 / Scalar(5040);
  } else {
    const Scalar s = sin(a / Scalar(2));
    c1 = Scalar(2) * s * s / a2;
    c2 = (a - sin(a)) / (a2 * a);
  }
  const Matrix3<Scalar> K = skew(phi);
  return Matrix3<Scalar>::Identity() - c1 * K + c2 * K * K;
}

}  // namespace spart
