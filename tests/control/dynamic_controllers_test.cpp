// Torque-level controllers in closed loop with the O(n) forward dynamics: computed-torque
// joint tracking on a free-floating base, base-reaction compensation on a flying base, and
// transpose-Jacobian control of the end-effector pose. The library's FloatingBasePlant (RK4,
// attitude as a unit quaternion) with the controller evaluated at every stage (continuous-time
// control).
#include "../support/random_models.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace spart::test::dynamic_controllers {  // named: the file shares a unity build with others
namespace {

constexpr int kN = 4;
using Vq = VectorN<double, kN>;

using Plant = FloatingBasePlant<double, kN>;
using State = Plant::State;
using Forces = Plant::Forces;

/// A smooth joint reference: q0 + a sin(w t) per joint.
struct Reference {
  Vq center = Vq(0.2, 1.0, 1.2, 0.8), amplitude = Vq(0.3, -0.4, 0.5, 0.2);
  double w = 1.5;
  Vq q(double t) const { return center + amplitude * std::sin(w * t); }
  Vq qd(double t) const { return amplitude * (w * std::cos(w * t)); }
  Vq qdd(double t) const { return amplitude * (-w * w * std::sin(w * t)); }
};

/// Joint gains of the computed-torque tests: 25 /s^2, 10 /s (a double pole at -5).
ComputedTorqueOptions<double, kN> critically_damped() {
  ComputedTorqueOptions<double, kN> o;
  o.stiffness = Vq::Constant(25.0);
  o.damping = Vq::Constant(10.0);
  return o;
}

TEST(ComputedTorque, FloatingBaseJointsTrackAndErrorsDecay) {
  const auto arm = nps_arm();
  ComputedTorque<double, kN> control(arm.model, critically_damped());
  Plant plant(arm.model);
  Forces forces;
  bool ok = true;
  const Reference ref;
  const auto controller = [&](KinematicsData<double, kN>& kin, DynamicsData<double, kN>& dyn, const State& x,
                              double t, Forces& f) {
    EXPECT_TRUE(control(arm.model, kin, dyn, x.joint_positions, ref.q(t), ref.qd(t), ref.qdd(t), Vector6<double>::Zero(),
                        Matrix6N<double, kN>::Zero()));
    f.base.setZero();  // the base is free
    f.joints = control.torques();
  };
  State x;
  x.joint_positions = ref.q(0) + Vq(0.05, -0.05, 0.05, -0.05);  // start 0.05 rad off
  x.joint_rates = ref.qd(0);
  const double h = 0.005;
  double late_error = 0;
  for (int k = 0; k < 1000; ++k) {  // 5 s
    ok = plant.step(arm.model, x, k * h, h, forces, controller) && ok;
    if (k * h >= 4.0) late_error = std::max(late_error, (x.joint_positions - ref.q((k + 1) * h)).cwiseAbs().maxCoeff());
  }
  // e'' + 10 e' + 25 e = 0 (double pole at -5): after 4 s, 0.05 (1 + 5 t) e^(-5 t) ~ 2e-9, plus RK4
  // error of the plant. Measured: 2e-9 rad. The base moved (it is free): the test is not static.
  ASSERT_TRUE(ok);
  EXPECT_LT(late_error, 1e-7);
  EXPECT_GT(x.base_position.norm() + x.base_velocity.norm(), 1e-3);
  std::printf("computed torque: joint error after 4 s %.2e rad\n", late_error);
}

TEST(ComputedTorque, BaseReactionCompensationHoldsTheBase) {
  const auto arm = nps_arm();
  ComputedTorque<double, kN> control(arm.model, critically_damped());
  Plant plant(arm.model);
  Forces forces;
  bool ok = true;
  const Reference ref;
  const auto controller = [&](KinematicsData<double, kN>& kin, DynamicsData<double, kN>& dyn, const State& x,
                              double t, Forces& f) {
    ok = control.base_reaction(arm.model, kin, dyn, Vector6<double>::Zero(), x.joint_positions, ref.q(t), ref.qd(t),
                               ref.qdd(t), Vector6<double>::Zero(), Matrix6N<double, kN>::Zero()) && ok;
    f.base = control.base_force();
    f.joints = control.torques();
  };
  State x;
  x.joint_positions = ref.q(0);
  x.joint_rates = ref.qd(0);
  double base_motion = 0, joint_error = 0, max_force = 0;
  const double h = 0.005;
  for (int k = 0; k < 1000; ++k) {
    ok = plant.step(arm.model, x, k * h, h, forces, controller) && ok;
    base_motion = std::max({base_motion, x.base_position.norm(), x.base_attitude.vec().norm(), x.base_velocity.norm()});
    joint_error = std::max(joint_error, (x.joint_positions - ref.q((k + 1) * h)).cwiseAbs().maxCoeff());
    max_force = std::max(max_force, control.base_force().norm());
  }
  // The base force cancels the arm's reaction exactly: the base does not move (its
  // accelerations are zero up to round-off; measured 4e-17), while the force needed is far from
  // zero (peak 12 N). Bound 1e-12: any uncancelled term moves the base by 1e-3 or more.
  ASSERT_TRUE(ok);
  EXPECT_LT(base_motion, 1e-12);
  EXPECT_LT(joint_error, 1e-7);
  EXPECT_GT(max_force, 1.0);
  std::printf("base reaction compensation: base motion %.2e, joint error %.2e, peak |tau0| %.1f\n", base_motion,
              joint_error, max_force);
}

TEST(TransposeJacobian, EndEffectorReachesTheTargetPose) {
  const auto arm = nps_arm();
  TransposeJacobianOptions<double> o;
  o.body = 4;
  o.point = arm.end_effector.p;
  o.orientation = arm.end_effector.R;
  o.stiffness << 0, 0, 20, 40, 40, 0;  // planar: yaw, x, y
  o.damping << 0, 0, 20, 100, 100, 0;
  o.joint_damping = 1.0;  // damps the arm's null-space motion
  TransposeJacobian<double, kN> control(arm.model, o);
  Plant plant(arm.model);
  Forces forces;
  bool ok = true;
  State x;
  x.joint_positions = Vq(0.2, 1.0, 1.2, 0.8);
  plant.update(arm.model, x);
  const Eigen::Vector3d start = plant.kinematics().r[4] + plant.kinematics().R[4] * o.point;
  const Eigen::Vector3d target = start + Eigen::Vector3d(0.2, -0.15, 0.0);
  const Eigen::Matrix3d R_target = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) * (plant.kinematics().R[4] * o.orientation);
  const auto controller = [&](KinematicsData<double, kN>& kin, DynamicsData<double, kN>& dyn, const State&, double, Forces& f) {
    f.base.setZero();
    f.joints = control(arm.model, kin, dyn, R_target, target, Vector6<double>::Zero());
  };
  const double h = 0.005;
  for (int k = 0; k < 4000; ++k) ok = plant.step(arm.model, x, k * h, h, forces, controller) && ok;  // 20 s
  plant.update(arm.model, x);
  const Eigen::Vector3d p = plant.kinematics().r[4] + plant.kinematics().R[4] * o.point;
  const Eigen::AngleAxisd yaw_error(R_target * (plant.kinematics().R[4] * o.orientation).transpose());
  // A PD in task space on the free-floating arm (the base reacts): the error decays roughly
  // e-fold every 2 s from 0.25 m; measured after 20 s: 2e-5 m. Without joint damping the
  // null-space motion keeps ringing (2e-3 m after 20 s).
  ASSERT_TRUE(ok);
  EXPECT_LT((p - target).norm(), 2e-4);
  EXPECT_LT(yaw_error.angle(), 2e-4);
  std::printf("transpose Jacobian: position error %.2e m, yaw error %.2e rad\n", (p - target).norm(), yaw_error.angle());
}

}  // namespace
}  // namespace spart::test::dynamic_controllers
