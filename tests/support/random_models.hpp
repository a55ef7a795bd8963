// Test support: random trees (serial, branched at the base, branched mid-arm, with
// prismatic and fixed joints) with physical mass properties, and random states.
#pragma once

#include "evaluate.hpp"
#include "spart/spart.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace spart::test {

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

inline Eigen::Vector3d random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

/// Inertia of a box with random sides (so it is physical), turned by a random rotation.
inline Eigen::Matrix3d random_inertia(std::mt19937& rng, double mass) {
  std::uniform_real_distribution<double> side(0.05, 0.6);
  const double a = side(rng), b = side(rng), c = side(rng);
  const Eigen::Vector3d moments(mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12);
  const Eigen::Matrix3d R = random_rotation(rng);
  return R * moments.asDiagonal() * R.transpose();
}

enum class JointMix { revolute, mixed };

/// Frames of random_tree's bodies: every one a random rotation and axis (`general`), or
/// (`shaped`) by body index the shapes forward kinematics takes shortcuts for (BodyShape):
/// joint frame the identity (i % 4 = 1), a random turn about x, y or z (i % 4 = 2, 3) or random;
/// joint axis along x, y or z (i % 3 != 0) or random; CoM frame parallel (i odd) or random;
/// inertia diagonal (i even) or random.
enum class Frames { general, shaped };

/// R turned by a random angle about coordinate axis a, entries set exactly as
/// detail::rotation_shape recognizes them.
inline Eigen::Matrix3d random_turn_about(int a, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  const double t = angle(rng), c = std::cos(t), s = std::sin(t);
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(i, i) = R(j, j) = c;
  R(j, i) = s;
  R(i, j) = -s;
  return R;
}

/// A tree with the given parents (parents[i-1] = parent of body i). With JointMix::mixed,
/// every third joint is prismatic; fixed_bodies are on fixed joints. Shapes recorded.
inline ModelXd random_tree(const std::vector<int>& parents, std::mt19937& rng, JointMix mix = JointMix::mixed,
                           const std::vector<int>& fixed_bodies = {}, Frames frames = Frames::general) {
  const int n = static_cast<int>(parents.size());
  int nq = 0;
  auto is_fixed = [&](int i) {
    for (int f : fixed_bodies)
      if (f == i) return true;
    return false;
  };
  for (int i = 1; i <= n; ++i) nq += is_fixed(i) ? 0 : 1;
  ModelXd m(n, nq);
  std::uniform_real_distribution<double> mass(0.5, 20.0);
  m.edit_body(0).mass = 150.0;
  m.edit_body(0).inertia = random_inertia(rng, 150.0);
  int q = 0;
  for (int i = 1; i <= n; ++i) {
    Body<double>& b = m.edit_body(i);
    b.parent = parents[static_cast<std::size_t>(i - 1)];
    if (is_fixed(i)) {
      b.joint = JointType::fixed;
      b.coordinate = -1;
    } else {
      b.joint = (mix == JointMix::mixed && i % 3 == 0) ? JointType::prismatic : JointType::revolute;
      b.coordinate = q++;
    }
    b.axis = random_vector(rng, 1.0).normalized();
    b.R_joint = random_rotation(rng);
    b.p_joint = random_vector(rng, 0.5);
    b.R_com = random_rotation(rng);
    b.p_com = random_vector(rng, 0.4);
    b.mass = mass(rng);
    b.inertia = random_inertia(rng, b.mass);
    if (frames == Frames::shaped) {
      if (i % 4 == 1) b.R_joint.setIdentity();
      if (i % 4 == 2 || i % 4 == 3) b.R_joint = random_turn_about(i % 3, rng);
      if (i % 3 != 0) b.axis = (i % 6 < 3 ? 1.0 : -1.0) * Eigen::Vector3d::Unit((i / 3 + i) % 3);  // +y +z -z -x +x +y
      if (i % 2 == 1) b.R_com.setIdentity();
      if (i % 2 == 0) {  // the diagonal of a physical inertia is itself a physical inertia
        const Eigen::Vector3d moments = b.inertia.diagonal();
        b.inertia = moments.asDiagonal();
      }
    }
  }
  m.record_shapes();
  return m;
}

/// Uniform [-1, 1] state and accelerations for a model with nq coordinates and, when nl > 0,
/// loads (wrenches on the base and nl links, tau0, taum).
inline State random_state(std::mt19937& rng, int nq, int nl = 0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s;
  s.R0 = random_rotation(rng);
  s.r0 = random_vector(rng, 1.0);
  s.qm = Eigen::VectorXd::NullaryExpr(nq, [&] { return u(rng); });
  s.um = Eigen::VectorXd::NullaryExpr(nq, [&] { return u(rng); });
  s.umdot = Eigen::VectorXd::NullaryExpr(nq, [&] { return u(rng); });
  s.u0 = Vector6<double>::NullaryExpr([&] { return u(rng); });
  s.u0dot = Vector6<double>::NullaryExpr([&] { return u(rng); });
  if (nl == 0) return s;  // kinematics only: the loads stay zero and draw nothing
  s.wF0 = Vector6<double>::NullaryExpr([&] { return u(rng); });
  s.wFm = Eigen::MatrixXd::NullaryExpr(6, nl, [&] { return u(rng); });
  s.tau0 = Vector6<double>::NullaryExpr([&] { return u(rng); });
  s.taum = Eigen::VectorXd::NullaryExpr(nq, [&] { return u(rng); });
  return s;
}

/// The named topologies every independent-route test runs on.
struct Topology {
  const char* name;
  std::vector<int> parents;
  std::vector<int> fixed;
  Frames frames = Frames::general;
};

inline std::vector<Topology> topologies() {
  return {
      {"serial7", {0, 1, 2, 3, 4, 5, 6}, {}},
      {"branched_at_base", {0, 1, 2, 0, 4, 5}, {}},
      {"branched_mid_arm", {0, 1, 2, 3, 2, 5, 6, 3}, {}},  // arms start on links 2 and 3
      {"with_fixed_joints", {0, 1, 2, 3, 4, 2, 6}, {1, 5}},
      {"serial_with_fixed_joints", {0, 1, 2, 3, 4, 5}, {3, 6}},           // fixed mid-arm and at the tip
      {"arms_from_base_with_fixed", {0, 1, 2, 0, 4, 5, 0}, {1, 6}},      // three arms on the base
      {"serial7_shaped", {0, 1, 2, 3, 4, 5, 6}, {}, Frames::shaped},       // frames forward kinematics
      {"with_fixed_joints_shaped", {0, 1, 2, 3, 4, 2, 6}, {1, 5}, Frames::shaped},  // takes shortcuts for
  };
}

}  // namespace spart::test
