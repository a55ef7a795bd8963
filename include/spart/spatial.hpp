// spart/spatial.hpp - small 3-D helpers used by the kinematics and dynamics.
#pragma once

#include "spart/config.hpp"

#include <Eigen/Geometry>

namespace spart {

/// Skew-symmetric (cross-product) matrix: skew(a) * b == a.cross(b). SPART: SkewSym.
template <class Derived>
Matrix3<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& a) noexcept {
  using S = typename Derived::Scalar;
  Matrix3<S> m;
  m << S(0), -a(2), a(1),
       a(2), S(0), -a(0),
       -a(1), a(0), S(0);
  return m;
}

namespace detail {
/// out = a x b, coefficient by coefficient into `out`. Eigen's cross() returns a temporary
/// built from scalars, which the assignment then reads back two coefficients at a time: a
/// store-forwarding stall on x86 (about 12 cycles) in every hot loop that does it.
template <class Out, class DerivedA, class DerivedB>
SPART_ALWAYS_INLINE void assign_cross(Out&& out, const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b) noexcept {
  const auto a0 = a(0), a1 = a(1), a2 = a(2), b0 = b(0), b1 = b(1), b2 = b(2);
  out.coeffRef(0) = a1 * b2 - a2 * b1;
  out.coeffRef(1) = a2 * b0 - a0 * b2;
  out.coeffRef(2) = a0 * b1 - a1 * b0;
}

/// out = A B for a 3x3 A and a 3 x K B (K = 1 or 3), column by column: each column of out is
/// A's columns scaled by that column of B and summed. As fast as Eigen's fixed-size product for
/// double; for float Eigen's takes 4-wide packets over 3 rows, and forward kinematics with
/// these is 15 % faster (docs/performance.md). Where Eigen does not vectorize, Eigen's product.
/// `out` must not alias A or B.
template <class DerivedA, class DerivedB, class Out>
SPART_ALWAYS_INLINE void multiply_to(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedB>& B,
                                     Out&& out) noexcept {
#ifdef EIGEN_VECTORIZE
  for (int c = 0; c < B.cols(); ++c) out.col(c) = A.col(0) * B(0, c) + A.col(1) * B(1, c) + A.col(2) * B(2, c);
#else
  // Without SIMD (Cortex-M) Eigen's product is already scalar code, and at -O2 the column
  // expressions above cost the kinematics a third more instructions there (docs/embedded.md).
  out.noalias() = A * B;
#endif
}

/// out = (A S) A^T given AS = A S for a symmetric S, into the top-left 3x3 of `out`: the six
/// entries on and above the diagonal once each, written out (no loop left for -O2 to keep), and
/// mirrored, so that out is symmetric to the last bit.
template <class DerivedA, class Out>
SPART_ALWAYS_INLINE void symmetric_product_to(const Matrix3<typename DerivedA::Scalar>& AS, const Eigen::MatrixBase<DerivedA>& A,
                                              Out&& out) noexcept {
  const auto entry = [&](int r, int c) { return AS(r, 0) * A(c, 0) + AS(r, 1) * A(c, 1) + AS(r, 2) * A(c, 2); };
  out(0, 0) = entry(0, 0);
  out(1, 1) = entry(1, 1);
  out(2, 2) = entry(2, 2);
  out(0, 1) = out(1, 0) = entry(0, 1);
  out(0, 2) = out(2, 0) = entry(0, 2);
  out(1, 2) = out(2, 1) = entry(1, 2);
}

/// out = A S A^T for a 3x3 A and a symmetric 3x3 S (an inertia turned into another frame),
/// symmetric to the last bit (symmetric_product_to).
template <class DerivedA, class DerivedS, class Out>
SPART_ALWAYS_INLINE void rotate_symmetric_to(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedS>& S,
                                             Out&& out) noexcept {
  Matrix3<typename DerivedA::Scalar> AS;
  multiply_to(A, S, AS);
  symmetric_product_to(AS, A, out);
}

/// rotate_symmetric_to for a diagonal S (an inertia about its principal axes): A S is A's
/// columns scaled, 9 products instead of 27.
template <class DerivedA, class DerivedS, class Out>
SPART_ALWAYS_INLINE void rotate_diagonal_to(const Eigen::MatrixBase<DerivedA>& A, const Eigen::MatrixBase<DerivedS>& S,
                                            Out&& out) noexcept {
  Matrix3<typename DerivedA::Scalar> AS;
  for (int c = 0; c < 3; ++c) AS.col(c) = A.col(c) * S(c, c);
  symmetric_product_to(AS, A, out);
}

/// a . b for 6-vectors, one coefficient at a time: the partner of assign_cross and apply_to,
/// whose coefficient-wise results a vectorized dot product would read back two at a time.
template <class DerivedA, class DerivedB>
SPART_ALWAYS_INLINE typename DerivedA::Scalar dot6(const Eigen::MatrixBase<DerivedA>& a, const Eigen::MatrixBase<DerivedB>& b) noexcept {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2) + a(3) * b(3) + a(4) * b(4) + a(5) * b(5);
}

}  // namespace detail

/// Rotation matrix (active: child-to-parent components) of `angle` about the unit `axis`.
template <class Scalar>
Matrix3<Scalar> axis_angle_rotation(const Vector3<Scalar>& axis, Scalar angle) noexcept {
  return Eigen::AngleAxis<Scalar>(angle, axis).toRotationMatrix();
}

namespace detail {
/// Which coordinate axis a unit vector is: 0, 1, 2 for +x, +y, +z, 3, 4, 5 for -x, -y, -z,
/// -1 for any other direction (exact comparison: only the axes a model states as such).
template <class Scalar>
int coordinate_axis(const Vector3<Scalar>& v) noexcept {
  for (int a = 0; a < 3; ++a) {
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    if (v(i) == Scalar(0) && v(j) == Scalar(0)) {
      if (v(a) == Scalar(1)) return a;
      if (v(a) == Scalar(-1)) return a + 3;
      return -1;
    }
  }
  return -1;
}

/// out = A * (rotation by c = cos, s = sin about coordinate axis a): e_i -> c e_i + s e_j,
/// e_j -> c e_j - s e_i with (a, i, j) cyclic; column a stays. (Inlined: forward kinematics
/// calls it for the joint frames too, and out of line it cost 10 instructions a body.)
template <int a, class Scalar>
SPART_ALWAYS_INLINE void turn_columns(const Matrix3<Scalar>& A, Scalar c, Scalar s, Matrix3<Scalar>& out) noexcept {
  constexpr int i = (a + 1) % 3, j = (a + 2) % 3;
  out.col(a) = A.col(a);
  out.col(i) = c * A.col(i) + s * A.col(j);
  out.col(j) = c * A.col(j) - s * A.col(i);
}

/// out = A * (rotation about signed coordinate axis `which`, 0..5 as from coordinate_axis).
template <class Scalar>
SPART_ALWAYS_INLINE void turn_about_coordinate_axis(const Matrix3<Scalar>& A, int which, Scalar c, Scalar s,
                                                    Matrix3<Scalar>& out) noexcept {
  if (which >= 3) s = -s;
  switch (which % 3) {
    case 0: turn_columns<0>(A, c, s, out); break;
    case 1: turn_columns<1>(A, c, s, out); break;
    default: turn_columns<2>(A, c, s, out); break;
  }
}
}  // namespace detail

/// out = A * axis_angle_rotation(axis, angle), given c = cos(angle) and s = sin(angle). For a
/// coordinate axis (a joint about x, y or z of its frame, as in most models; `which` from
/// detail::coordinate_axis) two columns of A turn and the third stays: 12 multiplications
/// instead of a rotation matrix and a 3x3 product. Otherwise Rodrigues' formula.
template <class Scalar>
void multiply_by_axis_rotation(const Matrix3<Scalar>& A, const Vector3<Scalar>& axis, int which, Scalar c, Scalar s,
                               Matrix3<Scalar>& out) noexcept {
  if (which < 0) {
    // c 1 + s [e x] + (1 - c) e e^T
    Matrix3<Scalar> rotation = skew(axis) * s;
    rotation.noalias() += ((Scalar(1) - c) * axis) * axis.transpose();
    rotation.diagonal().array() += c;
    detail::multiply_to(A, rotation, out);
    return;
  }
  detail::turn_about_coordinate_axis(A, which, c, s, out);
}

/// A twist [omega; v_a] given at point a, re-expressed at point b (SPART's B_ba t, Eq. 10):
/// the angular velocity stays, the linear one gains omega x (b - a). `b_minus_a` = b - a.
template <class Derived, class DerivedD>
SPART_ALWAYS_INLINE Vector6<typename Derived::Scalar> shift_twist(const Eigen::MatrixBase<Derived>& t,
                                                                  const Eigen::MatrixBase<DerivedD>& b_minus_a) noexcept {
  const auto& d = b_minus_a;
  Vector6<typename Derived::Scalar> out;  // coefficient by coefficient (see detail::assign_cross)
  out(0) = t(0), out(1) = t(1), out(2) = t(2);
  out(3) = t(3) + (t(1) * d(2) - t(2) * d(1));
  out(4) = t(4) + (t(2) * d(0) - t(0) * d(2));
  out(5) = t(5) + (t(0) * d(1) - t(1) * d(0));
  return out;
}

/// A wrench [torque; force] applied at point a, re-expressed about point b (SPART's
/// B_ab^T w): the force stays, the torque gains (a - b) x force. `a_minus_b` = a - b.
template <class Derived, class DerivedD>
SPART_ALWAYS_INLINE Vector6<typename Derived::Scalar> shift_wrench(const Eigen::MatrixBase<Derived>& w,
                                                                   const Eigen::MatrixBase<DerivedD>& a_minus_b) noexcept {
  const auto& d = a_minus_b;
  Vector6<typename Derived::Scalar> out;
  out(0) = w(0) + (d(1) * w(5) - d(2) * w(4));
  out(1) = w(1) + (d(2) * w(3) - d(0) * w(5));
  out(2) = w(2) + (d(0) * w(4) - d(1) * w(3));
  out(3) = w(3), out(4) = w(4), out(5) = w(5);
  return out;
}

/// a x b for motion vectors (twists) [angular; linear] about one point: the rate of change of b,
/// fixed in a frame that moves with the twist a (Featherstone's crm(a) b).
template <class DA, class DB>
SPART_ALWAYS_INLINE Vector6<typename DA::Scalar> cross_motion(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DB>& b) noexcept {
  Vector6<typename DA::Scalar> out;
  detail::assign_cross(out.template head<3>(), a.template head<3>(), b.template head<3>());
  out.template tail<3>() = a.template head<3>().cross(b.template tail<3>()) + a.template tail<3>().cross(b.template head<3>());
  return out;
}

/// a x* f for a motion vector a and a wrench f [torque; force] about the same point: the rate of
/// change of f, fixed in a frame that moves with a (Featherstone's crf(a) f = -crm(a)^T f).
template <class DA, class DF>
SPART_ALWAYS_INLINE Vector6<typename DA::Scalar> cross_force(const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DF>& f) noexcept {
  Vector6<typename DA::Scalar> out;
  out.template head<3>() = a.template head<3>().cross(f.template head<3>()) + a.template tail<3>().cross(f.template tail<3>());
  detail::assign_cross(out.template tail<3>(), a.template head<3>(), f.template tail<3>());
  return out;
}

}  // namespace spart

namespace spart {

/// A rigid transform (SPART's 4x4 homogeneous T): maps child components to parent,
/// x_parent = R * x_child + p.
template <class Scalar>
struct Pose {
  Matrix3<Scalar> R = Matrix3<Scalar>::Identity();
  Vector3<Scalar> p = Vector3<Scalar>::Zero();

  Pose operator*(const Pose& b) const noexcept { return {R * b.R, R * b.p + p}; }
  Pose inverse() const noexcept { return {R.transpose(), -(R.transpose() * p)}; }
  Vector3<Scalar> apply(const Vector3<Scalar>& x) const noexcept { return R * x + p; }
  Eigen::Matrix<Scalar, 4, 4> matrix() const noexcept {
    Eigen::Matrix<Scalar, 4, 4> T = Eigen::Matrix<Scalar, 4, 4>::Identity();
    T.template topLeftCorner<3, 3>() = R;
    T.template topRightCorner<3, 1>() = p;
    return T;
  }
};

}  // namespace spart
