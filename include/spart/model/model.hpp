// spart/model/model.hpp - the kinematic tree: a base spacecraft (body 0) and NB links.
#pragma once

#include "spart/config.hpp"
#include "spart/model/body_shape.hpp"

#include <limits>

namespace spart {

enum class JointType : unsigned char { fixed = 0, revolute = 1, prismatic = 2 };  // SPART's codes

/// Position, rate and effort limits of a joint (infinite when the joint has none).
template <class Scalar>
struct JointLimits {
  Scalar lower = -std::numeric_limits<Scalar>::infinity();
  Scalar upper = std::numeric_limits<Scalar>::infinity();
  Scalar velocity = std::numeric_limits<Scalar>::infinity();
  Scalar effort = std::numeric_limits<Scalar>::infinity();
};

/// One body of the tree and the joint that connects it to its parent.
/// Frames (SPART's robot struct, see docs/conventions.md):
///   parent CoM frame --(R_joint, p_joint)--> joint frame (fixed on the parent, at q = 0)
///   joint frame --(joint motion about/along `axis`)--> moved joint frame
///   moved joint frame --(R_com, p_com)--> this body's CoM frame
/// For body 0 (the base) only mass and inertia are used; its CoM frame is the base frame.
template <class Scalar>
struct Body {
  int parent = -1;                               ///< parent body index (< own index); -1 for the base
  JointType joint = JointType::fixed;
  int coordinate = -1;                           ///< index into qm of a moving joint, -1 if fixed
  Vector3<Scalar> axis = Vector3<Scalar>::UnitZ();  ///< unit joint axis in the joint frame
  Matrix3<Scalar> R_joint = Matrix3<Scalar>::Identity();  ///< SPART joints(k).T rotation
  Vector3<Scalar> p_joint = Vector3<Scalar>::Zero();      ///< SPART joints(k).T translation
  Matrix3<Scalar> R_com = Matrix3<Scalar>::Identity();    ///< SPART links(k).T rotation
  Vector3<Scalar> p_com = Vector3<Scalar>::Zero();        ///< SPART links(k).T translation
  Scalar mass = Scalar(0);
  Matrix3<Scalar> inertia = Matrix3<Scalar>::Zero();      ///< about the CoM, in the CoM frame
  JointLimits<Scalar> limits{};

  bool moves() const noexcept { return joint != JointType::fixed; }

  template <class NewScalar>
  Body<NewScalar> cast() const {
    Body<NewScalar> b;
    b.parent = parent; b.joint = joint; b.coordinate = coordinate;
    b.axis = axis.template cast<NewScalar>();
    b.R_joint = R_joint.template cast<NewScalar>(); b.p_joint = p_joint.template cast<NewScalar>();
    b.R_com = R_com.template cast<NewScalar>(); b.p_com = p_com.template cast<NewScalar>();
    b.mass = static_cast<NewScalar>(mass); b.inertia = inertia.template cast<NewScalar>();
    b.limits = {static_cast<NewScalar>(limits.lower), static_cast<NewScalar>(limits.upper),
                static_cast<NewScalar>(limits.velocity), static_cast<NewScalar>(limits.effort)};
    return b;
  }
};

/// A spacecraft-manipulator system: body 0 is the base, bodies 1..NB the links, N of
/// whose joints move (one coordinate each). Fixed joints are kept as bodies with no
/// coordinate, so every SPART link keeps its own index, frame and outputs.
/// N and NB are compile-time sizes, or spart::Dynamic (then set at construction).
/// Each body's shape (BodyShape: a joint frame that is the identity or a turn about x, y or z,
/// a joint axis along x, y or z, a CoM frame parallel to the joint frame, a diagonal inertia) is
/// recorded with it, so that the kinematics need not look for it on every call (docs/kinematics.md,
/// "Body shapes"); bodies are written through set_body (records) or edit_body (forgets until
/// record_shape(i) or record_shapes()), never behind the record's back (validate() reports a
/// stale record, debug builds assert).
template <class Scalar_, int N_, int NB_ = N_>
struct Model {
  using Scalar = Scalar_;
  static constexpr int N = N_;    ///< moving joints (coordinates), or Dynamic
  static constexpr int NB = NB_;  ///< links excluding the base, or Dynamic
  static_assert(N == Dynamic || NB == Dynamic || NB >= N, "a model has at least as many links as coordinates");
  static_assert((N == Dynamic) == (NB == Dynamic), "N and NB are both fixed or both Dynamic");

  Model() = default;
  /// Runtime-sized model (N = NB = Dynamic): allocates here, never in an algorithm.
  Model(int num_links, int num_coordinates) : num_coordinates_(num_coordinates) {
    static_assert(NB == Dynamic, "only a Dynamic model takes sizes at run time");
    detail::resize_if_dynamic<Body<Scalar>, add_size(NB, 1)>(bodies_, num_links + 1);
    detail::resize_if_dynamic<BodyShape, add_size(NB, 1)>(shapes_, num_links + 1);
  }

  int num_links() const noexcept { return static_cast<int>(bodies_.size()) - 1; }
  int num_bodies() const noexcept { return static_cast<int>(bodies_.size()); }
  int num_coordinates() const noexcept { return num_coordinates_; }
  /// The bodies, index 0 the base (read-only: write through edit_body(i) or set_body).
  const Array<Body<Scalar>, add_size(NB, 1)>& bodies() const noexcept { return bodies_; }
  const Body<Scalar>& base() const noexcept { return bodies_[0]; }
  const Body<Scalar>& body(int i) const noexcept { return bodies_[static_cast<std::size_t>(i)]; }
  /// Body i to edit (i = 0: the base). Forgets its recorded shape: forward kinematics then
  /// looks at its frames on every call, as for a body never recorded, until record_shape(i),
  /// record_shapes() or set_body records it again. (Reading goes through body(i), which keeps the shape; a
  /// reference from here written after record_shapes() is caught by an assertion in debug builds.)
  Body<Scalar>& edit_body(int i) noexcept {
    shapes_[static_cast<std::size_t>(i)] = BodyShape{};
    return bodies_[static_cast<std::size_t>(i)];
  }
  /// Replace body i and record its shape.
  void set_body(int i, const Body<Scalar>& b) noexcept {
    bodies_[static_cast<std::size_t>(i)] = b;
    record_shape(i);
  }
  /// What forward kinematics may skip for body i (BodyShape::recorded false: nothing recorded).
  const BodyShape& shape(int i) const noexcept { return shapes_[static_cast<std::size_t>(i)]; }
  /// Record body i's shape (after edit_body(i): a payload's new mass and inertia, say).
  void record_shape(int i) noexcept { shapes_[static_cast<std::size_t>(i)] = shape_now(i); }
  /// False when body i's recorded shape is not what its numbers state any more (the body was
  /// written behind the record); true for a body without one. validate() and debug asserts.
  bool shape_holds(int i) const noexcept { return !shape(i).recorded || shape(i) == shape_now(i); }
  /// Record every body's shape (each model builder here calls it last). O(n), no allocation.
  void record_shapes() noexcept {
    for (int i = 0; i < num_bodies(); ++i) record_shape(i);
  }

  Scalar total_mass() const noexcept {
    Scalar m(0);
    for (const auto& b : bodies_) m += b.mass;
    return m;
  }

  /// Same model in another scalar type (e.g. float for a Cortex-M4F).
  template <class NewScalar>
  Model<NewScalar, N, NB> cast() const {
    Model<NewScalar, N, NB> m = make_like<NewScalar, N, NB>();
    for (int i = 0; i < num_bodies(); ++i) m.set_body(i, body(i).template cast<NewScalar>());
    return m;
  }

  /// Empty model of other sizes with room for this one's bodies (helper for conversions).
  template <class S2, int N2, int NB2>
  Model<S2, N2, NB2> make_like() const {
    if constexpr (NB2 == Dynamic) return Model<S2, N2, NB2>(num_links(), num_coordinates());
    else return Model<S2, N2, NB2>();
  }

 private:
  Array<Body<Scalar>, add_size(NB, 1)> bodies_{};
  Array<BodyShape, add_size(NB, 1)> shapes_{};  // derived from bodies_: edit_body forgets, set_body and record_shape(s) record
  int num_coordinates_ = N == Dynamic ? 0 : N;

  BodyShape shape_now(int i) const noexcept {
    const Body<Scalar>& b = body(i);
    return detail::shape_of(b.R_joint, b.axis, b.R_com, b.inertia);
  }
};

template <class Scalar> using ModelX = Model<Scalar, Dynamic, Dynamic>;
using ModelXd = ModelX<double>;

}  // namespace spart
