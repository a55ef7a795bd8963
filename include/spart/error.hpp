// spart/error.hpp - how builders and validators report bad input (the core has no exceptions).
#pragma once

namespace spart {

/// What is wrong with a model or its input. Every code has a fixed English text
/// (describe()); the element is named by body index (and by name in host tools).
enum class ErrorCode {
  none = 0,
  bad_size,                 ///< counts do not match (bodies, coordinates, template sizes)
  bad_parent,               ///< parent index not smaller than the body's own index (or negative)
  bad_coordinate_index,     ///< a moving joint's coordinate index is out of range or used twice
  fixed_joint_with_coordinate,
  non_finite,               ///< NaN or infinity in a number
  negative_mass,
  inertia_not_symmetric,
  inertia_not_positive_definite,  ///< a principal moment is zero (positive semi-definite only)
  inertia_indefinite,       ///< a principal moment is negative beyond round-off
  inertia_point_mass,       ///< mass but no rotational inertia
  inertia_triangle_inequality,
  inertia_without_mass,     ///< zero mass but non-zero rotational inertia
  zero_axis,                ///< a moving joint's axis has (near) zero length
  axis_not_unit,            ///< a moving joint's axis is not of unit length (builders normalize)
  not_a_rotation,           ///< a fixed transform's rotation part is not orthonormal with det +1
  massless_subtree,         ///< a moving joint (or the whole system) moves no mass
  joint_moves_no_inertia,   ///< a moving joint's column of H is zero (a point mass on its axis)
  bad_limits,               ///< lower limit above upper limit, or a negative rate/effort limit
  bad_value,                ///< any other out-of-range parameter of a builder
  stale_shape,              ///< a body was written behind its recorded shape (Model::record_shapes)
};

/// Fixed text for an error code.
constexpr const char* describe(ErrorCode c) noexcept {
  switch (c) {
    case ErrorCode::none: return "no error";
    case ErrorCode::bad_size: return "sizes do not match";
    case ErrorCode::bad_parent: return "parent index must be smaller than the body's own index (regular numbering)";
    case ErrorCode::bad_coordinate_index: return "joint coordinate index out of range or used twice";
    case ErrorCode::fixed_joint_with_coordinate: return "a fixed joint must not have a coordinate";
    case ErrorCode::non_finite: return "number is NaN or infinite";
    case ErrorCode::negative_mass: return "mass is negative";
    case ErrorCode::inertia_not_symmetric: return "inertia matrix is not symmetric";
    case ErrorCode::inertia_not_positive_definite: return "inertia matrix is not positive definite (a principal moment is zero)";
    case ErrorCode::inertia_indefinite: return "inertia matrix has a negative principal moment";
    case ErrorCode::inertia_point_mass: return "a point mass (mass without rotational inertia)";
    case ErrorCode::inertia_triangle_inequality: return "principal moments of inertia violate the triangle inequality";
    case ErrorCode::inertia_without_mass: return "body has rotational inertia but zero mass";
    case ErrorCode::zero_axis: return "joint axis has zero length";
    case ErrorCode::axis_not_unit: return "joint axis is not a unit vector";
    case ErrorCode::not_a_rotation: return "rotation matrix is not orthonormal with determinant +1";
    case ErrorCode::massless_subtree: return "joint moves no mass (its whole subtree is massless)";
    case ErrorCode::joint_moves_no_inertia:
      return "it moves no inertia (all the mass it carries lies on its axis): H would be singular";
    case ErrorCode::bad_limits: return "joint limits are inconsistent";
    case ErrorCode::bad_value: return "parameter out of range";
    case ErrorCode::stale_shape: return "body changed after its shape was recorded (call record_shapes())";
  }
  return "unknown error";
}

/// Which part of a body the error is about.
enum class Field { none, parent, joint, axis, joint_transform, body_transform, mass, inertia, limits };

constexpr const char* describe(Field f) noexcept {
  switch (f) {
    case Field::none: return "";
    case Field::parent: return "parent";
    case Field::joint: return "joint";
    case Field::axis: return "joint axis";
    case Field::joint_transform: return "joint frame transform";
    case Field::body_transform: return "centre-of-mass frame transform";
    case Field::mass: return "mass";
    case Field::inertia: return "inertia";
    case Field::limits: return "joint limits";
  }
  return "";
}

/// Result of validation: code none means valid. `body` is the body index
/// (0 = base, k = the link carried by joint k), -1 when the error is about the whole model.
struct Error {
  ErrorCode code = ErrorCode::none;
  int body = -1;
  Field field = Field::none;
  constexpr bool ok() const noexcept { return code == ErrorCode::none; }
  constexpr explicit operator bool() const noexcept { return !ok(); }
};

/// A built value or the reason it could not be built.
template <class T>
struct Result {
  T value{};
  Error error{};
  bool ok() const noexcept { return error.ok(); }
};

}  // namespace spart
