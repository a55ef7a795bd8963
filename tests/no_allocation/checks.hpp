// The no-allocation nets and the calls they watch, shared by the no-allocation test files.
// Two nets: a counting global operator new (std::vector, any new; replaced in guard.cpp) and
// Eigen's EIGEN_RUNTIME_NO_MALLOC check, whose assertion is routed to a counter so that it
// works in Release builds too. Every file of the executable includes this header first, so
// all of them see the same eigen_assert (one definition of Eigen's inline functions).
#pragma once
#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>
namespace spart::test {
extern std::atomic<int> eigen_assert_failures;  // guard.cpp
extern std::atomic<bool> counting_allocations;
extern std::atomic<int> allocations;
}  // namespace spart::test
#define eigen_assert(x) \
  do {                  \
    if (!(x)) ++spart::test::eigen_assert_failures; \
  } while (false)

#include "support/random_models.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace spart::test {

/// Counts heap use (operator new and Eigen's malloc) while alive.
class NoAllocation {
 public:
  NoAllocation() {
    allocations = 0;
    eigen_assert_failures = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    counting_allocations = true;
  }
  ~NoAllocation() { stop(); }
  void stop() {
    counting_allocations = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
  int heap_uses() const { return allocations + eigen_assert_failures; }
};

template <class Model, class Vq>
int run_kinematics(const Model& model, const Vq& qm, const Vq& um, const Vq& umdot) {
  using Scalar = typename Model::Scalar;
  constexpr int N = Model::N, NB = Model::NB;
  spart::KinematicsData<Scalar, N, NB> data(model);  // built outside the guard
  const int n = model.num_links(), nq = model.num_coordinates();
  spart::Matrix6<Scalar> J0, J0d;
  spart::Matrix6N<Scalar, N> Jm(6, nq), Jmd(6, nq);
  spart::NocMatrix<Scalar, N, NB> Nm(6 + 6 * n, 6 + nq), Nd(6 + 6 * n, 6 + nq);
  const spart::Matrix3<Scalar> R0 = spart::dcm_from_angles321(spart::Vector3<Scalar>(Scalar(0.1), Scalar(-0.2), Scalar(0.3)));
  const spart::Vector3<Scalar> r0(Scalar(0.1), Scalar(0.2), Scalar(0.3));
  spart::Vector6<Scalar> u0, u0dot;
  u0 << Scalar(0.1), Scalar(0.2), Scalar(0.3), Scalar(0.4), Scalar(0.5), Scalar(0.6);
  u0dot = -u0;

  NoAllocation guard;
  spart::forward_kinematics(model, data, R0, r0, qm);
  spart::link_inertias(model, data);
  volatile Scalar sink = spart::center_of_mass(model, data).sum();
  spart::velocities(model, data, u0, um);
  spart::accelerations(model, data, u0dot, umdot);
  for (int i = 0; i <= n; ++i) {
    const spart::Vector3<Scalar> p = spart::point_on_body(data, i, spart::Vector3<Scalar>(Scalar(0.1), Scalar(0), Scalar(0)));
    spart::jacobian(model, data, i, p, J0, Jm);
    spart::jacobian_derivative(model, data, i, p, J0d, Jmd);
    sink = sink + spart::joint_twist_vector(model, data, i).sum();
  }
  sink = sink + spart::base_twist_matrix(data).sum();
  spart::natural_orthogonal_complement(model, data, Nm);
  spart::natural_orthogonal_complement_derivative(model, data, Nd);
  if constexpr (NB != spart::Dynamic)  // the default and the strict mass-property check
    sink = sink + static_cast<Scalar>(spart::validate(model).ok() + spart::validate(model, spart::ValidationOptions{true}).ok());
  const spart::Quaternion4<Scalar> q = spart::quaternion_from_dcm(R0);
  sink = sink + spart::dcm_from_quaternion(q).sum() + spart::angles321_from_dcm(R0).sum();
  (void)sink;
  guard.stop();
  return guard.heap_uses();
}

/// One of each controller, configured for the last body: a square reaction maneuver when the
/// model has up to 6 coordinates (base angular rows first, then the point's twist rows).
template <class Model>
struct Controllers {
  using Scalar = typename Model::Scalar;
  static constexpr int N = Model::N, NB = Model::NB;
  spart::ResolvedMotionRate<Scalar, N, NB> rmrc;
  spart::ReactionManeuver<Scalar, N, NB> drm;
  spart::FloatingBaseJacobian<Scalar, N, NB> map;
  spart::TransposeJacobian<Scalar, N, NB> transpose;
  spart::ComputedTorque<Scalar, N, NB> computed;
  explicit Controllers(const Model& model)
      : rmrc(model, rmrc_options(model)), drm(model, drm_options(model)), map(model),
        transpose(model, transpose_options(model)), computed(model, computed_options(model)) {}
  static spart::TransposeJacobianOptions<Scalar> transpose_options(const Model& model) {
    spart::TransposeJacobianOptions<Scalar> o;
    o.body = model.num_links();
    o.stiffness.setConstant(Scalar(10));
    o.damping.setConstant(Scalar(5));
    o.joint_damping = Scalar(1);
    return o;
  }
  static spart::ComputedTorqueOptions<Scalar, N> computed_options(const Model& model) {
    return spart::ComputedTorqueOptions<Scalar, N>(model, Scalar(25), Scalar(10));
  }
  static spart::ResolvedMotionRateOptions<Scalar, N> rmrc_options(const Model& model) {
    spart::ResolvedMotionRateOptions<Scalar, N> o(model, Scalar(1));
    o.body = model.num_links();
    return o;
  }
  static spart::ReactionManeuverOptions<Scalar> drm_options(const Model& model) {
    spart::ReactionManeuverOptions<Scalar> o;
    o.body = model.num_links();
    const int nq = model.num_coordinates();
    for (int i = 0; i < nq && i < 9; ++i) (i < 3 ? o.base_rows(i) : o.task_rows(i - 3)) = Scalar(1);
    return o;
  }
};

/// Every dynamics call, on workspaces and outputs built (and sized) before the guard.
template <class Model, class Vq>
int run_dynamics(const Model& model, const Vq& qm, const Vq& um, const Vq& umdot) {
  using Scalar = typename Model::Scalar;
  constexpr int N = Model::N, NB = Model::NB;
  spart::KinematicsData<Scalar, N, NB> kin(model);
  spart::DynamicsData<Scalar, N, NB> dyn(model);
  spart::DenseDynamicsData<Scalar, N> dense(model);
  spart::InverseInertiaData<Scalar, N, NB> inverse_inertia_work(model);
  spart::DerivativesData<Scalar, N, NB> derivatives_work(model);
  const int nq = model.num_coordinates(), nl = model.num_links();
  spart::Matrix6<Scalar> H0, C0;
  Eigen::Matrix<Scalar, 6, N> H0m(6, nq), C0m(6, nq);
  Eigen::Matrix<Scalar, N, 6> Cm0(nq, 6);
  Eigen::Matrix<Scalar, N, N> Hm(nq, nq), Cm(nq, nq);
  spart::JointSpaceMatrix<Scalar, N> H(6 + nq, 6 + nq), C(6 + nq, 6 + nq), Hinv(6 + nq, 6 + nq),
      dq(6 + nq, 6 + nq), du(6 + nq, 6 + nq), dudot(6 + nq, 6 + nq);
  spart::Vector6<Scalar> tau0, u0dot;
  spart::VectorN<Scalar, N> taum(nq), umdot_out(nq);
  Eigen::Matrix<Scalar, 6, NB> wFm = Eigen::Matrix<Scalar, 6, NB>::Constant(6, nl, Scalar(0.1));
  const spart::Vector6<Scalar> wF0 = spart::Vector6<Scalar>::Constant(Scalar(-0.2));
  const spart::Matrix3<Scalar> R0 = spart::dcm_from_angles321(spart::Vector3<Scalar>(Scalar(0.1), Scalar(-0.2), Scalar(0.3)));
  const spart::Vector3<Scalar> r0(Scalar(0.1), Scalar(0.2), Scalar(0.3));
  spart::Vector6<Scalar> u0;
  u0 << Scalar(0.1), Scalar(0.2), Scalar(0.3), Scalar(0.4), Scalar(0.5), Scalar(0.6);

  Controllers<Model> controllers(model);
  spart::FloatingBasePlant<Scalar, N, NB> plant(model);
  typename spart::FloatingBasePlant<Scalar, N, NB>::State x(nq);
  typename spart::FloatingBasePlant<Scalar, N, NB>::Forces forces(model);
  x.joint_positions = qm;
  x.joint_rates = um;
  x.base_velocity = u0;
  forces.joints.setConstant(Scalar(0.5));
  spart::ManipulabilityOptions<Scalar> mo;
  mo.body = model.num_bodies() - 1;
  mo.rows << 0, 0, 1, 1, 1, 0;
  spart::Manipulability<Scalar, N, NB> fixed_base(model, mo);
  mo.floating_base = true;
  mo.rows.setOnes();  // more rows than some models have joints: rank-deficient on purpose
  spart::Manipulability<Scalar, N, NB> floating_base(model, mo);
  const spart::JointSpaceGrid<Scalar, N, NB> grid(model, 2);
  spart::VectorN<Scalar, N> q_sweep(nq);
  spart::KinematicsData<Scalar, N, NB> kin_sweep(model);
  spart::StraightPathOptions<Scalar> po;
  po.body = model.num_bodies() - 1;
  po.step = Scalar(0.002);
  po.max_distance = Scalar(0.01);
  po.refinements = 4;
  spart::StraightPath<Scalar, N, NB> paths(model, po);
  typename spart::StraightPath<Scalar, N, NB>::State path_start(nq), path_end(nq);
  path_start.joint_positions = qm;

  spart::StepLinearizationData<Scalar, N, NB> linearization_work(model);
  typename spart::FloatingBasePlant<Scalar, N, NB>::State x_next(nq);
  Eigen::Matrix<Scalar, spart::state_tangent_size(N), spart::state_tangent_size(N)> A(12 + 2 * nq, 12 + 2 * nq);
  Eigen::Matrix<Scalar, spart::state_tangent_size(N), spart::add_size(N, 6)> B(12 + 2 * nq, 6 + nq);
  NoAllocation guard;
  spart::update_kinematics(model, kin, R0, r0, qm, u0, um);
  spart::composite_inertias(model, kin, dyn);
  spart::generalized_inertia(model, kin, dyn, H0, H0m, Hm);
  spart::generalized_inertia(model, kin, dyn, H);
  spart::convective_inertia(model, kin, dyn, C0, C0m, Cm0, Cm);
  spart::convective_inertia(model, kin, dyn, C);
  spart::inverse_dynamics(model, kin, dyn, -u0, umdot, wF0, wFm, tau0, taum);
  bool ok = spart::floating_inverse_dynamics(model, kin, dyn, umdot, wF0, wFm, u0dot, taum);
  ok = spart::forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, u0dot, umdot_out) && ok;
  ok = spart::forward_dynamics_cholesky(model, kin, dyn, dense, tau0, taum, wF0, wFm, u0dot, umdot_out) && ok;
  ok = spart::inverse_generalized_inertia(model, kin, dyn, inverse_inertia_work, Hinv) && ok;
  spart::inverse_dynamics_derivatives(model, kin, dyn, derivatives_work, u0dot, umdot, wF0, wFm, dq, du, dudot);
  ok = spart::forward_dynamics_derivatives(model, kin, dyn, derivatives_work, tau0, taum, wF0, wFm, dq, du, Hinv) && ok;
  // the same with the forces fixed in their bodies (turned into dyn's inertial components),
  // each mixture of frames
  using spart::ForceFrame;
  for (const spart::ForceFrames frames : {spart::ForceFrames{ForceFrame::body, ForceFrame::body},
                                          spart::ForceFrames{ForceFrame::body, ForceFrame::inertial},
                                          spart::ForceFrames{ForceFrame::inertial, ForceFrame::body}}) {
    spart::inverse_dynamics(model, kin, dyn, frames, -u0, umdot, wF0, wFm, tau0, taum);
    ok = spart::floating_inverse_dynamics(model, kin, dyn, frames, umdot, wF0, wFm, u0dot, taum) && ok;
    ok = spart::forward_dynamics(model, kin, dyn, frames, tau0, taum, wF0, wFm, u0dot, umdot_out) && ok;
    spart::inverse_dynamics_derivatives(model, kin, dyn, derivatives_work, frames, u0dot, umdot, wF0, wFm, dq, du, dudot);
    ok = spart::forward_dynamics_derivatives(model, kin, dyn, derivatives_work, frames, tau0, taum, wF0, wFm, dq, du, Hinv) &&
         ok;
  }
  // controllers, configured before the guard
  const int nb = model.num_bodies() - 1;
  spart::Vector6<Scalar> twist = spart::Vector6<Scalar>::Constant(Scalar(0.01)), zero6 = spart::Vector6<Scalar>::Zero();
  ok = controllers.rmrc(model, kin, dyn, twist, zero6).allFinite() && ok;
  // the maneuver imposes at most 9 rows (drm_options): on a longer arm its options are refused and
  // its call gives NaN, which is checked too (the refused path allocates nothing either)
  const auto& drm_rates = controllers.drm(model, kin, dyn, zero6, twist, zero6);
  ok = (controllers.drm.valid() ? drm_rates.allFinite() : drm_rates.array().isNaN().all()) && ok;
  ok = controllers.map.update(model, kin, dyn, nb, kin.r[static_cast<std::size_t>(nb)]) && ok;
  ok = controllers.transpose(model, kin, dyn, R0, r0, twist).allFinite() && ok;
  ok = controllers.computed(model, kin, dyn, qm, um, umdot, qm, wF0, wFm) && ok;
  ok = controllers.computed.base_reaction(model, kin, dyn, zero6, qm, um, umdot, qm, wF0, wFm) && ok;
  ok = controllers.computed.base_force().allFinite() && ok;
  // simulation: a held-force step and one with forces recomputed at every stage
  ok = plant.step(model, x, Scalar(0.001), forces) && ok;
  ok = plant.step_semi_implicit_euler(model, x, Scalar(0.001), forces) && ok;
  ok = spart::linearize_step(model, linearization_work, x, Scalar(0.01), forces, spart::StepIntegrator::rk4, x_next, A, B) && ok;
  ok = spart::linearize_step(model, linearization_work, x, Scalar(0.01), forces, spart::StepIntegrator::semi_implicit_euler,
                             x_next, A, B) && ok;
  ok = plant.step(model, x, Scalar(0), Scalar(0.001), forces,
                  [](auto&, auto&, const auto& s, Scalar, auto& f) { f.joints = -s.joint_rates; }) && ok;
  forces.frames = spart::ForceFrames{ForceFrame::body, ForceFrame::body};  // thrust and wrenches turning with their bodies
  ok = plant.step(model, x, Scalar(0.001), forces) && ok;
  ok = plant.step_semi_implicit_euler(model, x, Scalar(0.001), forces) && ok;
  for (const spart::StepIntegrator integrator : {spart::StepIntegrator::rk4, spart::StepIntegrator::semi_implicit_euler})
    ok = spart::linearize_step(model, linearization_work, x, Scalar(0.01), forces, integrator, x_next, A, B) && ok;
  forces.frames = spart::ForceFrames{};
  ok = x.joint_positions.allFinite() && ok;
  // analysis: manipulability ellipsoids and a joint-space sweep
  spart::update_kinematics(model, kin, R0, r0, qm, u0, um);
  Scalar measures = fixed_base.kinematic(model, kin, dyn).measure + fixed_base.static_force(model, kin, dyn).measure +
                    fixed_base.dynamic(model, kin, dyn).measure + floating_base.kinematic(model, kin, dyn).measure +
                    floating_base.dynamic(model, kin, dyn).measure;
  ok = std::isfinite(static_cast<double>(measures)) && ok;
  if (grid.size() <= 4096) {  // 2^n samples: not for the 40-joint chain
    Scalar reach = 0;
    spart::sweep_workspace(model, kin_sweep, grid, q_sweep, R0, r0, nb, spart::Vector3<Scalar>::Zero(),
                           [&](const auto&, const auto&, const spart::Vector3<Scalar>& p) { reach += p.norm(); });
    ok = reach > Scalar(0) && ok;
  }
  // analysis: a short straight path (a stop or the distance; either way a run with its bisection)
  const auto path = paths.run(model, kin, dyn, path_start, spart::Vector3<Scalar>(Scalar(1), Scalar(0), Scalar(0)), path_end);
  ok = path.stop != spart::PathStop::failed && path.steps > 0 && path_end.joint_positions.allFinite() && ok;
  volatile Scalar sink = spart::linear_momentum(model, kin).sum() + spart::kinetic_energy(model, kin) +
                         spart::angular_momentum(model, kin, spart::center_of_mass(model, kin)).sum() +
                         dyn.composite[0].matrix().sum() + H.sum() + C.sum();
  (void)sink;
  guard.stop();
  EXPECT_TRUE(ok);
  EXPECT_TRUE(umdot_out.allFinite());
  return guard.heap_uses();
}

}  // namespace spart::test
