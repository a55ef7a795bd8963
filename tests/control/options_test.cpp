// The controllers' options are checked when a controller is built: runtime-sized options set as
// the docs show work (kuka_iiwa loaded through spart::io, held in the RK4 plant by computed
// torque), and options of the wrong size or meaning are refused with a message naming the
// option, after which every call gives no command (false, NaN) instead of a silent zero.
#include "../support/reference.hpp"
#include "spart/spart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace spart::test::controller_options {  // named: the file shares a unity build with others
namespace {

using ModelX = Model<double, Dynamic, Dynamic>;

/// kuka_iiwa (7 joints) as a user loads it at run time: SPART's struct of its URDF, read by
/// spart::io (the URDF reader is not in every build; the struct reader is).
ModelX kuka() { return load_reference("kuka_iiwa").robot.model; }

bool all_nan(const Eigen::VectorXd& v) { return v.size() > 0 && v.array().isNaN().all(); }

::testing::AssertionResult names(const char* error, const std::string& option) {
  if (error == nullptr) return ::testing::AssertionFailure() << "accepted, expected a refusal naming " << option;
  if (std::string(error).find(option) == std::string::npos)
    return ::testing::AssertionFailure() << "'" << error << "' does not name " << option;
  return ::testing::AssertionSuccess();
}

TEST(ControllerOptions, RuntimeSizedComputedTorqueHoldsALoadedArm) {
  // The program a user writes from docs/control.md: load a model, hold a pose with computed
  // torque on a free-floating base, 1 s of the RK4 plant at 1 kHz from a 0.05 rad error.
  const ModelX model = kuka();
  const int n = model.num_coordinates();
  ComputedTorqueOptions<double, Dynamic> options(model, 400.0, 40.0);
  ComputedTorque<double, Dynamic, Dynamic> control(model, options);
  ASSERT_EQ(control.error(), nullptr);
  FloatingBasePlant<double, Dynamic, Dynamic> plant(model);
  FloatingBasePlant<double, Dynamic, Dynamic>::State x(n);
  FloatingBasePlant<double, Dynamic, Dynamic>::Forces forces(model);
  const Eigen::VectorXd hold = Eigen::VectorXd::LinSpaced(n, 0.1, 0.7);
  x.joint_positions = hold + Eigen::VectorXd::Constant(n, 0.05);
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Matrix6N<double, Dynamic> no_wrenches = Matrix6N<double, Dynamic>::Zero(6, model.num_links());
  bool ok = true;
  for (int k = 0; k < 1000; ++k) {
    update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity, x.joint_rates);
    ok = control(model, kin, dyn, x.joint_positions, hold, zero, zero, Vector6<double>::Zero(), no_wrenches) && ok;
    forces.joints = control.torques();
    ok = plant.step(model, x, 1e-3, forces) && ok;
  }
  EXPECT_TRUE(ok);
  // e'' + 40 e' + 400 e = 0 (a double pole at -20 /s) from 0.05 rad: 0.05 (1 + 20 t) e^(-20 t)
  // is 4.3e-9 rad at t = 1 s (measured 3.2e-9 with the torques held over each 1 ms step): 1e-8
  // leaves a factor 3 over the measured value. Gains left at zero, the silent zero this test
  // guards against, leave the 5e-2; a stiffness a tenth low (poles -13.7 and -26.3 /s) 1.2e-7.
  EXPECT_LT((x.joint_positions - hold).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ControllerOptions, ComputedTorqueRefusesOptionsOfTheWrongSize) {
  const ModelX model = kuka();
  ComputedTorqueOptions<double, Dynamic> unsized;  // empty vectors: setConstant keeps them empty
  unsized.stiffness.setConstant(400.0);
  unsized.damping.setConstant(40.0);
  EXPECT_TRUE(names((ComputedTorque<double, Dynamic, Dynamic>::check(model, unsized)), "ComputedTorqueOptions::stiffness"));
  ComputedTorque<double, Dynamic, Dynamic> control(model, unsized);
  EXPECT_TRUE(names(control.error(), "ComputedTorqueOptions::stiffness"));
  EXPECT_TRUE(names(control.error(), "ComputedTorqueOptions(model"));  // says how to size them
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  const int n = model.num_coordinates();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  update_kinematics(model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q, Vector6<double>::Zero(), q);
  const Matrix6N<double, Dynamic> no_wrenches = Matrix6N<double, Dynamic>::Zero(6, model.num_links());
  EXPECT_FALSE(control(model, kin, dyn, q, q, q, q, Vector6<double>::Zero(), no_wrenches));
  EXPECT_TRUE(all_nan(control.torques()));
  EXPECT_TRUE(control.base_acceleration().array().isNaN().all());
  EXPECT_FALSE(control.base_reaction(model, kin, dyn, Vector6<double>::Zero(), q, q, q, q, Vector6<double>::Zero(),
                                     no_wrenches));
  EXPECT_TRUE(control.base_force().array().isNaN().all());

  ComputedTorqueOptions<double, Dynamic> damping_short(model, 400.0, 40.0);
  damping_short.damping.resize(n - 1);
  EXPECT_TRUE(names((ComputedTorque<double, Dynamic, Dynamic>(model, damping_short).error()), "ComputedTorqueOptions::damping"));
}

TEST(ControllerOptions, GainsMustBeFiniteAndNonNegative) {
  const auto arm = nps_arm();
  ComputedTorqueOptions<double, 4> o(arm.model, 400.0, 40.0);
  EXPECT_EQ((ComputedTorque<double, 4>(arm.model, o).error()), nullptr);
  o.stiffness(2) = -1.0;
  EXPECT_TRUE(names((ComputedTorque<double, 4>(arm.model, o).error()), "ComputedTorqueOptions::stiffness"));
  o = ComputedTorqueOptions<double, 4>(arm.model, 400.0, 40.0);
  o.damping(0) = std::nan("");
  EXPECT_TRUE(names((ComputedTorque<double, 4>(arm.model, o).error()), "ComputedTorqueOptions::damping"));

  TransposeJacobianOptions<double> tj;
  tj.body = 4;
  tj.stiffness << 0, 0, 20, 40, 40, 0;
  EXPECT_EQ((TransposeJacobian<double, 4>(arm.model, tj).error()), nullptr);
  tj.stiffness(3) = -40;
  EXPECT_TRUE(names((TransposeJacobian<double, 4>(arm.model, tj).error()), "TransposeJacobianOptions::stiffness"));
  tj.stiffness(3) = 40;
  tj.joint_damping = -1;
  EXPECT_TRUE(names((TransposeJacobian<double, 4>(arm.model, tj).error()), "TransposeJacobianOptions::joint_damping"));
  tj.joint_damping = 1;
  tj.orientation = 2.0 * Eigen::Matrix3d::Identity();  // a frame is a rotation
  EXPECT_TRUE(names((TransposeJacobian<double, 4>(arm.model, tj).error()), "TransposeJacobianOptions::orientation"));
}

TEST(ControllerOptions, ResolvedMotionRateRefusesRateLimitsOfTheWrongSize) {
  const ModelX model = kuka();
  const int n = model.num_coordinates();
  ResolvedMotionRateOptions<double, Dynamic> unsized;
  unsized.body = model.num_links();
  unsized.max_rate.setConstant(0.5);  // empty: stays empty
  ResolvedMotionRate<double, Dynamic, Dynamic> refused(model, unsized);
  EXPECT_TRUE(names(refused.error(), "ResolvedMotionRateOptions::max_rate"));
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.1, 0.7);
  update_kinematics(model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q, Vector6<double>::Zero(),
                    Eigen::VectorXd::Zero(n));
  Vector6<double> twist;
  twist << 0, 0, 0, 0.5, 0.2, -0.3;
  EXPECT_TRUE(all_nan(refused(model, kin, dyn, twist, Vector6<double>::Zero())));
  EXPECT_FALSE(refused.ok());

  // Built from the model, as docs/control.md shows: the limit holds.
  ResolvedMotionRateOptions<double, Dynamic> rmrc_options(model, 0.5);  // max_rate for every joint
  rmrc_options.max_rate(0) = 0.2;                                        // and one of them
  EXPECT_EQ((ResolvedMotionRate<double, Dynamic, Dynamic>(model, rmrc_options).error()), nullptr);
  ResolvedMotionRateOptions<double, Dynamic> sized(model, 0.5);
  sized.body = model.num_links();
  ResolvedMotionRate<double, Dynamic, Dynamic> rmrc(model, sized);
  ASSERT_EQ(rmrc.error(), nullptr);
  const Eigen::VectorXd rates = rmrc(model, kin, dyn, 100.0 * twist, Vector6<double>::Zero());
  EXPECT_TRUE(rmrc.ok());
  EXPECT_NEAR(rates.cwiseAbs().maxCoeff(), 0.5, 1e-12);  // scaled onto the limit

  sized.max_rate(1) = 0.0;
  EXPECT_TRUE(names((ResolvedMotionRate<double, Dynamic, Dynamic>(model, sized).error()), "ResolvedMotionRateOptions::max_rate"));
  sized = ResolvedMotionRateOptions<double, Dynamic>(model);
  sized.task_rows(0) = 0.5;
  EXPECT_TRUE(names((ResolvedMotionRate<double, Dynamic, Dynamic>(model, sized).error()), "ResolvedMotionRateOptions::task_rows"));
  sized.task_rows(0) = 1;
  sized.damping = -1e-3;
  EXPECT_TRUE(names((ResolvedMotionRate<double, Dynamic, Dynamic>(model, sized).error()), "ResolvedMotionRateOptions::damping"));
}

TEST(ControllerOptions, EveryControllerRunsOnARuntimeSizedModel) {
  // Options set as docs/control.md shows, on a loaded arm (7 joints): every command finite.
  const ModelX model = kuka();
  const int n = model.num_coordinates(), tip = model.num_links();
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.1, 0.7), qdot = Eigen::VectorXd::Constant(n, 0.05);
  update_kinematics(model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), q, Vector6<double>::Zero(), qdot);
  Vector6<double> twist;
  twist << 0, 0, 0.01, 0.02, 0.01, -0.01;
  const Vector6<double> zero6 = Vector6<double>::Zero();

  ResolvedMotionRateOptions<double, Dynamic> rmrc_options(model, 0.5);
  rmrc_options.body = tip;
  ResolvedMotionRate<double, Dynamic, Dynamic> rmrc(model, rmrc_options);
  ASSERT_EQ(rmrc.error(), nullptr);
  EXPECT_TRUE(rmrc(model, kin, dyn, twist, zero6).allFinite());

  ReactionManeuverOptions<double> rm_options;  // 7 imposed rows for 7 joints
  rm_options.body = tip;
  rm_options.base_rows << 1, 0, 0, 0, 0, 0;
  rm_options.task_rows << 1, 1, 1, 1, 1, 1;
  ReactionManeuver<double, Dynamic, Dynamic> drm(model, rm_options);
  ASSERT_EQ(drm.error(), nullptr);
  EXPECT_TRUE(drm(model, kin, dyn, zero6, twist, zero6).allFinite());

  TransposeJacobianOptions<double> tj_options;
  tj_options.body = tip;
  tj_options.stiffness.setConstant(20.0);
  tj_options.damping.setConstant(5.0);
  tj_options.joint_damping = 1.0;
  TransposeJacobian<double, Dynamic, Dynamic> tj(model, tj_options);
  ASSERT_EQ(tj.error(), nullptr);
  const Eigen::Vector3d tip_position = kin.r[static_cast<std::size_t>(tip)] + Eigen::Vector3d(0.01, 0, 0);
  const Eigen::VectorXd torques = tj(model, kin, dyn, kin.R[static_cast<std::size_t>(tip)], tip_position, zero6);
  EXPECT_TRUE(torques.allFinite());
  EXPECT_GT(torques.norm(), 0.0);
}

TEST(ControllerOptions, TheControlledBodyMustBeInTheModel) {
  const auto arm = nps_arm();
  for (const int body : {-1, 5, 100}) {
    ResolvedMotionRateOptions<double, 4> rmrc;
    rmrc.body = body;
    EXPECT_TRUE(names((ResolvedMotionRate<double, 4>(arm.model, rmrc).error()), "ResolvedMotionRateOptions::body"));
    TransposeJacobianOptions<double> tj;
    tj.body = body;
    EXPECT_TRUE(names((TransposeJacobian<double, 4>(arm.model, tj).error()), "TransposeJacobianOptions::body"));
    ReactionManeuverOptions<double> rm;
    rm.body = body;
    rm.task_rows << 0, 0, 1, 1, 1, 0;
    rm.base_rows << 0, 0, 1, 0, 0, 0;
    EXPECT_TRUE(names((ReactionManeuver<double, 4>(arm.model, rm).error()), "ReactionManeuverOptions::body"));
  }
}

TEST(ControllerOptions, ReactionManeuverRefusesRowsThatDoNotSelect) {
  const auto arm = nps_arm();
  ReactionManeuverOptions<double> o;
  o.body = 4;
  o.point = arm.end_effector.p;
  o.task_rows << 0, 0, 1, 1, 1, 0;
  o.base_rows << 0, 0, 1, 0, 0, 0;
  ReactionManeuver<double, 4> accepted(arm.model, o);
  EXPECT_EQ(accepted.error(), nullptr);
  EXPECT_TRUE(accepted.valid());
  o.base_rows(2) = 0;  // three rows for four joints
  ReactionManeuver<double, 4> too_few(arm.model, o);
  EXPECT_TRUE(names(too_few.error(), "imposed rows"));
  EXPECT_FALSE(too_few.valid());
  KinematicsData<double, 4> kin(arm.model);
  DynamicsData<double, 4> dyn(arm.model);
  update_kinematics(arm.model, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector4d(0.3, 0.4, 0.5, 0.6),
                    Vector6<double>::Zero(), Eigen::Vector4d::Zero());
  EXPECT_TRUE(too_few(arm.model, kin, dyn, Vector6<double>::Zero(), Vector6<double>::Zero(), Vector6<double>::Zero())
                  .array()
                  .isNaN()
                  .all());
  o.base_rows << 0, 0, 2, 0, 0, 0;  // four in the sum, but not a selection
  o.task_rows << 0, 0, 0, 1, 1, 0;
  EXPECT_TRUE(names((ReactionManeuver<double, 4>(arm.model, o).error()), "ReactionManeuverOptions::base_rows"));
}

}  // namespace
}  // namespace spart::test::controller_options
