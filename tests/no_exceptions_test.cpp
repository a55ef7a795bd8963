// Built with -fno-exceptions -fno-rtti: the whole core compiles and runs without them.
// Checks the NPS arm against closed forms and the dynamics against themselves (forward
// after inverse) and exits non-zero on any mismatch.
#include <spart/spart.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const auto arm = spart::nps_arm();
  if (!spart::validate(arm.model).ok() || !spart::validate(arm.model, spart::ValidationOptions{true}).ok()) return 1;
  spart::KinematicsData<double, 4> d(arm.model);
  const double q1 = 0.3, q2 = -0.4, q3 = 0.2, q4 = 0.1;
  spart::forward_kinematics(arm.model, d, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector4d(q1, q2, q3, q4));
  // Planar closed form of the tip: x = 0.375 + 0.5 (c1 + c12 + c123 + c1234).
  const double x = 0.375 + 0.5 * (std::cos(q1) + std::cos(q1 + q2) + std::cos(q1 + q2 + q3) + std::cos(q1 + q2 + q3 + q4));
  const double y = 0.5 * (std::sin(q1) + std::sin(q1 + q2) + std::sin(q1 + q2 + q3) + std::sin(q1 + q2 + q3 + q4));
  const Eigen::Vector3d tip = spart::point_on_body(d, 4, arm.end_effector.p);
  std::printf("tip (%.12f, %.12f), closed form (%.12f, %.12f)\n", tip.x(), tip.y(), x, y);
  if (std::abs(tip.x() - x) > 1e-12 || std::abs(tip.y() - y) > 1e-12) return 2;
  // The float model, as on a Cortex-M4F.
  const auto arm_f = spart::nps_arm<float>();
  spart::KinematicsData<float, 4> df(arm_f.model);
  spart::forward_kinematics(arm_f.model, df, Eigen::Matrix3f::Identity(), Eigen::Vector3f::Zero(), Eigen::Vector4f(0.3f, -0.4f, 0.2f, 0.1f));
  const Eigen::Vector3f tip_f = spart::point_on_body(df, 4, arm_f.end_effector.p);
  if (std::abs(static_cast<double>(tip_f.x()) - x) > 1e-5) return 3;
  // Dynamics: forward dynamics of the inverse dynamics' forces gives the accelerations back.
  spart::DynamicsData<double, 4> dyn(arm.model);
  const Eigen::Vector4d um(0.1, -0.2, 0.3, 0.05), umdot(0.4, 0.1, -0.3, 0.2);
  spart::Vector6<double> u0, u0dot, tau0, u0dot_fd;
  u0 << 0.01, 0.02, 0.03, 0.1, -0.1, 0.05;
  u0dot << 0.1, 0.0, -0.1, 0.02, 0.01, 0.0;
  Eigen::Vector4d taum = Eigen::Vector4d::Zero(), umdot_fd = Eigen::Vector4d::Zero();
  const Eigen::Matrix<double, 6, 4> no_wrench = Eigen::Matrix<double, 6, 4>::Zero();
  spart::velocities(arm.model, d, u0, um);
  spart::link_inertias(arm.model, d);
  spart::inverse_dynamics(arm.model, d, dyn, u0dot, umdot, spart::Vector6<double>::Zero(), no_wrench, tau0, taum);
  if (!spart::forward_dynamics(arm.model, d, dyn, tau0, taum, spart::Vector6<double>::Zero(), no_wrench, u0dot_fd,
                               umdot_fd))
    return 4;
  std::printf("forward(inverse): |du0dot| %.2e |dumdot| %.2e\n", (u0dot_fd - u0dot).norm(), (umdot_fd - umdot).norm());
  if ((u0dot_fd - u0dot).norm() > 1e-12 || (umdot_fd - umdot).norm() > 1e-12) return 5;
  // Every other dynamics call compiles and runs here too (templates only compile when used).
  Eigen::Matrix<double, 10, 10> H, C;
  spart::generalized_inertia(arm.model, d, dyn, H);
  spart::convective_inertia(arm.model, d, dyn, C);
  spart::DenseDynamicsData<double, 4> dense(arm.model);
  Eigen::Vector4d umdot_chol, taum_fid;
  spart::Vector6<double> u0dot_chol, u0dot_fid;
  if (!spart::forward_dynamics_cholesky(arm.model, d, dyn, dense, tau0,
                                        taum, spart::Vector6<double>::Zero(), no_wrench, u0dot_chol, umdot_chol))
    return 6;
  if ((umdot_chol - umdot).norm() > 1e-12) return 7;
  if (!spart::floating_inverse_dynamics(arm.model, d, dyn, umdot, spart::Vector6<double>::Zero(), no_wrench,
                                        u0dot_fid, taum_fid))
    return 8;
  // H^-1 (no H formed) against the H above: round-off only (cond(H) of this arm is small)
  spart::InverseInertiaData<double, 4> inverse_work(arm.model);
  Eigen::Matrix<double, 10, 10> Hinv;
  if (!spart::inverse_generalized_inertia(arm.model, d, dyn, inverse_work, Hinv) ||
      (Hinv * H - Eigen::Matrix<double, 10, 10>::Identity()).cwiseAbs().maxCoeff() > 1e-10)
    return 19;
  // the derivatives: dtau/dudot is H, and dudot/dtau its inverse
  spart::DerivativesData<double, 4> derivatives_work(arm.model);
  Eigen::Matrix<double, 10, 10> dq, du, dudot_dtau;
  spart::inverse_dynamics_derivatives(arm.model, d, dyn, derivatives_work, u0dot, umdot, spart::Vector6<double>::Zero(),
                                      no_wrench, dq, du, dudot_dtau);
  if ((dudot_dtau - H).cwiseAbs().maxCoeff() > 1e-12 || !dq.allFinite() || !du.allFinite()) return 20;
  if (!spart::forward_dynamics_derivatives(arm.model, d, dyn, derivatives_work, tau0, taum, spart::Vector6<double>::Zero(),
                                           no_wrench, dq, du, dudot_dtau) ||
      (dudot_dtau * H - Eigen::Matrix<double, 10, 10>::Identity()).cwiseAbs().maxCoeff() > 1e-10)
    return 21;
  const double energy = spart::kinetic_energy(arm.model, d);
  if (!(energy > 0) || !spart::linear_momentum(arm.model, d).allFinite() ||
      !spart::angular_momentum(arm.model, d, spart::center_of_mass(arm.model, d)).allFinite())
    return 9;
  // Controllers: a desired-reaction maneuver (base yaw + end-effector yaw, x, y) and RMRC.
  spart::ReactionManeuverOptions<double> drm_options;
  drm_options.body = 4;
  drm_options.point = arm.end_effector.p;
  drm_options.base_rows << 0, 0, 1, 0, 0, 0;
  drm_options.task_rows << 0, 0, 1, 1, 1, 0;
  spart::ReactionManeuver<double, 4> drm(arm.model, drm_options);
  spart::ResolvedMotionRateOptions<double, 4> rmrc_options;
  rmrc_options.body = 4;
  rmrc_options.task_rows << 0, 0, 1, 1, 1, 0;
  spart::ResolvedMotionRate<double, 4> rmrc(arm.model, rmrc_options);
  spart::Vector6<double> target = spart::Vector6<double>::Zero();
  target(3) = 0.01;
  if (!drm.valid() || !drm(arm.model, d, dyn, spart::Vector6<double>::Zero(), target, spart::Vector6<double>::Zero()).allFinite())
    return 10;
  if (!rmrc(arm.model, d, dyn, target, spart::Vector6<double>::Zero()).allFinite()) return 11;
  spart::TransposeJacobianOptions<double> tj_options;
  tj_options.body = 4;
  tj_options.stiffness.setConstant(10.0);
  spart::TransposeJacobian<double, 4> tj(arm.model, tj_options);
  if (!tj(arm.model, d, dyn, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0.5, 0.0), spart::Vector6<double>::Zero())
           .allFinite())
    return 12;
  spart::ComputedTorqueOptions<double, 4> ct_options;
  ct_options.stiffness.setConstant(25.0);
  ct_options.damping.setConstant(10.0);
  spart::ComputedTorque<double, 4> ct(arm.model, ct_options);
  const Eigen::Vector4d q_now(q1, q2, q3, q4);
  if (!ct(arm.model, d, dyn, q_now, q_now, um, umdot, spart::Vector6<double>::Zero(), no_wrench)) return 13;
  if (!ct.base_reaction(arm.model, d, dyn, spart::Vector6<double>::Zero(), q_now, q_now, um, umdot,
                        spart::Vector6<double>::Zero(), no_wrench) ||
      !ct.base_force().allFinite())
    return 14;
  // Simulation: joint torques are internal, so the linear momentum of the free-floating plant
  // stays what it was (RK4 error only: measured 1e-15 relative over 100 steps of 1 ms).
  spart::FloatingBasePlant<double, 4> plant(arm.model);
  spart::FloatingBasePlant<double, 4>::State state;
  spart::FloatingBasePlant<double, 4>::Forces forces;
  state.joint_positions = q_now;
  state.base_velocity << 0.0, 0.0, 0.1, 0.02, 0.0, 0.0;
  forces.joints << 1.0, -0.5, 0.2, 0.1;
  plant.update(arm.model, state);
  const Eigen::Vector3d p_start = spart::linear_momentum(arm.model, plant.kinematics());
  for (int k = 0; k < 100; ++k)
    if (!plant.step(arm.model, state, 0.001, forces)) return 15;
  plant.update(arm.model, state);
  if ((spart::linear_momentum(arm.model, plant.kinematics()) - p_start).norm() > 1e-10 * p_start.norm()) return 16;
  // the step's linearization (both integrators) and the semi-implicit Euler step itself
  spart::StepLinearizationData<double, 4> linearization(arm.model);
  spart::FloatingBasePlant<double, 4>::State next;
  Eigen::Matrix<double, 20, 20> A;
  Eigen::Matrix<double, 20, 10> B;
  if (!spart::linearize_step(arm.model, linearization, state, 0.01, forces, spart::StepIntegrator::rk4, next, A, B) ||
      !A.allFinite() || !B.allFinite())
    return 22;
  if (!spart::linearize_step(arm.model, linearization, state, 0.01, forces, spart::StepIntegrator::semi_implicit_euler, next,
                             A, B) ||
      !plant.step_semi_implicit_euler(arm.model, state, 0.01, forces) ||
      (next.joint_positions - state.joint_positions).cwiseAbs().maxCoeff() > 1e-15)
    return 23;
  // analysis: manipulability at the plant's last state, and a straight path from it
  spart::ManipulabilityOptions<double> mo;
  mo.body = 4;
  mo.point = arm.end_effector.p;
  mo.rows << 0, 0, 0, 1, 1, 0;
  mo.floating_base = true;
  spart::Manipulability<double, 4> manipulability(arm.model, mo);
  if (!(manipulability.kinematic(arm.model, d, dyn).measure > 0) || !(manipulability.dynamic(arm.model, d, dyn).measure > 0))
    return 17;
  spart::StraightPathOptions<double> po;
  po.body = 4;
  po.point = arm.end_effector.p;
  po.rows << 1, 1, 0;
  po.max_distance = 0.05;
  spart::StraightPath<double, 4> paths(arm.model, po);
  spart::FloatingBaseState<double, 4> path_end;
  const auto path = paths.run(arm.model, d, dyn, state, Eigen::Vector3d(0.0, 1.0, 0.0), path_end);
  if (path.stop == spart::PathStop::failed || !(path.distance > 0)) return 18;
  std::printf("straight path: %s after %.3f m\n", spart::to_string(path.stop), path.distance);
  std::puts("no-exceptions build OK");
  return 0;
}
