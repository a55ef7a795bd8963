// Velocity-level controllers in closed loop with the free-floating kinematics: the joint rates
// the controller commands are applied exactly, and the base moves as momentum conservation
// dictates, u0 = H0^-1 (M' - H0m um). Integrated by the library's RungeKutta4 (attitude as a unit quaternion).
#include "../support/random_models.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace spart::test {
namespace {

/// The kinematic free-floating plant: joint rates imposed by the controller, the base moving as
/// momentum conservation dictates; integrated by the library's RungeKutta4 (velocities are not
/// state here, so the accelerations stay zero).
template <int N>
struct FreeFloating {
  using Vq = VectorN<double, N>;
  using State = FloatingBaseState<double, N>;
  using Rate = FloatingBaseRate<double, N>;
  /// Controller: joint rates for the current kinematics at time t (it may use dyn).
  using Controller = std::function<Vq(const KinematicsData<double, N>&, DynamicsData<double, N>&, double)>;

  const Model<double, N>& model;
  Vector6<double> momentum = Vector6<double>::Zero();
  KinematicsData<double, N> kin{model};
  DynamicsData<double, N> dyn{model};
  FloatingBaseJacobian<double, N> map{model};
  RungeKutta4<double, N> rk4{};
  Vector6<double> last_u0 = Vector6<double>::Zero();  // base velocity of the last rate() call

  static State start(const Eigen::Quaterniond& q0, const Vq& qm) {
    State x;
    x.base_attitude = q0;
    x.joint_positions = qm;
    return x;
  }
  Rate rate(const State& x, double t, const Controller& c) {
    update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, Vector6<double>::Zero(),
                      Vq::Zero());
    Rate r;
    r.joint_rates = c(kin, dyn, t);
    map.update(model, kin, dyn, 0, kin.r[0]);
    r.base_velocity = map.base_velocity(momentum, r.joint_rates);
    last_u0 = r.base_velocity;
    return r;
  }
  State step(const State& x, double t, double h, const Controller& c) {
    State y = x;
    rk4.step(y, t, h, [&](const State& s, double ts, Rate& r) { r = rate(s, ts, c); });
    return y;
  }
};

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// The NPS arm's desired-reaction maneuver: base yaw rate and end-effector yaw, x, y imposed.
ReactionManeuverOptions<double> nps_drm_options(const DhModel<double, 4, 4>& arm) {
  ReactionManeuverOptions<double> o;
  o.body = 4;
  o.point = arm.end_effector.p;
  o.base_rows << 0, 0, 1, 0, 0, 0;
  o.task_rows << 0, 0, 1, 1, 1, 0;
  return o;
}

TEST(ZeroReactionManeuver, BaseAttitudeStaysFixedWhileTheEndEffectorMoves) {
  // 6-joint arm: base angular velocity (3 rows) and end-effector velocity (3 rows) imposed.
  std::mt19937 rng(11);
  const auto built = resize_model<6, 6>(random_tree({0, 1, 2, 3, 4, 5}, rng, JointMix::revolute));
  ASSERT_TRUE(built.ok());
  const Model<double, 6>& model = built.value;
  ReactionManeuverOptions<double> o;
  o.body = 6;
  o.point = Eigen::Vector3d(0.1, 0.0, 0.0);
  o.base_rows << 1, 1, 1, 0, 0, 0;
  o.task_rows << 0, 0, 0, 1, 1, 1;
  ReactionManeuver<double, 6> zrm(model, o);
  ASSERT_TRUE(zrm.valid());
  FreeFloating<6> plant{model};
  auto x = FreeFloating<6>::start(Eigen::Quaterniond(random_rotation(rng)), VectorN<double, 6>::Constant(0.4));
  const Eigen::Vector3d velocity(0.02, -0.01, 0.015);  // end-effector, m/s
  Vector6<double> task = Vector6<double>::Zero();
  task.tail<3>() = velocity;
  const auto controller = [&](const KinematicsData<double, 6>& kin, DynamicsData<double, 6>& dyn, double) {
    return VectorN<double, 6>(zrm(model, kin, dyn, Vector6<double>::Zero(), task, plant.momentum));
  };
  const Eigen::Matrix3d R_start = x.base_rotation();
  plant.rate(x, 0, controller);
  const Eigen::Vector3d p_start = plant.kin.r[6] + plant.kin.R[6] * o.point;
  const double h = 0.01, T = 2.0;
  double drift = 0;
  for (int k = 0; k < static_cast<int>(T / h); ++k) {
    x = plant.step(x, k * h, h, controller);
    drift = std::max(drift, rotation_vector(x.base_rotation() * R_start.transpose()).norm());
  }
  plant.rate(x, T, controller);
  const Eigen::Vector3d p_end = plant.kin.r[6] + plant.kin.R[6] * o.point;
  // The end effector went where it was sent (RK4 with smooth rates: ~1e-10 m), the joints moved
  // (so the test is not trivial), and the base did not turn. Measured: drift 4e-18 rad,
  // end-effector error 3e-13 m.
  EXPECT_LT((p_end - p_start - T * velocity).norm(), 1e-8);
  EXPECT_GT((x.joint_positions - VectorN<double, 6>::Constant(0.4)).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(drift, 1e-6);
  std::printf("ZRM: base attitude drift %.2e rad, end-effector error %.2e m\n", drift,
              (p_end - p_start - T * velocity).norm());
}

TEST(DesiredReactionManeuver, BaseTurnsAtTheCommandedRateWhileTheEndEffectorHolds) {
  // NPS arm (planar, 4 joints): base yaw rate imposed, end-effector x, y and yaw held.
  const auto arm = nps_arm();
  ReactionManeuverOptions<double> o = nps_drm_options(arm);
  ReactionManeuver<double, 4> drm(arm.model, o);
  ASSERT_TRUE(drm.valid());
  FreeFloating<4> plant{arm.model};
  // a start from which the 2 s maneuver stays clear of singular G (|det G| >= 2e-2 on the way)
  auto x = FreeFloating<4>::start(Eigen::Quaterniond::Identity(), Eigen::Vector4d(0.2, 1.0, 1.2, 0.8));
  Vector6<double> base = Vector6<double>::Zero();
  base(2) = 0.01;  // rad/s about the base z axis
  const auto controller = [&](const KinematicsData<double, 4>& kin, DynamicsData<double, 4>& dyn, double) {
    return Eigen::Vector4d(drm(arm.model, kin, dyn, base, Vector6<double>::Zero(), plant.momentum));
  };
  plant.rate(x, 0, controller);
  const Eigen::Vector3d p_start = plant.kin.r[4] + plant.kin.R[4] * o.point;
  const double h = 0.01;
  double worst_rate = 0;
  for (int k = 0; k < 200; ++k) {
    x = plant.step(x, k * h, h, controller);
    plant.rate(x, (k + 1) * h, controller);
    worst_rate = std::max(worst_rate, std::abs(plant.last_u0(2) - 0.01));
  }
  plant.rate(x, 2.0, controller);
  const Eigen::Vector3d p_end = plant.kin.r[4] + plant.kin.R[4] * o.point;
  const double yaw = rotation_vector(x.base_rotation()).z();
  // the base yaw rate is imposed exactly (round-off); over 2 s the base turned 0.02 rad (RK4
  // error ~1e-10) while the end effector stayed put. Measured: rate error 2e-17 rad/s, yaw exact
  // to 1e-10, end effector 2e-15 m.
  EXPECT_LT(worst_rate, 1e-12);
  EXPECT_NEAR(yaw, 0.02, 1e-8);
  std::printf("DRM: base rate error %.2e rad/s, yaw %.10f rad, end-effector motion %.2e m\n", worst_rate, yaw,
              (p_end - p_start).norm());
  EXPECT_LT((p_end - p_start).norm(), 1e-8);
}

TEST(DesiredReactionManeuver, BoundedAdjugateStaysFiniteThroughASingularity) {
  // NPS arm stretched out (q2 = q3 = q4 -> 0): the end effector cannot move along the arm, G is
  // singular. The plain inverse (unbounded k) grows like 1/eps; the bounded form does not.
  const auto arm = nps_arm();
  ReactionManeuverOptions<double> o = nps_drm_options(arm);
  o.max_gain = 5e3;  // above 1/|det G| ~ 4e3 in the working region (det G carries G's units)
  ReactionManeuverOptions<double> plain = o;
  plain.max_gain = std::numeric_limits<double>::infinity();
  ReactionManeuver<double, 4> bounded(arm.model, o), inverse(arm.model, plain);
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  Vector6<double> task = Vector6<double>::Zero();
  task(3) = 0.05;  // along the stretched arm
  double away_bounded = 0, away_inverse = 0, near_bounded = 0, near_inverse = 0;
  for (double eps : {0.5, 1e-2, 1e-4, 1e-6}) {
    update_kinematics(arm.model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(),
                      Eigen::Vector4d(0.0, eps, eps, eps), Vector6<double>::Zero(), Eigen::Vector4d::Zero());
    const double b = bounded(arm.model, kin, dyn, Vector6<double>::Zero(), task, Vector6<double>::Zero()).norm();
    const double i = inverse(arm.model, kin, dyn, Vector6<double>::Zero(), task, Vector6<double>::Zero()).norm();
    if (eps == 0.5) { away_bounded = b; away_inverse = i; }
    if (eps == 1e-6) { near_bounded = b; near_inverse = i; }
    std::printf("eps %.0e: |det G| %.2e  |um| bounded %.3e  inverse %.3e\n", eps, bounded.determinant_magnitude(), b, i);
  }
  EXPECT_NEAR(away_bounded, away_inverse, 1e-12 * away_inverse);  // k = 1/det below the bound
  EXPECT_GT(near_inverse, 1e3 * away_inverse);                    // the plain inverse blows up
  EXPECT_LT(near_bounded, 10 * away_bounded);                     // the bounded form does not
}

TEST(ResolvedMotionRate, ReachesATargetPoseFloatingAndFixedBase) {
  const auto arm = nps_arm();
  for (bool floating : {true, false}) {
    ResolvedMotionRateOptions<double, 4> o;
    o.body = 4;
    o.point = arm.end_effector.p;
    o.floating_base = floating;
    o.task_rows << 0, 0, 1, 1, 1, 0;  // planar: yaw, x, y
    o.damping = 1e-4;
    o.max_rate = Eigen::Vector4d::Constant(0.5);
    ResolvedMotionRate<double, 4> rmrc(arm.model, o);
    FreeFloating<4> plant{arm.model};
    auto x = FreeFloating<4>::start(Eigen::Quaterniond::Identity(), Eigen::Vector4d(0.3, 0.6, 0.5, -0.4));
    const Eigen::Vector3d target(1.6, 0.9, 0.0);
    const double target_yaw = 0.4, gain = 1.0;
    const auto controller = [&](const KinematicsData<double, 4>& kin, DynamicsData<double, 4>& dyn, double) {
      const Eigen::Vector3d p = kin.r[4] + kin.R[4] * o.point;
      const double yaw = rotation_vector(kin.R[4] * arm.end_effector.R).z();
      Vector6<double> t = Vector6<double>::Zero();
      t(2) = gain * (target_yaw - yaw);
      t.tail<3>() = gain * (target - p);
      return Eigen::Vector4d(rmrc(arm.model, kin, dyn, t, plant.momentum));
    };
    // fixed base: the base does not move (integrate the arm alone)
    if (!floating) plant.momentum.setConstant(std::numeric_limits<double>::quiet_NaN());
    const double h = 0.01;
    for (int k = 0; k < 1500; ++k) {
      if (floating) {
        x = plant.step(x, k * h, h, controller);
      } else {
        update_kinematics(arm.model, plant.kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), x.joint_positions,
                          Vector6<double>::Zero(), Eigen::Vector4d::Zero());
        x.joint_positions += h * controller(plant.kin, plant.dyn, 0);
      }
    }
    update_kinematics(arm.model, plant.kin, x.base_rotation(), x.base_position, x.joint_positions, Vector6<double>::Zero(),
                      Eigen::Vector4d::Zero());
    const Eigen::Vector3d p = plant.kin.r[4] + plant.kin.R[4] * o.point;
    const double yaw = rotation_vector(plant.kin.R[4] * arm.end_effector.R).z();
    // exponential convergence at rate `gain` for 15 s: e^-15 ~ 3e-7 of the initial error (~1 m)
    EXPECT_LT((p - target).norm(), 1e-5) << (floating ? "floating" : "fixed");
    EXPECT_NEAR(yaw, target_yaw, 1e-5) << (floating ? "floating" : "fixed");
    if (floating) {
      EXPECT_GT(x.base_position.norm(), 1e-3);  // the base moved in reaction
    }
  }
}

}  // namespace
}  // namespace spart::test
