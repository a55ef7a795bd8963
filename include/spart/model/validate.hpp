// spart/model/validate.hpp - checks that a model describes a physical tree.
#pragma once

#include "spart/error.hpp"
#include "spart/model/model.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace spart {

/// What validate() demands beyond what the algorithms need.
struct ValidationOptions {
  /// The strict mass-property check: a massive body's inertia positive definite and satisfying
  /// the triangle inequality, a massless body without inertia. By default (false) a model is
  /// accepted with what real robot files and SPART's models contain: point masses, planar
  /// bodies that keep only I_zz, inertia on a massless link; an inertia need then only be
  /// positive semi-definite. This is the URDF and JSON loaders' default too (their
  /// strict_mass_properties, the command line's --strict-inertia, sets the same check).
  /// Either way every moving joint must move mass.
  bool physical_inertia = false;
};

namespace detail {

/// Tolerance for "equal up to round-off of typed-in numbers": sqrt(epsilon).
template <class Scalar>
Scalar input_tolerance() noexcept {
  using std::sqrt;
  return sqrt(std::numeric_limits<Scalar>::epsilon());
}

template <class Scalar>
ErrorCode check_rotation(const Matrix3<Scalar>& R) noexcept {
  if (!R.allFinite()) return ErrorCode::non_finite;
  const Scalar tol = input_tolerance<Scalar>();
  if ((R.transpose() * R - Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff() > tol) return ErrorCode::not_a_rotation;
  if (R.determinant() < Scalar(0)) return ErrorCode::not_a_rotation;
  return ErrorCode::none;
}

}  // namespace detail

/// Mass and inertia of one body (index for the report). Always: a finite, non-negative mass
/// and a finite, symmetric inertia without a negative principal moment beyond round-off
/// (sqrt(epsilon) of the trace). With physical_inertia (not the default) also: no inertia on a
/// massless body, no point mass, a positive-definite inertia that satisfies the triangle
/// inequality.
template <class Scalar>
Error validate_mass_properties(const Body<Scalar>& b, int index, ValidationOptions options = {}) noexcept {
  using detail::input_tolerance;
  using std::isfinite;
  if (!isfinite(b.mass)) return {ErrorCode::non_finite, index, Field::mass};
  if (b.mass < Scalar(0)) return {ErrorCode::negative_mass, index, Field::mass};
  if (!b.inertia.allFinite()) return {ErrorCode::non_finite, index, Field::inertia};
  const Scalar scale = b.inertia.cwiseAbs().maxCoeff();
  const Scalar tol = input_tolerance<Scalar>();
  if ((b.inertia - b.inertia.transpose()).cwiseAbs().maxCoeff() > tol * scale)
    return {ErrorCode::inertia_not_symmetric, index, Field::inertia};
  if (scale == Scalar(0)) {
    if (b.mass > Scalar(0) && options.physical_inertia) return {ErrorCode::inertia_point_mass, index, Field::inertia};
    return {};
  }
  Eigen::SelfAdjointEigenSolver<Matrix3<Scalar>> eig;
  const Matrix3<Scalar> sym = Scalar(0.5) * b.inertia + Scalar(0.5) * b.inertia.transpose();  // no overflow
  eig.computeDirect(sym, Eigen::EigenvaluesOnly);
  const Vector3<Scalar> l = eig.eigenvalues();  // ascending
  const Scalar trace = l.sum();
  if (!(l(0) >= -tol * trace)) return {ErrorCode::inertia_indefinite, index, Field::inertia};  // NaN too
  if (!options.physical_inertia) return {};
  if (b.mass == Scalar(0)) return {ErrorCode::inertia_without_mass, index, Field::inertia};
  if (!(l(0) > Scalar(16) * std::numeric_limits<Scalar>::epsilon() * trace))
    return {ErrorCode::inertia_not_positive_definite, index, Field::inertia};
  // Principal moments of a real body: each at most the sum of the other two (1e-6 slack
  // for the thin plates and rods whose moments are written with a few digits).
  if (l(0) + l(1) < l(2) - Scalar(1e-6) * trace)
    return {ErrorCode::inertia_triangle_inequality, index, Field::inertia};
  return {};
}

/// Check a model: regular numbering, coordinates, finite numbers, rotations, axes,
/// masses and inertias (by default as the loaders check them: ValidationOptions), limits, that
/// every moving joint moves some mass, and that every recorded body shape still holds
/// (stale_shape: a body written behind its record).
/// Returns the first problem found (body index and field). Allocation-free for fixed
/// sizes; O(number of bodies).
template <class Scalar, int N, int NB>
Error validate(const Model<Scalar, N, NB>& m, ValidationOptions options = {}) noexcept {
  using std::isfinite;
  using std::isnan;
  const int nb = m.num_bodies();
  const int nq = m.num_coordinates();
  if (nb < 1 || nq < 0 || nq > nb - 1 || (N != Dynamic && nq != N)) return {ErrorCode::bad_size, -1, Field::none};
  if (m.base().parent != -1) return {ErrorCode::bad_parent, 0, Field::parent};
  if (Error e = validate_mass_properties(m.base(), 0, options)) return e;
  if (!m.shape_holds(0)) return {ErrorCode::stale_shape, 0, Field::none};

  // Work arrays: on the stack for fixed sizes; a Dynamic model allocates them here
  // (validation runs when a model is built, never in a real-time call).
  Array<unsigned char, add_size(N, 1)> coordinate_used{};
  Array<Scalar, add_size(NB, 1)> subtree_mass{};
  detail::resize_if_dynamic<unsigned char, add_size(N, 1)>(coordinate_used, nq + 1);
  detail::resize_if_dynamic<Scalar, add_size(NB, 1)>(subtree_mass, nb);
  for (int i = 1; i < nb; ++i) {
    const Body<Scalar>& b = m.body(i);
    if (b.parent < 0 || b.parent >= i) return {ErrorCode::bad_parent, i, Field::parent};
    if (b.joint != JointType::fixed && b.joint != JointType::revolute && b.joint != JointType::prismatic)
      return {ErrorCode::bad_value, i, Field::joint};
    if (b.moves()) {
      if (b.coordinate < 0 || b.coordinate >= nq) return {ErrorCode::bad_coordinate_index, i, Field::joint};
      auto& used = coordinate_used[static_cast<std::size_t>(b.coordinate)];
      if (used) return {ErrorCode::bad_coordinate_index, i, Field::joint};
      used = 1;
      if (!b.axis.allFinite()) return {ErrorCode::non_finite, i, Field::axis};
      const Scalar norm = b.axis.norm();
      if (norm < detail::input_tolerance<Scalar>()) return {ErrorCode::zero_axis, i, Field::axis};
      if (std::abs(norm - Scalar(1)) > detail::input_tolerance<Scalar>()) return {ErrorCode::axis_not_unit, i, Field::axis};
    } else if (b.coordinate != -1) {
      return {ErrorCode::fixed_joint_with_coordinate, i, Field::joint};
    } else if (!b.axis.allFinite()) {  // a fixed joint's axis is only reported (SPART's e)
      return {ErrorCode::non_finite, i, Field::axis};
    }
    if (ErrorCode c = detail::check_rotation(b.R_joint); c != ErrorCode::none) return {c, i, Field::joint_transform};
    if (!b.p_joint.allFinite()) return {ErrorCode::non_finite, i, Field::joint_transform};
    if (ErrorCode c = detail::check_rotation(b.R_com); c != ErrorCode::none) return {c, i, Field::body_transform};
    if (!b.p_com.allFinite()) return {ErrorCode::non_finite, i, Field::body_transform};
    if (Error e = validate_mass_properties(b, i, options)) return e;
    if (!m.shape_holds(i)) return {ErrorCode::stale_shape, i, Field::none};
    const JointLimits<Scalar>& l = b.limits;
    if (isnan(l.lower) || isnan(l.upper) || isnan(l.velocity) || isnan(l.effort) || l.lower > l.upper ||
        l.velocity < Scalar(0) || l.effort < Scalar(0))
      return {ErrorCode::bad_limits, i, Field::limits};
  }
  int moving = 0;
  for (int i = 1; i < nb; ++i) moving += m.body(i).moves() ? 1 : 0;
  if (moving != nq) return {ErrorCode::bad_coordinate_index, -1, Field::joint};

  // Every moving joint must move mass: subtree masses by one inward pass.
  if (!(m.total_mass() > Scalar(0))) return {ErrorCode::massless_subtree, 0, Field::mass};
  for (int i = 0; i < nb; ++i) subtree_mass[static_cast<std::size_t>(i)] = m.body(i).mass;
  for (int i = nb - 1; i > 0; --i)
    subtree_mass[static_cast<std::size_t>(m.body(i).parent)] += subtree_mass[static_cast<std::size_t>(i)];
  for (int i = 1; i < nb; ++i)
    if (m.body(i).moves() && !(subtree_mass[static_cast<std::size_t>(i)] > Scalar(0)))
      return {ErrorCode::massless_subtree, i, Field::mass};
  return {};
}

}  // namespace spart
