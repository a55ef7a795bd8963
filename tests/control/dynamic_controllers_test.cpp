// Torque-level controllers in closed loop with the O(n) forward dynamics: computed-torque
// joint tracking on a free-floating base, base-reaction compensation on a flying base, and
// transpose-Jacobian control of the end-effector pose. RK4 on the full state (attitude as a
// unit quaternion); the controller is evaluated at every stage (continuous-time control).
#include "../support/random_models.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace spart::test {
namespace {

constexpr int kN = 4;
using Vq = VectorN<double, kN>;

struct State {
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
  Eigen::Vector3d r0 = Eigen::Vector3d::Zero();
  Vq qm = Vq::Zero();
  Vector6<double> u0 = Vector6<double>::Zero();
  Vq um = Vq::Zero();
};

struct Rate {
  Eigen::Vector4d dq0;
  Eigen::Vector3d dr0;
  Vq dqm;
  Vector6<double> du0;
  Vq dum;
};

struct Plant {
  /// Generalized forces [tau0; taum] for the state in kin at time t.
  using Controller = std::function<void(KinematicsData<double, kN>&, DynamicsData<double, kN>&, const State&, double,
                                        Vector6<double>&, Vq&)>;
  const Model<double, kN>& model;
  KinematicsData<double, kN> kin{model};
  DynamicsData<double, kN> dyn{model};

  void update(const State& x) { update_kinematics(model, kin, x.q0.toRotationMatrix(), x.r0, x.qm, x.u0, x.um); }
  Rate rate(const State& x, double t, const Controller& c) {
    update(x);
    Vector6<double> tau0 = Vector6<double>::Zero();
    Vq taum = Vq::Zero();
    c(kin, dyn, x, t, tau0, taum);
    update(x);  // the controller may have used kin for its own calls
    Rate r;
    const Eigen::Quaterniond w(0.0, x.u0(0), x.u0(1), x.u0(2));
    r.dq0 = 0.5 * (x.q0 * w).coeffs();
    r.dr0 = x.u0.tail<3>();
    r.dqm = x.um;
    EXPECT_TRUE(forward_dynamics(model, kin, dyn, tau0, taum, Vector6<double>::Zero(), Matrix6N<double, kN>::Zero(),
                                 r.du0, r.dum));
    return r;
  }
  static State advance(const State& x, const Rate& r, double h) {
    State y;
    y.q0.coeffs() = x.q0.coeffs() + h * r.dq0;
    y.q0.normalize();
    y.r0 = x.r0 + h * r.dr0;
    y.qm = x.qm + h * r.dqm;
    y.u0 = x.u0 + h * r.du0;
    y.um = x.um + h * r.dum;
    return y;
  }
  State step(const State& x, double t, double h, const Controller& c) {
    const Rate k1 = rate(x, t, c), k2 = rate(advance(x, k1, h / 2), t + h / 2, c);
    const Rate k3 = rate(advance(x, k2, h / 2), t + h / 2, c), k4 = rate(advance(x, k3, h), t + h, c);
    Rate s;
    s.dq0 = (k1.dq0 + 2 * k2.dq0 + 2 * k3.dq0 + k4.dq0) / 6;
    s.dr0 = (k1.dr0 + 2 * k2.dr0 + 2 * k3.dr0 + k4.dr0) / 6;
    s.dqm = (k1.dqm + 2 * k2.dqm + 2 * k3.dqm + k4.dqm) / 6;
    s.du0 = (k1.du0 + 2 * k2.du0 + 2 * k3.du0 + k4.du0) / 6;
    s.dum = (k1.dum + 2 * k2.dum + 2 * k3.dum + k4.dum) / 6;
    return advance(x, s, h);
  }
};

/// A smooth joint reference: q0 + a sin(w t) per joint.
struct Reference {
  Vq center = Vq(0.2, 1.0, 1.2, 0.8), amplitude = Vq(0.3, -0.4, 0.5, 0.2);
  double w = 1.5;
  Vq q(double t) const { return center + amplitude * std::sin(w * t); }
  Vq qd(double t) const { return amplitude * (w * std::cos(w * t)); }
  Vq qdd(double t) const { return amplitude * (-w * w * std::sin(w * t)); }
};

TEST(ComputedTorque, FloatingBaseJointsTrackAndErrorsDecay) {
  const auto arm = nps_arm();
  ComputedTorqueOptions<double, kN> o;
  o.stiffness = Vq::Constant(25.0);
  o.damping = Vq::Constant(10.0);
  ComputedTorque<double, kN> control(arm.model, o);
  Plant plant{arm.model};
  const Reference ref;
  const auto controller = [&](KinematicsData<double, kN>& kin, DynamicsData<double, kN>& dyn, const State& x,
                              double t, Vector6<double>& tau0, Vq& taum) {
    EXPECT_TRUE(control(arm.model, kin, dyn, x.qm, ref.q(t), ref.qd(t), ref.qdd(t), Vector6<double>::Zero(),
                        Matrix6N<double, kN>::Zero()));
    tau0.setZero();  // the base is free
    taum = control.torques();
  };
  State x;
  x.qm = ref.q(0) + Vq(0.05, -0.05, 0.05, -0.05);  // start 0.05 rad off
  x.um = ref.qd(0);
  const double h = 0.005;
  double late_error = 0;
  for (int k = 0; k < 1000; ++k) {  // 5 s
    x = plant.step(x, k * h, h, controller);
    if (k * h >= 4.0) late_error = std::max(late_error, (x.qm - ref.q((k + 1) * h)).cwiseAbs().maxCoeff());
  }
  // e'' + 10 e' + 25 e = 0 (double pole at -5): after 4 s, 0.05 (1 + 5 t) e^(-5 t) ~ 2e-9, plus RK4
  // error of the plant. Measured: 2e-9 rad. The base moved (it is free): the test is not static.
  EXPECT_LT(late_error, 1e-7);
  EXPECT_GT(x.r0.norm() + x.u0.norm(), 1e-3);
  std::printf("computed torque: joint error after 4 s %.2e rad\n", late_error);
}

TEST(ComputedTorque, BaseReactionCompensationHoldsTheBase) {
  const auto arm = nps_arm();
  ComputedTorqueOptions<double, kN> o;
  o.stiffness = Vq::Constant(25.0);
  o.damping = Vq::Constant(10.0);
  ComputedTorque<double, kN> control(arm.model, o);
  Plant plant{arm.model};
  const Reference ref;
  const auto controller = [&](KinematicsData<double, kN>& kin, DynamicsData<double, kN>& dyn, const State& x,
                              double t, Vector6<double>& tau0, Vq& taum) {
    control.base_reaction(arm.model, kin, dyn, Vector6<double>::Zero(), x.qm, ref.q(t), ref.qd(t), ref.qdd(t),
                          Vector6<double>::Zero(), Matrix6N<double, kN>::Zero());
    tau0 = control.base_force();
    taum = control.torques();
  };
  State x;
  x.qm = ref.q(0);
  x.um = ref.qd(0);
  double base_motion = 0, joint_error = 0, max_force = 0;
  const double h = 0.005;
  for (int k = 0; k < 1000; ++k) {
    x = plant.step(x, k * h, h, controller);
    base_motion = std::max({base_motion, x.r0.norm(), x.q0.vec().norm(), x.u0.norm()});
    joint_error = std::max(joint_error, (x.qm - ref.q((k + 1) * h)).cwiseAbs().maxCoeff());
    max_force = std::max(max_force, control.base_force().norm());
  }
  // The base force cancels the arm's reaction exactly: the base does not move (its
  // accelerations are zero up to round-off; measured 4e-17), while the force needed is far from
  // zero (peak 12 N). Bound 1e-12: any uncancelled term moves the base by 1e-3 or more.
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
  Plant plant{arm.model};
  State x;
  x.qm = Vq(0.2, 1.0, 1.2, 0.8);
  plant.update(x);
  const Eigen::Vector3d start = plant.kin.r[4] + plant.kin.R[4] * o.point;
  const Eigen::Vector3d target = start + Eigen::Vector3d(0.2, -0.15, 0.0);
  const Eigen::Matrix3d R_target = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) * (plant.kin.R[4] * o.orientation);
  const auto controller = [&](KinematicsData<double, kN>& kin, DynamicsData<double, kN>& dyn, const State&, double,
                              Vector6<double>& tau0, Vq& taum) {
    tau0.setZero();
    taum = control(arm.model, kin, dyn, R_target, target, Vector6<double>::Zero());
  };
  const double h = 0.005;
  for (int k = 0; k < 4000; ++k) x = plant.step(x, k * h, h, controller);  // 20 s
  plant.update(x);
  const Eigen::Vector3d p = plant.kin.r[4] + plant.kin.R[4] * o.point;
  const Eigen::AngleAxisd yaw_error(R_target * (plant.kin.R[4] * o.orientation).transpose());
  // A PD in task space on the free-floating arm (the base reacts): the error decays roughly
  // e-fold every 2 s from 0.25 m; measured after 20 s: 2e-5 m. Without joint damping the
  // null-space motion keeps ringing (2e-3 m after 20 s).
  EXPECT_LT((p - target).norm(), 2e-4);
  EXPECT_LT(yaw_error.angle(), 2e-4);
  std::printf("transpose Jacobian: position error %.2e m, yaw error %.2e rad\n", (p - target).norm(), yaw_error.angle());
}

}  // namespace
}  // namespace spart::test
