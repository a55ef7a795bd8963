// The straight-path workspace (paper Fig. 6). Base held, a planar 2R arm has closed forms: a
// radial line stops where the arm stretches out (singularity) or where the elbow reaches its
// limit, at distances known from r(q2) = sqrt(l1^2 + l2^2 + 2 l1 l2 cos q2). Floating, the NPS
// arm's paths are checked against routes the algorithm does not use: straightness from the
// test's own forward kinematics, and zero momentum from velocities taken by central differences
// of the visited configurations.
#include "../support/random_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace spart::test::straight_path {  // named: the file shares a unity build with others
namespace {

constexpr double kL = 0.5;  // link length (Table 2)
constexpr double kPi = 3.14159265358979323846;

StraightPathOptions<double> planar(int body, const Eigen::Vector3d& point, bool floating) {
  StraightPathOptions<double> o;
  o.body = body;
  o.point = point;
  o.floating_base = floating;
  o.rows << 1, 1, 0;
  return o;
}

struct Fixed2R {
  DhModel<double, 2, 2> arm = planar_arm<double, 2>();
  KinematicsData<double, 2> kin{arm.model};
  DynamicsData<double, 2> dyn{arm.model};
  FloatingBaseState<double, 2> start;
  Eigen::Vector3d joint1{0.375, 0, 0};  // the base at the origin
  Fixed2R() { start.joint_positions << 0, kPi / 2; }
  double radius(const Eigen::Vector3d& p) const { return (p - joint1).norm(); }
};

TEST(StraightPath, Fixed2RRadiallyOutwardStopsAtTheStretchedOutSingularity) {
  Fixed2R a;
  StraightPath<double, 2> paths(a.arm.model, planar(2, a.arm.end_effector.p, false));
  FloatingBaseState<double, 2> end;
  const Eigen::Vector3d out(1, 1, 0);  // q = (0, 90 deg): the tip at joint1 + (0.5, 0.5)
  const auto r = paths.run(a.arm.model, a.kin, a.dyn, a.start, out, end);
  EXPECT_EQ(r.stop, PathStop::singularity) << to_string(r.stop);
  // Radially, |dq2/ds| = r / (l1 l2 |sin q2|) (from dr/dq2 = -l1 l2 sin q2 / r), so the rate
  // bound B = 100 rad/m stops the path at |sin q2| = r / (l1 l2 B) = 0.04, where
  // r = 1 - q2^2 / 8 = 1 - 2e-4 to first order: within 3e-4 of full stretch, not past it.
  const double q2 = end.joint_positions(1);  // started at +90 deg: still positive, not flipped through 0
  EXPECT_LT(q2, 0.05);
  EXPECT_GT(q2, 0.03);
  EXPECT_NEAR(a.radius(r.end), 2 * kL, 3e-4);
  EXPECT_NEAR(r.distance, a.radius(r.end) - std::sqrt(0.5), 1e-9);  // started at r = 0.5 sqrt 2
  EXPECT_LT(r.max_deviation, 1e-12);  // 3e-16 measured: across a radial line RK4 errs by round-off only
  EXPECT_NEAR(end.joint_positions(0), kPi / 4, 0.03);  // the stretched arm points along the line
}

TEST(StraightPath, Fixed2RRadiallyInwardStopsAtTheElbowLimit) {
  Fixed2R a;
  StraightPath<double, 2> paths(a.arm.model, planar(2, a.arm.end_effector.p, false));
  FloatingBaseState<double, 2> end;
  const auto r = paths.run(a.arm.model, a.kin, a.dyn, a.start, Eigen::Vector3d(-1, -1, 0), end);
  ASSERT_EQ(r.stop, PathStop::joint_limit) << to_string(r.stop);
  EXPECT_EQ(r.joint, 1);
  const double limit = 115 * kPi / 180;
  // the stop is bisected to 1e-3 m / 2^30 of path: q2 within 1e-11 rad of its limit
  EXPECT_NEAR(end.joint_positions(1), limit, 1e-9);
  EXPECT_LE(end.joint_positions(1), limit);
  const double r_limit = std::sqrt(2 * kL * kL * (1 + std::cos(limit)));
  EXPECT_NEAR(a.radius(r.end), r_limit, 1e-9);
  EXPECT_NEAR(r.distance, std::sqrt(0.5) - r_limit, 1e-9);
  EXPECT_LT(r.max_deviation, 1e-12) << r.max_deviation;  // 2e-16 measured, as outward
}

TEST(StraightPath, DistanceLimitZeroDirectionUnfollowedRowAndStartOutsideTheLimits) {
  Fixed2R a;
  auto o = planar(2, a.arm.end_effector.p, false);
  o.max_distance = 0.05;
  StraightPath<double, 2> paths(a.arm.model, o);
  FloatingBaseState<double, 2> end;
  auto r = paths.run(a.arm.model, a.kin, a.dyn, a.start, Eigen::Vector3d(0, 1, 0), end);
  EXPECT_EQ(r.stop, PathStop::distance);
  EXPECT_NEAR(r.distance, 0.05, 1e-9);
  EXPECT_EQ(r.steps, 50);
  EXPECT_NEAR((r.end - r.start - Eigen::Vector3d(0, 0.05, 0)).norm(), 0, 1e-9);
  r = paths.run(a.arm.model, a.kin, a.dyn, a.start, Eigen::Vector3d(0, 0, 1), end);  // z is not a row
  EXPECT_EQ(r.stop, PathStop::failed);
  EXPECT_EQ(r.distance, 0);
  EXPECT_EQ(end.joint_positions, a.start.joint_positions);
  auto outside = a.start;
  outside.joint_positions(1) = 2.1;  // beyond the elbow's 115 deg = 2.007 rad
  r = paths.run(a.arm.model, a.kin, a.dyn, outside, Eigen::Vector3d(0, 1, 0), end);
  EXPECT_EQ(r.stop, PathStop::joint_limit);
  EXPECT_EQ(r.joint, 1);
  EXPECT_EQ(r.distance, 0);
  auto still = o;
  still.step = 0;  // would never advance: refused
  StraightPath<double, 2> stuck(a.arm.model, still);
  EXPECT_EQ(stuck.run(a.arm.model, a.kin, a.dyn, a.start, Eigen::Vector3d(0, 1, 0), end).stop, PathStop::failed);
}

TEST(StraightPath, CoarseStepsWithoutFeedbackLeaveTheLineAndSaySo) {
  // 10 cm RK4 steps without feedback err by more than 1e-7 m off the line: the tolerance ends
  // the path, at a bisected step short enough to stay within it
  Fixed2R a;
  auto o = planar(2, a.arm.end_effector.p, false);
  o.step = 0.1;
  o.feedback = 0;
  o.path_tolerance = 1e-7;
  StraightPath<double, 2> paths(a.arm.model, o);
  FloatingBaseState<double, 2> end;
  const auto r = paths.run(a.arm.model, a.kin, a.dyn, a.start, Eigen::Vector3d(0, 1, 0), end);
  EXPECT_EQ(r.stop, PathStop::off_path) << to_string(r.stop);
  EXPECT_GT(r.distance, 0);
  EXPECT_LE(r.max_deviation, 1e-7);
}

/// Velocities of the visited configuration k by central differences of k - j and k + j (the
/// path length s plays the role of time; h is the step between visits): u0 = [omega0 (base
/// frame); r0'], um.
void central_rates(const std::vector<FloatingBaseState<double, 4>>& x, std::size_t k, std::size_t j, double h,
                   Vector6<double>& u0, Eigen::Vector4d& um) {
  const double w = 2 * h * static_cast<double>(j);
  const Eigen::Matrix3d R = x[k].base_rotation();
  const Eigen::Matrix3d dR = (x[k + j].base_rotation() - x[k - j].base_rotation()) / w;
  const Eigen::Matrix3d W = R.transpose() * dR;  // skew(omega0) to O(h^2)
  u0 << (W(2, 1) - W(1, 2)) / 2, (W(0, 2) - W(2, 0)) / 2, (W(1, 0) - W(0, 1)) / 2,
      (x[k + j].base_position - x[k - j].base_position) / w;
  um = (x[k + j].joint_positions - x[k - j].joint_positions) / w;
}

/// |linear momentum| + |angular momentum about the CoM| of configuration x with velocities u0, um.
double momentum(const DhModel<double, 4, 4>& arm, KinematicsData<double, 4>& kin, const FloatingBaseState<double, 4>& x,
                const Vector6<double>& u0, const Eigen::Vector4d& um) {
  update_kinematics(arm.model, kin, x.base_rotation(), x.base_position, x.joint_positions, u0, um);
  return linear_momentum(arm.model, kin).norm() + angular_momentum(arm.model, kin, center_of_mass(arm.model, kin)).norm();
}

TEST(StraightPath, FloatingNpsArmKeepsZeroMomentumAndAStraightLine) {
  const auto arm = nps_arm();
  KinematicsData<double, 4> kin(arm.model), check(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  FloatingBaseState<double, 4> start;
  start.joint_positions << 0.161, -0.694, -0.007, 1.578;  // the plant loop's start
  StraightPath<double, 4> paths(arm.model, planar(4, arm.end_effector.p, true));
  FloatingBaseState<double, 4> end;
  const double h = paths.options().step;
  int stops_seen[5] = {0, 0, 0, 0, 0};
  int checked = 0, above_error = 0;
  double worst_reference = 1e300, worst_deviation = 0, worst_early_deviation = 0;
  for (int k = 0; k < 4; ++k) {  // 3 end at a singularity, 1 at a joint limit
    const Eigen::Vector3d d(std::cos(kPi / 2 * k), std::sin(kPi / 2 * k), 0);
    std::vector<FloatingBaseState<double, 4>> visited;
    std::vector<std::pair<double, double>> deviations;  // (s, distance from the line)
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    const auto r = paths.run(arm.model, kin, dyn, start, d, end,
                             [&](double s, const FloatingBaseState<double, 4>& x, const Eigen::Vector3d& p, const auto&) {
                               if (s == 0) origin = p;
                               // straightness, from the test's own forward kinematics
                               forward_kinematics(arm.model, check, x.base_rotation(), x.base_position, x.joint_positions);
                               const Eigen::Vector3d e = point_on_body(check, 4, arm.end_effector.p) - origin;
                               deviations.push_back({s, (e - e.dot(d) * d).norm()});
                               visited.push_back(x);
                             });
    ++stops_seen[static_cast<int>(r.stop)];
    EXPECT_NE(r.stop, PathStop::failed);
    EXPECT_NE(r.stop, PathStop::distance);  // every line leaves the workspace within 10 m
    EXPECT_GT(r.distance, 0.01);
    for (const auto& [s, e] : deviations) {
      worst_deviation = std::max(worst_deviation, e);
      if (s < 0.9 * r.distance) worst_early_deviation = std::max(worst_early_deviation, e);
    }
    // Zero momentum at every visited configuration, from velocities the algorithm did not
    // give: central differences over +-h and +-2h. Their truncation errors are e and 4e
    // (O(h^2)), so the momentum of the +-h velocities, truly zero, is e, a third of the
    // momentum of their difference; near the singular end the derivatives blow up and so does
    // e, but the ratio holds. Asserted: |P(h)| <= |P(h) - P(2h)| (3x margin) + round-off.
    for (std::size_t i = 2; i + 2 < visited.size(); ++i) {
      Vector6<double> u0_h, u0_2h;
      Eigen::Vector4d um_h, um_2h;
      central_rates(visited, i, 1, h, u0_h, um_h);
      central_rates(visited, i, 2, h, u0_2h, um_2h);
      const double p_h = momentum(arm, check, visited[i], u0_h, um_h);
      const double p_diff = momentum(arm, check, visited[i], u0_h - u0_2h, um_h - um_2h);
      ++checked;
      if (p_h > p_diff + 1e-9) ++above_error;
      // the same joint rates with the base held carry momentum of order m v ~ 1-10 kg m/m:
      // the check is not trivially zero
      worst_reference = std::min(worst_reference, momentum(arm, check, visited[i], Vector6<double>::Zero(), um_h));
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(above_error, 0) << "of " << checked;
  EXPECT_GT(worst_reference, 0.1);
  // Off the line: never more than the path tolerance (1e-4 m; a step that would be is
  // bisected), and on the first 90 % of each path, where the joint rates are moderate, the
  // feedback holds RK4's error to 1e-9 m (measured 1e-9; asserted 1e-8). Near a singular end
  // the rates approach 100 rad/m and the error grows to 1e-6 m.
  EXPECT_LE(worst_deviation, paths.options().path_tolerance);
  EXPECT_LT(worst_early_deviation, 1e-8);
  EXPECT_EQ(stops_seen[static_cast<int>(PathStop::singularity)], 3);
  EXPECT_EQ(stops_seen[static_cast<int>(PathStop::joint_limit)], 1);
}

TEST(StraightPath, FloatingBaseRecoilsAndTheLineEndsElsewhere) {
  // The base recoils: for the same start and line the floating path ends elsewhere than the
  // fixed-base one (the workspace depends on the base's freedom, paper Sec. 4.2).
  const auto arm = nps_arm();
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  FloatingBaseState<double, 4> start, end;
  start.joint_positions << 0.161, -0.694, -0.007, 1.578;
  StraightPath<double, 4> floating(arm.model, planar(4, arm.end_effector.p, true));
  StraightPath<double, 4> fixed(arm.model, planar(4, arm.end_effector.p, false));
  const Eigen::Vector3d d(1, 0, 0);
  const auto rf = floating.run(arm.model, kin, dyn, start, d, end);
  const Eigen::Vector3d base_moved = end.base_position;
  const auto rh = fixed.run(arm.model, kin, dyn, start, d, end);
  EXPECT_EQ(end.base_position, Eigen::Vector3d::Zero());
  EXPECT_GT(base_moved.norm(), 1e-3);
  EXPECT_GT(std::abs(rf.distance - rh.distance), 1e-3);
}

}  // namespace
}  // namespace spart::test::straight_path
