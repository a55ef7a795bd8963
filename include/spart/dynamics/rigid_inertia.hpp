// spart/dynamics/rigid_inertia.hpp - the inertia of a rigid body or of a composite of
// rigidly joined bodies, kept as its ten numbers (mass, first moment, rotational inertia)
// rather than as a 6x6 matrix, and the shift of a 6x6 articulated inertia to another point.
#pragma once

#include "spart/config.hpp"
#include "spart/spatial.hpp"

namespace spart {

/// Inertia about a reference point o, projected in the inertial frame: mass m, first
/// moment h = m (c - o) (c: centre of mass) and rotational inertia I_o about o. In SPART's
/// twist [omega; v_o] its 6x6 form is [I_o, [h x]; -[h x], m 1]; with h = 0 this is the
/// link inertia M_i of Eq. (30), and for a subtree it is SPART's composite inertia (MCB).
template <class Scalar>
struct RigidInertia {
  Scalar mass{0};
  Vector3<Scalar> first_moment = Vector3<Scalar>::Zero();
  Matrix3<Scalar> rotational = Matrix3<Scalar>::Zero();

  /// A body about its own centre of mass: M_i of Eq. (30).
  static RigidInertia at_center_of_mass(Scalar m, const Matrix3<Scalar>& inertia) noexcept {
    RigidInertia r;
    r.mass = m;
    r.rotational = inertia;
    return r;
  }

  /// Adds `other`, given about the point o + offset, to this inertia about o (SPART's
  /// B^T M B of MCB, done on the ten numbers): with d = offset and h' = h + m d,
  /// I_o = I_(o+d) - d h^T - h' d^T + (h.d + h'.d) 1.
  void add_shifted(const RigidInertia& other, const Vector3<Scalar>& offset) noexcept {
    const Vector3<Scalar> h_new = other.first_moment + other.mass * offset;
    const Scalar trace_term = other.first_moment.dot(offset) + h_new.dot(offset);
    rotational += other.rotational;
    rotational.noalias() -= offset * other.first_moment.transpose();
    rotational.noalias() -= h_new * offset.transpose();
    rotational.diagonal().array() += trace_term;
    first_moment += h_new;
    mass += other.mass;
  }

  /// M t for a twist t = [omega; v_o]: the momentum, or the wrench of an acceleration.
  template <class Derived>
  Vector6<Scalar> apply(const Eigen::MatrixBase<Derived>& t) const noexcept {
    const auto w = t.template head<3>();
    const auto v = t.template tail<3>();
    Vector6<Scalar> out;
    out.template head<3>().noalias() = rotational * w;
    out.template head<3>() += first_moment.cross(v);
    out.template tail<3>() = mass * v - first_moment.cross(w);
    return out;
  }

  /// The 6x6 matrix (SPART's M0_tilde, Mm_tilde for a composite).
  Matrix6<Scalar> matrix() const noexcept {
    Matrix6<Scalar> M;
    const Matrix3<Scalar> H = skew(first_moment);
    M.template topLeftCorner<3, 3>() = rotational;
    M.template topRightCorner<3, 3>() = H;
    M.template bottomLeftCorner<3, 3>() = -H;
    M.template bottomRightCorner<3, 3>() = Matrix3<Scalar>::Identity() * mass;
    return M;
  }
};

/// B^T X B for a symmetric 6x6 inertia X given about point c and B the rigid shift of twists
/// from point o to c (B = [1 0; [s x] 1], s = o - c): X re-expressed about o. Works on the
/// 3x3 blocks [A Y; Y^T D] with cross products; B is never formed.
template <class Scalar>
void add_shifted_inertia(const Matrix6<Scalar>& X, const Vector3<Scalar>& o_minus_c, Matrix6<Scalar>& out) noexcept {
  const Vector3<Scalar>& s = o_minus_c;
  const auto A = X.template topLeftCorner<3, 3>();
  const auto Y = X.template topRightCorner<3, 3>();
  const auto D = X.template bottomRightCorner<3, 3>();
  // Y' = Y + S^T D = Y - S D (S = [s x]; columns s x D_j)
  Matrix3<Scalar> Yn;
  for (int j = 0; j < 3; ++j) Yn.col(j) = Y.col(j) - s.cross(D.col(j));
  // A' = A + Y S + (Y S)^T + S^T D S = A + Y' S + (Y S)^T; rows of X S are (x_r x s)^T
  Matrix3<Scalar> YS, YnS;
  for (int r = 0; r < 3; ++r) {
    YS.row(r) = Y.row(r).transpose().cross(s).transpose();
    YnS.row(r) = Yn.row(r).transpose().cross(s).transpose();
  }
  out.template topLeftCorner<3, 3>() += A + YnS + YS.transpose();
  out.template topRightCorner<3, 3>() += Yn;
  out.template bottomLeftCorner<3, 3>() += Yn.transpose();
  out.template bottomRightCorner<3, 3>() += D;
}

}  // namespace spart
