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
    // entry by entry, each written once (no read-modify-write passes over the 3x3)
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) {
        Scalar v = other.rotational(r, c) - offset(r) * other.first_moment(c) - h_new(r) * offset(c);
        if (r == c) v += trace_term;  // (not "+ 0" off the diagonal: an addition the compiler must keep)
        rotational(r, c) += v;
      }
    first_moment += h_new;
    mass += other.mass;
  }

  /// M t for a twist t = [omega; v_o]: the momentum, or the wrench of an acceleration.
  template <class Derived>
  SPART_ALWAYS_INLINE Vector6<Scalar> apply(const Eigen::MatrixBase<Derived>& t) const noexcept {
    Vector6<Scalar> out;
    apply_to(t, out);
    return out;
  }

  /// out = M t, written coefficient by coefficient (no temporaries read back wider than they
  /// were written: see detail::assign_cross).
  template <class Derived, class Out>
  SPART_ALWAYS_INLINE void apply_to(const Eigen::MatrixBase<Derived>& t, Out&& out) const noexcept {
    const Scalar w0 = t(0), w1 = t(1), w2 = t(2), v0 = t(3), v1 = t(4), v2 = t(5);
    const Scalar h0 = first_moment(0), h1 = first_moment(1), h2 = first_moment(2);
    const Matrix3<Scalar>& I = rotational;
    out.coeffRef(0) = I(0, 0) * w0 + I(0, 1) * w1 + I(0, 2) * w2 + (h1 * v2 - h2 * v1);
    out.coeffRef(1) = I(1, 0) * w0 + I(1, 1) * w1 + I(1, 2) * w2 + (h2 * v0 - h0 * v2);
    out.coeffRef(2) = I(2, 0) * w0 + I(2, 1) * w1 + I(2, 2) * w2 + (h0 * v1 - h1 * v0);
    out.coeffRef(3) = mass * v0 - (h1 * w2 - h2 * w1);
    out.coeffRef(4) = mass * v1 - (h2 * w0 - h0 * w2);
    out.coeffRef(5) = mass * v2 - (h0 * w1 - h1 * w0);
  }

  /// The 6x6 matrix (SPART's M0_tilde, Mm_tilde for a composite).
  Matrix6<Scalar> matrix() const noexcept {
    Matrix6<Scalar> M;
    matrix_to(M);
    return M;
  }

  /// The same, written into M: [I_o, [h x]; -[h x], m 1].
  template <class Out>
  void matrix_to(Out&& M) const noexcept {
    const Scalar h0 = first_moment(0), h1 = first_moment(1), h2 = first_moment(2);
    M.template topLeftCorner<3, 3>() = rotational;
    M.template bottomRightCorner<3, 3>() = Matrix3<Scalar>::Identity() * mass;
    M(0, 3) = Scalar(0), M(0, 4) = -h2, M(0, 5) = h1;
    M(1, 3) = h2, M(1, 4) = Scalar(0), M(1, 5) = -h0;
    M(2, 3) = -h1, M(2, 4) = h0, M(2, 5) = Scalar(0);
    M.template bottomLeftCorner<3, 3>() = -M.template topRightCorner<3, 3>();
  }
};

namespace detail {
/// add_shifted_inertia for the symmetric 6x6 X whose entry (r, c) is x(r, c): the entries are
/// read through `x`, so that a caller can shift X - psi psi^T / d without forming it.
template <class Scalar, class Entry>
SPART_ALWAYS_INLINE void add_shifted_inertia_of(const Entry& x, const Vector3<Scalar>& o_minus_c,
                                                Matrix6<Scalar>& out) noexcept {
  const Scalar s0 = o_minus_c(0), s1 = o_minus_c(1), s2 = o_minus_c(2);
  Scalar Y[3][3], Yn[3][3];  // Yn[r][j] = Y(r, j) - (s x D.col(j))(r)
  for (int j = 0; j < 3; ++j) {
    for (int r = 0; r < 3; ++r) Y[r][j] = x(r, 3 + j);
    const Scalar d0 = x(3, 3 + j), d1 = x(4, 3 + j), d2 = x(5, 3 + j);
    Yn[0][j] = Y[0][j] - (s1 * d2 - s2 * d1);
    Yn[1][j] = Y[1][j] - (s2 * d0 - s0 * d2);
    Yn[2][j] = Y[2][j] - (s0 * d1 - s1 * d0);
  }
  // (z x s)(c) for a row z of Y or Yn
  const auto cross_s = [s0, s1, s2](const Scalar* z, int c) {
    return c == 0 ? z[1] * s2 - z[2] * s1 : (c == 1 ? z[2] * s0 - z[0] * s2 : z[0] * s1 - z[1] * s0);
  };
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r <= c; ++r) {
      const Scalar v = x(r, c) + cross_s(Yn[r], c) + cross_s(Y[c], r);
      out(r, c) += v;
      if (r != c) out(c, r) += v;
    }
  for (int j = 0; j < 3; ++j)
    for (int r = 0; r < 3; ++r) {
      out(r, 3 + j) += Yn[r][j];
      out(3 + j, r) += Yn[r][j];
    }
  for (int c = 3; c < 6; ++c)
    for (int r = 3; r <= c; ++r) {
      const Scalar v = x(r, c);
      out(r, c) += v;
      if (r != c) out(c, r) += v;
    }
}
}  // namespace detail

/// B^T X B for a symmetric 6x6 inertia X given about point c and B the rigid shift of twists
/// from point o to c (B = [1 0; [s x] 1], s = o - c): X re-expressed about o, added to `out`.
/// On the 3x3 blocks [A Y; Y^T D]: Y' = Y - S D and A' = A + Y' S + (Y S)^T (S = [s x]; row r
/// of Z S is (z_r x s)^T), D' = D. Entry by entry, each written once; the symmetric blocks are
/// computed on and above the diagonal and mirrored, so `out` stays symmetric to the last bit.
template <class Scalar>
void add_shifted_inertia(const Matrix6<Scalar>& X, const Vector3<Scalar>& o_minus_c, Matrix6<Scalar>& out) noexcept {
  detail::add_shifted_inertia_of([&X](int r, int c) { return X(r, c); }, o_minus_c, out);
}

}  // namespace spart
