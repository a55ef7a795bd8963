// spart/model/nps_arm.hpp - the SPART paper's exemplary system (Table 2, Sec. 4.2): the arm
// of the NPS Floating Spacecraft Simulator, planar, four identical links (and the same arm
// with N links, for the paper's workspace figures).
#pragma once

#include "spart/model/dh.hpp"

namespace spart {

/// A planar arm of N identical links of the SPART paper's exemplary system (Table 2): base
/// 100 kg, 0.75 x 0.75 m (a 0.75 m cube for the out-of-plane moments); 10 kg homogeneous links
/// 0.5 m long with a 0.05 x 0.05 m section, CoM at the geometric centre; revolute joints about
/// the plane normal (z); the first joint on the base's +x face; limits +-90 deg (joint 1) and
/// +-115 deg (the others); the end-effector at the tip of the last link. N = 4 is the NPS
/// floating-simulator arm; N = 2 and 3 are the arms of the paper's Fig. 5.
template <class Scalar, int N>
DhTable<Scalar, N> planar_arm_table() {
  static_assert(N >= 1 && N != Dynamic, "a planar arm of N >= 1 links");
  const Scalar pi = Scalar(3.14159265358979323846);
  const Scalar base_side = Scalar(0.75), base_mass = Scalar(100);
  const Scalar length = Scalar(0.5), width = Scalar(0.05), mass = Scalar(10);
  DhTable<Scalar, N> t;
  t.base_mass = base_mass;
  t.base_inertia = Matrix3<Scalar>::Identity() * (base_mass * (base_side * base_side * 2) / Scalar(12));
  t.base_to_first_joint.p << base_side / 2, Scalar(0), Scalar(0);
  for (int i = 0; i < N; ++i) {
    DhRow<Scalar>& r = t.rows[static_cast<std::size_t>(i)];
    r.type = JointType::revolute;
    r.a = length;
    r.com_to_next << length / 2, Scalar(0), Scalar(0);
    r.mass = mass;
    // Homogeneous bar along x: I_xx = m (w^2 + w^2)/12, I_yy = I_zz = m (l^2 + w^2)/12.
    r.inertia.diagonal() << mass * (width * width * 2) / Scalar(12), mass * (length * length + width * width) / Scalar(12),
        mass * (length * length + width * width) / Scalar(12);
    const Scalar limit = (i == 0 ? Scalar(90) : Scalar(115)) * pi / Scalar(180);
    r.limits.lower = -limit;
    r.limits.upper = limit;
  }
  return t;
}

/// The DH table of the NPS floating-simulator arm: planar_arm_table with four links.
template <class Scalar = double>
DhTable<Scalar, 4> nps_arm_table() {
  return planar_arm_table<Scalar, 4>();
}

/// Model and end-effector frame of a planar_arm_table arm.
template <class Scalar, int N>
DhModel<Scalar, N, N> planar_arm() {
  // The table is valid by construction; a failure here is a bug caught by the tests.
  return model_from_dh(planar_arm_table<Scalar, N>()).value;
}

/// The model and end-effector frame of the NPS floating-simulator arm (4 joints).
template <class Scalar = double>
DhModel<Scalar, 4, 4> nps_arm() {
  return planar_arm<Scalar, 4>();
}

}  // namespace spart
