// The LQR example (examples/lqr): the design is the plant's linearization and a solution of the
// Riccati equation, and the default push is recovered from by both controllers within the
// bounds docs/control.md states.
#include "recovery.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace spart::lqr_recovery {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

TEST(LqrRecovery, DesignSolvesTheRiccatiEquationAndStabilizes) {
  const Design d = design(Options{});
  ASSERT_TRUE(d.ok) << d.error;
  std::printf("iterations %d, spectral radius %.6f, out-of-plane coupling %.1e\n", d.iterations, d.spectral_radius,
              d.out_of_plane_coupling);
  // The planar blocks are the whole story: nothing couples them with z, roll and pitch (by the
  // arm's symmetry; measured exactly 0).
  EXPECT_LT(d.out_of_plane_coupling, 1e-14);
  // P is a fixed point of the Riccati recursion (to the iteration's stopping test, 1e-14 of |P|,
  // with cond(R + B^T P B) ~ 1e2: 1e-10 leaves room), and K is its gain.
  const auto S = (d.R + d.B.transpose() * d.P * d.B).eval();
  const StateMatrix residual =
      d.Q + d.A.transpose() * d.P * d.A - d.A.transpose() * d.P * d.B * S.llt().solve(d.B.transpose() * d.P * d.A) - d.P;
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-10 * d.P.cwiseAbs().maxCoeff());
  EXPECT_LT((S * d.K - d.B.transpose() * d.P * d.A).cwiseAbs().maxCoeff(), 1e-10 * d.P.cwiseAbs().maxCoeff());
  EXPECT_LT((d.P - d.P.transpose()).cwiseAbs().maxCoeff(), 1e-12 * d.P.cwiseAbs().maxCoeff());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<StateMatrix>(d.P).eigenvalues().minCoeff(), 0);  // positive definite
  // Stable, and not trivially so: the slowest mode decays in about a second (measured 0.9896
  // per 10 ms, time constant 0.96 s).
  EXPECT_LT(d.spectral_radius, 0.995);
  EXPECT_GT(d.spectral_radius, 0.95);
}

TEST(LqrRecovery, DesignPredictsTheControlPeriodOfThePlant) {
  // A and B against the plant itself: ten RK4 steps from the hold configuration perturbed by
  // eps x and driven by eps tau. The linear prediction's error is second order, so it falls
  // fourfold when eps halves, and it is far below the step's own size.
  const Options o;
  const Design d = design(o);
  ASSERT_TRUE(d.ok) << d.error;
  PlanarState dx;
  dx << 0.3, 0.2, -0.1, 0.5, -0.4, 0.2, 0.1, 0.2, -0.3, 0.1, 0.4, -0.2, 0.3, -0.5;
  PlanarInput tau;
  tau << 0.5, -0.3, 0.4, 1.0, -2.0, 0.5, 1.5;
  const auto arm = nps_arm();
  const auto prediction_error = [&](double eps) {
    FloatingBaseState<double, 4> x;
    x.base_attitude = Eigen::Quaterniond(Eigen::AngleAxisd(eps * dx(0), Eigen::Vector3d::UnitZ()));
    x.base_position << eps * dx.segment<2>(1), 0;
    x.joint_positions = o.hold_joints + eps * dx.segment<4>(3);
    x.base_velocity << 0, 0, eps * dx.segment<3>(7), 0;
    x.joint_rates = eps * dx.tail<4>();
    FloatingBasePlant<double, 4> plant(arm.model);
    GeneralizedForces<double, 4, 4> forces;
    forces.frames.base_force = ForceFrame::body;  // the thrusters, as the example's plant
    forces.base << 0, 0, eps * tau.head<3>(), 0;
    forces.joints = eps * tau.tail<4>();
    for (int k = 0; k < 10; ++k) EXPECT_TRUE(plant.step(arm.model, x, 1e-3, forces));
    const PlanarState actual = planar_error(x, o.hold_joints), predicted = eps * (d.A * dx + d.B * tau);
    return std::pair((actual - predicted).norm(), actual.norm());
  };
  const auto [e1, size1] = prediction_error(1e-3);
  const auto [e2, size2] = prediction_error(5e-4);
  std::printf("prediction error %.2e of %.2e, halved eps: %.2e (ratio %.2f)\n", e1, size1, e2, e1 / e2);
  EXPECT_LT(e1, 1e-3 * size1);
  EXPECT_GT(e1 / e2, 3.5);  // second order: 4
  EXPECT_LT(e1 / e2, 4.5);
}

TEST(LqrRecovery, DesignPredictsTheInputsEffect) {
  // B alone, one input at a time: from the hold at rest, held forces move the state by B tau plus
  // terms of second order in tau (the velocities' quadratic terms and the inertia's change with
  // the configuration moved), far below the first-order step at tau = 1e-3 (measured 1.2e-7 of it).
  const Options o;
  const Design d = design(o);
  ASSERT_TRUE(d.ok) << d.error;
  const auto arm = nps_arm();
  double worst = 0;
  for (int input = 0; input < kInputs; ++input) {
    const double eps = 1e-3;
    FloatingBaseState<double, 4> x;
    x.joint_positions = o.hold_joints;
    FloatingBasePlant<double, 4> plant(arm.model);
    GeneralizedForces<double, 4, 4> forces;
    forces.frames.base_force = ForceFrame::body;
    PlanarInput tau = PlanarInput::Zero();
    tau(input) = eps;
    forces.base << 0, 0, tau.head<3>(), 0;
    forces.joints = tau.tail<4>();
    for (int k = 0; k < 10; ++k) EXPECT_TRUE(plant.step(arm.model, x, 1e-3, forces));
    const PlanarState actual = planar_error(x, o.hold_joints), predicted = d.B * tau;
    EXPECT_LT((actual - predicted).norm(), 1e-6 * predicted.norm()) << "input " << input;
    worst = std::max(worst, (actual - predicted).norm() / predicted.norm());
  }
  std::printf("worst relative error of B tau: %.2e\n", worst);
}

void print(const char* label, const Summary& s) {
  std::printf("%s: settling %.2f s, peaks base %.3f mm yaw %.4f deg ee %.3f mm joint %.4f deg, force %.3f N, "
              "wheel %.3f N m, joints %.3f N m, saturated %.1f %%, impulse %.3f N s, final %.2f\n",
              label, s.settling_time, s.peak_base_error * 1e3, s.peak_yaw_error / kRadPerDeg,
              s.peak_end_effector_error * 1e3, s.peak_joint_error / kRadPerDeg, s.peak_force, s.peak_wheel,
              s.peak_joint_torque, s.saturated * 100, s.thruster_impulse, s.final_error);
}

TEST(LqrRecovery, BothControllersRecoverFromTheDefaultPush) {
  const Options o;
  long rows = 0;
  const Summary lqr = run(o, Method::lqr, [&](const Sample&) { ++rows; });
  const Summary ct = run(o, Method::computed_torque);
  print("lqr", lqr);
  print("computed torque", ct);
  ASSERT_TRUE(lqr.ok) << lqr.error;
  ASSERT_TRUE(ct.ok) << ct.error;
  EXPECT_EQ(lqr.plant_steps, 5000);
  EXPECT_EQ(lqr.control_steps, 500);
  EXPECT_EQ(rows, 501);  // every control step and the end
  // Bounds (docs/control.md): both back within 1 mm and 1 mrad, the LQR in 2.5 s (measured
  // 1.84), computed torque in 2 s (1.41); the end-effector pushed 2.8 and 2.2 mm off at most.
  EXPECT_LT(lqr.settling_time, 2.5);
  EXPECT_LT(ct.settling_time, 2.0);
  EXPECT_LT(lqr.final_error, 1.0);
  EXPECT_LT(ct.final_error, 1.0);
  EXPECT_LT(lqr.peak_end_effector_error, 4e-3);
  EXPECT_LT(ct.peak_end_effector_error, 4e-3);
  EXPECT_GT(lqr.peak_end_effector_error, 1e-3);  // the push does something
  // The trade: the LQR (R at the actuators' limits) stays inside them with a fifth of the
  // thruster force (measured 0.27 N); computed torque cancels the arm's reaction at once and
  // saturates thrusters, wheel and joints just after the push (measured 3.4 % of the steps).
  EXPECT_EQ(lqr.saturated, 0.0);
  EXPECT_LT(lqr.peak_force, 0.5);
  EXPECT_GT(ct.saturated, 0.0);
  EXPECT_NEAR(ct.peak_force, std::sqrt(2.0) * o.max_force, 1e-12);  // both axes clipped
  // The thrusters must take out the push's linear momentum, 0.2 N s: no less impulse than that.
  EXPECT_GT(lqr.thruster_impulse, 0.2);
  EXPECT_GT(ct.thruster_impulse, 0.2);
  EXPECT_LT(lqr.thruster_impulse, 0.5);
  EXPECT_LT(ct.thruster_impulse, 0.5);
  EXPECT_LT(lqr.out_of_plane, 1e-12);  // planar: nothing pushes it out
  EXPECT_LT(ct.out_of_plane, 1e-12);
}

TEST(LqrRecovery, WithoutAPushNothingMoves) {
  // The hold configuration at rest is an equilibrium of the free plant and of both controllers.
  Options o;
  o.impulse.setZero();
  for (Method m : {Method::lqr, Method::computed_torque}) {
    const Summary s = run(o, m);
    ASSERT_TRUE(s.ok) << s.error;
    EXPECT_EQ(s.settling_time, 0.0) << name(m);
    EXPECT_LT(s.peak_end_effector_error, 1e-15) << name(m);
    EXPECT_LT(s.peak_force + s.peak_wheel + s.peak_joint_torque, 1e-12) << name(m);
  }
}

TEST(LqrRecovery, RejectsUnusableOptions) {
  Options o;
  o.control_rate = 300;  // 1000 / 300 is not whole
  EXPECT_NE(check(o).find("multiple"), std::string::npos);
  EXPECT_FALSE(run(o, Method::lqr).ok);
  EXPECT_FALSE(design(o).ok);
  o = Options{};
  o.hold_joints(0) = 2.0;  // beyond +-90 deg
  const Summary s = run(o, Method::computed_torque);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("joint 1"), std::string::npos) << s.error;
  o = Options{};
  o.pulse_time = 1e-4;  // shorter than a plant step
  EXPECT_NE(check(o).find("pulse"), std::string::npos);
  o = Options{};
  o.disturbance_time = 5.0;  // ends after the run
  EXPECT_NE(check(o).find("before the run"), std::string::npos);
  o = Options{};
  o.r_joint = 0;
  EXPECT_NE(check(o).find("weights"), std::string::npos);
  o = Options{};
  o.max_force = std::nan("");
  EXPECT_NE(check(o).find("actuator limits"), std::string::npos);
}

}  // namespace
}  // namespace spart::lqr_recovery
