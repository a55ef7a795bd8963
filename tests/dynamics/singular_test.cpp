// The documented behaviour on singular and non-finite input (docs/dynamics.md): the solvers
// return false, nothing crashes, and finite input on a regular model returns true.
#include "../support/random_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace spart::test {
namespace {

struct Outcome {
  bool forward, cholesky, floating;
};

Outcome run(const ModelXd& model, const State& s) {
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  DenseDynamicsData<double, Dynamic> dense(model);
  update_kinematics(model, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  Vector6<double> u0dot = Vector6<double>::Zero();
  Eigen::VectorXd umdot, taum;
  Outcome r{};
  r.forward = forward_dynamics(model, kin, dyn, s.tau0, s.taum, s.wF0, s.wFm, u0dot, umdot);
  r.cholesky = forward_dynamics_cholesky(model, kin, dyn, dense, s.tau0, s.taum, s.wF0, s.wFm, u0dot, umdot);
  r.floating = floating_inverse_dynamics(model, kin, dyn, s.umdot, s.wF0, s.wFm, u0dot, taum);
  return r;
}

TEST(SingularInput, RegularModelSucceeds) {
  std::mt19937 rng(3);
  const ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute);
  const Outcome r = run(model, random_state(rng, 3, 3));
  EXPECT_TRUE(r.forward && r.cholesky && r.floating);
}

/// A 3-link chain whose last link is a point mass at the last joint's origin. It passes validate
/// (mass behind the joint, PSD inertia allowed), but that joint moves no inertia.
ModelXd chain_with_point_mass_tip(std::mt19937& rng) {
  ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute);
  Body<double>& tip = model.edit_body(3);
  tip.inertia.setZero();
  tip.p_com.setZero();
  return model;
}

TEST(SingularInput, JointThatMovesNoInertiaIsReported) {
  // H is singular, pivot d = 0.
  std::mt19937 rng(4);
  const ModelXd model = chain_with_point_mass_tip(rng);
  ASSERT_TRUE(validate(model, ValidationOptions{false}).ok());
  const Outcome r = run(model, random_state(rng, 3, 3));
  EXPECT_FALSE(r.forward);
  EXPECT_FALSE(r.cholesky);
  EXPECT_TRUE(r.floating);  // the base block is still regular
}

TEST(SingularInput, JointThatMovesNoInertiaHasAnExactlyZeroRowAndColumnInH) {
  // The same tip: its wrench M~_3 p_3 is exactly 0 about its own CoM, so H's diagonal entry and
  // (the tip has no descendants) its whole row and column are exactly 0, on every FPU, not
  // rounding noise that a Cholesky could take for a small positive pivot.
  std::mt19937 rng(4);
  const ModelXd model = chain_with_point_mass_tip(rng);
  const State s = random_state(rng, 3, 3);
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  update_kinematics(model, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  Eigen::MatrixXd H;
  generalized_inertia(model, kin, dyn, H);
  const int j = 6 + model.body(3).coordinate;
  for (int i = 0; i < H.rows(); ++i) {
    EXPECT_EQ(H(i, j), 0.0) << "row " << i;
    EXPECT_EQ(H(j, i), 0.0) << "column " << i;
  }
  EXPECT_GT(H(j - 1, j - 1), 0.0);  // the joint before it moves the tip's mass
}

TEST(SingularInput, JointThatMovesAlmostNoInertiaIsNotSingular) {
  // The same point mass 1 um off the joint's origin: pivot m (1e-6)^2 > 0, so the calls succeed,
  // with large but finite accelerations, and the pivot is there for the caller to judge.
  std::mt19937 rng(4);
  ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute);
  Body<double>& tip = model.edit_body(3);
  tip.inertia.setZero();
  tip.p_com = Eigen::Vector3d(1, 2, 3).cross(tip.axis).normalized() * 1e-6;  // off the axis
  const State s = random_state(rng, 3, 3);
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  update_kinematics(model, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  Vector6<double> u0dot = Vector6<double>::Zero();
  Eigen::VectorXd umdot;
  EXPECT_TRUE(forward_dynamics(model, kin, dyn, s.tau0, s.taum, s.wF0, s.wFm, u0dot, umdot));
  EXPECT_GT(std::abs(umdot(2)), 1e6);
  EXPECT_NEAR(dyn.pivot[3], tip.mass * 1e-12, 1e-3 * tip.mass * 1e-12);
}

TEST(SingularInput, FloatingBaseWithSingularBaseBlockIsReported) {
  // Every body a point mass on one line through the base CoM, moved along that line by a
  // prismatic joint: no inertia about the line, so H0 = P0^T M~_0 P0 is singular.
  ModelXd model(1, 1);
  model.edit_body(0).mass = 10.0;
  model.edit_body(0).inertia.setZero();
  Body<double>& b = model.edit_body(1);
  b.parent = 0;
  b.joint = JointType::prismatic;
  b.coordinate = 0;
  b.axis = Eigen::Vector3d::UnitX();
  b.p_joint = Eigen::Vector3d(0.5, 0, 0);
  b.mass = 2.0;
  b.inertia.setZero();
  ASSERT_TRUE(validate(model, ValidationOptions{false}).ok());
  std::mt19937 rng(6);
  State s = random_state(rng, 1, 1);
  s.R0.setIdentity();
  const Outcome r = run(model, s);
  EXPECT_FALSE(r.floating);
  EXPECT_FALSE(r.forward);
}

TEST(SingularInput, NonFiniteInputIsReported) {
  std::mt19937 rng(5);
  const ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute);
  const State good = random_state(rng, 3, 3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  State s = good;
  s.taum(1) = nan;
  EXPECT_FALSE(run(model, s).forward);
  EXPECT_FALSE(run(model, s).cholesky);
  s = good;
  s.qm(0) = std::numeric_limits<double>::infinity();
  const Outcome r = run(model, s);
  EXPECT_FALSE(r.forward || r.cholesky || r.floating);
  s = good;
  s.wFm(4, 2) = nan;
  EXPECT_FALSE(run(model, s).floating);
}

}  // namespace
}  // namespace spart::test
