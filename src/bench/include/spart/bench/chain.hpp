// spart/bench/chain.hpp - the benchmark's serial chains on a floating base (docs/performance.md).
#pragma once

#include "spart/model/model.hpp"

#include <Eigen/Geometry>

namespace spart::bench {

/// Geometry and masses of the chains (base 100 kg, links 10 kg; the performance targets are
/// set on the 7-joint chain, docs/performance.md).
struct ChainSpec {
  double base_mass = 100.0;    ///< kg, a 1 m cube: inertia m/6 about each axis
  double base_half_size = 0.5; ///< m, from the base CoM to joint 1 (along x)
  double link_mass = 10.0;     ///< kg
  double link_length = 0.4;    ///< m, along the link's x; CoM at mid-length
  double link_radius = 0.05;   ///< m, a solid cylinder about x
};

/// n revolute joints in a line along x, their axes alternating z, y, z, ... (joint 1 about z).
/// Each joint's axis is z of its joint frame (joint frames alternate by -90/+90 degrees about
/// x), so that every library can use its z-axis joint. Body frames: CoM at mid-link, axes of
/// the joint frame.
template <class Scalar, int N>
Model<Scalar, N, N> chain_model(int n = N, const ChainSpec& spec = {}) {
  Model<Scalar, N, N> model = [&] {
    if constexpr (N == Dynamic) return Model<Scalar, N, N>(n, n);
    else return Model<Scalar, N, N>();
  }();
  const auto s = [](double v) { return static_cast<Scalar>(v); };
  Body<Scalar>& base = model.edit_body(0);
  base.mass = s(spec.base_mass);
  base.inertia = Matrix3<Scalar>::Identity() * s(spec.base_mass / 6.0 * 4.0 * spec.base_half_size * spec.base_half_size);
  const double m = spec.link_mass, r = spec.link_radius, l = spec.link_length;
  const double axial = 0.5 * m * r * r, transverse = m * (3.0 * r * r + l * l) / 12.0;
  for (int i = 1; i <= model.num_links(); ++i) {
    Body<Scalar>& b = model.edit_body(i);
    b.parent = i - 1;
    b.joint = JointType::revolute;
    b.coordinate = i - 1;
    b.axis = Vector3<Scalar>::UnitZ();
    const double turn = i == 1 ? 0.0 : (i % 2 == 0 ? -1.0 : 1.0) * 1.5707963267948966;  // z -> y -> z
    // (in double and rounded: float's own cos(pi/2) path leaves R(0, 0) = 1 - 2^-24, not a turn about x)
    b.R_joint = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitX()).toRotationMatrix().cast<Scalar>();
    b.p_joint = Vector3<Scalar>(s(i == 1 ? spec.base_half_size : 0.5 * l), Scalar(0), Scalar(0));
    b.p_com = Vector3<Scalar>(s(0.5 * l), Scalar(0), Scalar(0));
    b.mass = s(m);
    b.inertia = Vector3<Scalar>(s(axial), s(transverse), s(transverse)).asDiagonal();
  }
  model.record_shapes();
  return model;
}

}  // namespace spart::bench
