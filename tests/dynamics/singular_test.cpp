// The documented behaviour on singular and non-finite input (docs/dynamics.md): the solvers
// return false, nothing crashes, and finite input on a regular model returns true.
#include "../support/random_models.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace spart::test {
namespace {

struct Outcome {
  bool forward, cholesky, floating;
};

Outcome run(const ModelXd& model, const State& s) {
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  update_kinematics(model, kin, s.R0, s.r0, s.qm, s.u0, s.um);
  Vector6<double> u0dot = Vector6<double>::Zero();
  Eigen::VectorXd umdot, taum;
  Outcome r{};
  r.forward = forward_dynamics(model, kin, dyn, s.um, s.tau0, s.taum, s.wF0, s.wFm, u0dot, umdot);
  r.cholesky = forward_dynamics_cholesky(model, kin, dyn, s.um, s.tau0, s.taum, s.wF0, s.wFm, u0dot, umdot);
  r.floating = floating_inverse_dynamics(model, kin, dyn, s.um, s.umdot, s.wF0, s.wFm, u0dot, taum);
  return r;
}

TEST(SingularInput, RegularModelSucceeds) {
  std::mt19937 rng(3);
  const ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute);
  const Outcome r = run(model, random_state(rng, 3, 3));
  EXPECT_TRUE(r.forward && r.cholesky && r.floating);
}

TEST(SingularInput, JointThatMovesNoInertiaIsReported) {
  // Last link: a point mass at the last joint's origin. It passes validate (mass behind the
  // joint, PSD inertia allowed), but that joint moves no inertia: H is singular, pivot d = 0.
  std::mt19937 rng(4);
  ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute);
  Body<double>& tip = model.body(3);
  tip.inertia.setZero();
  tip.p_com.setZero();
  ASSERT_TRUE(validate(model, ValidationOptions{false}).ok());
  const Outcome r = run(model, random_state(rng, 3, 3));
  EXPECT_FALSE(r.forward);
  EXPECT_FALSE(r.cholesky);
  EXPECT_TRUE(r.floating);  // the base block is still regular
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
