// The linearization of one plant step (linearize_step) against the step itself: x_next is the
// plant's, and A, B against central finite differences of FloatingBasePlant::step and
// step_semi_implicit_euler in the state's tangent coordinates; in free flight the momenta are
// conserved through A (grad p(x+) A = grad p(x)), and at rest every eigenvalue of A is 1.
#include "../support/dynamics_cases.hpp"

#include <Eigen/Eigenvalues>

namespace spart::test::step_linearization {
namespace {

using PlantX = FloatingBasePlant<double, Dynamic, Dynamic>;
using StateX = PlantX::State;
using ForcesX = PlantX::Forces;

/// x moved by the tangent increment d = [dtheta; dr0; dqm; du0; dum].
StateX moved(const StateX& x, const Eigen::VectorXd& d) {
  const Eigen::Index n = x.joint_positions.size();
  StateX y = x;
  y.base_attitude = x.base_attitude * rotation_quaternion(Eigen::Vector3d(d.head<3>()));
  y.base_position += d.segment<3>(3);
  y.joint_positions += d.segment(6, n);
  y.base_velocity += d.segment<6>(6 + n);
  y.joint_rates += d.tail(n);
  return y;
}
/// The tangent increment from `from` to `to` (the attitude's: the rotation vector of R_from^T R_to).
Eigen::VectorXd difference(const StateX& to, const StateX& from) {
  const Eigen::Index n = to.joint_positions.size();
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(from.base_rotation().transpose() * to.base_rotation()));
  Eigen::VectorXd d(12 + 2 * n);
  d << turn.angle() * turn.axis(), to.base_position - from.base_position,
      to.joint_positions - from.joint_positions, to.base_velocity - from.base_velocity, to.joint_rates - from.joint_rates;
  return d;
}

StateX stepped(const ModelXd& model, StateX x, double h, const ForcesX& f, StepIntegrator integrator) {
  PlantX plant(model);
  if (integrator == StepIntegrator::rk4) EXPECT_TRUE(plant.step(model, x, h, f));
  else EXPECT_TRUE(plant.step_semi_implicit_euler(model, x, h, f));
  return x;
}

// Central differences of the step with increment 1e-5: truncation ~1e-10 and rounding
// eps |x| / 1e-5 ~ 1e-11 relative to the largest entry (entries of order 1 for h = 0.05 s: A is
// near the identity). Measured worst: 6.8e-10. 1e-7 still fails on any wrong stage term (a
// stage's weight or step off changes entries by O(h)).
constexpr double kIncrement = 1e-5;
constexpr double kFiniteDifferenceRel = 1e-7;
constexpr double kTimeStep = 0.05;

void expect_matches_finite_differences(const ModelXd& model, const StateX& x, const ForcesX& f, StepIntegrator integrator,
                                       const std::string& what) {
  StepLinearizationData<double, Dynamic, Dynamic> work(model);
  StateX x_next(model.num_coordinates());
  Eigen::MatrixXd A, B;
  ASSERT_TRUE(linearize_step(model, work, x, kTimeStep, f, integrator, x_next, A, B)) << what;
  // x_next is the plant's step, operation for operation
  const StateX reference = stepped(model, x, kTimeStep, f, integrator);
  EXPECT_LT(max_abs(difference(x_next, reference)), 1e-14) << what;
  const Eigen::Index nx = A.rows(), nu = B.cols();
  Eigen::MatrixXd A_fd(nx, nx), B_fd(nx, nu);
  for (Eigen::Index k = 0; k < nx; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(nx);
    e(k) = kIncrement;
    A_fd.col(k) = (difference(stepped(model, moved(x, e), kTimeStep, f, integrator), reference) -
                   difference(stepped(model, moved(x, -e), kTimeStep, f, integrator), reference)) / (2 * kIncrement);
  }
  for (Eigen::Index k = 0; k < nu; ++k) {
    ForcesX plus = f, minus = f;
    if (k < 6) plus.base(k) += kIncrement, minus.base(k) -= kIncrement;
    else plus.joints(k - 6) += kIncrement, minus.joints(k - 6) -= kIncrement;
    B_fd.col(k) = (difference(stepped(model, x, kTimeStep, plus, integrator), reference) -
                   difference(stepped(model, x, kTimeStep, minus, integrator), reference)) / (2 * kIncrement);
  }
  EXPECT_LT(max_abs(A - A_fd) / std::max(1.0, max_abs(A_fd)), kFiniteDifferenceRel) << what << "\n" << A - A_fd;
  EXPECT_LT(max_abs(B - B_fd) / std::max(1.0, max_abs(B_fd)), kFiniteDifferenceRel) << what << "\n" << B - B_fd;
}
void expect_matches_finite_differences(const DynamicsCase& dc, StepIntegrator integrator, const std::string& what) {
  expect_matches_finite_differences(dc.model, plant_state(dc.state), plant_forces(dc.model, dc.state), integrator, what);
}

TEST(StepLinearization, Rk4AgainstFiniteDifferencesOfTheStep) {
  for (const DynamicsCase& dc : dynamics_cases()) expect_matches_finite_differences(dc, StepIntegrator::rk4, dc.label + " rk4");
}

TEST(StepLinearization, SemiImplicitEulerAgainstFiniteDifferencesOfTheStep) {
  for (const DynamicsCase& dc : dynamics_cases())
    expect_matches_finite_differences(dc, StepIntegrator::semi_implicit_euler, dc.label + " euler");
}

// A model without joint coordinates (bodies on fixed joints only, like SPART's
// Simple_Spacecraft): the stages' products over the joint rows have no inner dimension.
TEST(StepLinearization, ModelWithoutJointsAgainstFiniteDifferences) {
  std::mt19937 rng(5);
  const ModelXd model = random_tree({0, 1}, rng, JointMix::mixed, {1, 2});
  ASSERT_EQ(model.num_coordinates(), 0);
  const State s = random_state(rng, 0, model.num_links());
  for (const StepIntegrator integrator : {StepIntegrator::rk4, StepIntegrator::semi_implicit_euler})
    expect_matches_finite_differences(model, plant_state(s), plant_forces(model, s), integrator, "no joints");
}

TEST(StepLinearization, BodyFixedForcesAlongATrajectory) {
  // states along 0.4 s of the plant under base thrust and wrenches fixed in their bodies (each
  // mixture of frames), both integrators: A and B against finite differences of the step with
  // the same forces; B's base-force columns are those of the body-fixed thrust
  std::mt19937 rng(43);
  for (const auto& t : {topologies().front(), topologies().back()}) {
    const ModelXd model = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    const State s = random_state(rng, model.num_coordinates(), model.num_links());
    for (const ForceFrames frames : {ForceFrames{ForceFrame::body, ForceFrame::inertial},
                                     ForceFrames{ForceFrame::inertial, ForceFrame::body},
                                     ForceFrames{ForceFrame::body, ForceFrame::body}}) {
      PlantX plant(model);
      StateX x = plant_state(s);
      ForcesX f = plant_forces(model, s);
      f.frames = frames;
      for (int k = 0; k < 4; ++k) {
        for (int i = 0; i < 10; ++i) ASSERT_TRUE(plant.step(model, x, 0.01, f)) << t.name;
        const std::string what = std::string(t.name) + " frames " + std::to_string(int(frames.base_force)) +
                                 std::to_string(int(frames.wrenches)) + " at " + std::to_string(k);
        expect_matches_finite_differences(model, x, f, StepIntegrator::rk4, what + " rk4");
        expect_matches_finite_differences(model, x, f, StepIntegrator::semi_implicit_euler, what + " euler");
      }
    }
  }
}

TEST(StepLinearization, FreeFloatingAtRestHasUnitEigenvalues) {
  // At rest with no force nothing accelerates and the configuration moves with u only:
  // A = [1, h X; 0, 1] for both integrators, every eigenvalue 1, and the momenta [H0 H0m] u
  // (the base rows of H u) left eigenvectors, g A = g. A structural check (it holds for any
  // dynamics with those zeros); the moving state below checks the momenta for real.
  for (const DynamicsCase& dc : dynamics_cases()) {
    State s = dc.state;
    s.u0.setZero(); s.um.setZero(); s.tau0.setZero(); s.taum.setZero(); s.wF0.setZero(); s.wFm.setZero();
    const ModelXd& model = dc.model;
    const Eigen::Index n = model.num_coordinates();
    const Eigen::MatrixXd H = recursive_H(model, Motion{model, s}.now());
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(6, 12 + 2 * n);
    g.rightCols(6 + n) = H.topRows(6);
    for (StepIntegrator integrator : {StepIntegrator::rk4, StepIntegrator::semi_implicit_euler}) {
      StepLinearizationData<double, Dynamic, Dynamic> work(model);
      StateX x_next(static_cast<int>(n));
      Eigen::MatrixXd A, B;
      ASSERT_TRUE(linearize_step(model, work, plant_state(s), kTimeStep, plant_forces(model, s), integrator, x_next, A, B));
      EXPECT_LT(max_abs(g * A - g) / max_abs(g), 1e-12) << dc.label;
      const Eigen::VectorXcd lambda = A.eigenvalues();
      EXPECT_LT((lambda.array() - 1.0).abs().maxCoeff(), 1e-6) << dc.label;
      EXPECT_GT(max_abs(B), 0.0) << dc.label;
    }
  }
}

/// Linear momentum and angular momentum about the inertial origin of a plant state.
Eigen::Matrix<double, 6, 1> momenta(const ModelXd& model, const StateX& x) {
  Data kin(model);
  update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity, x.joint_rates);
  Eigen::Matrix<double, 6, 1> m;
  m << linear_momentum(model, kin), angular_momentum(model, kin, Eigen::Vector3d::Zero());
  return m;
}
/// Their gradient in the state's tangent coordinates, by central differences.
Eigen::MatrixXd momenta_gradient(const ModelXd& model, const StateX& x) {
  const Eigen::Index nx = 12 + 2 * x.joint_positions.size();
  Eigen::MatrixXd G(6, nx);
  for (Eigen::Index k = 0; k < nx; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(nx);
    e(k) = kIncrement;
    G.col(k) = (momenta(model, moved(x, e)) - momenta(model, moved(x, -e))) / (2 * kIncrement);
  }
  return G;
}

TEST(StepLinearization, Rk4KeepsTheMomentaOfAMovingFreeFlight) {
  // In free flight (no force, no load) the momenta p(x) are conserved, so p(x+(x)) = p(x) up to
  // RK4's local error, and differentiating: grad p(x+) A = grad p(x). With h = 0.05 s and rates
  // of order 1 rad/s that error is O(h^5) times derivatives of the motion: measured worst 3.7e-6
  // of the largest gradient entry. A stage weighted wrong gives 4e-3 and more: 3e-5 between.
  for (const DynamicsCase& dc : dynamics_cases()) {
    State s = dc.state;
    s.tau0.setZero(); s.taum.setZero(); s.wF0.setZero(); s.wFm.setZero();
    const ModelXd& model = dc.model;
    const StateX x = plant_state(s);
    StepLinearizationData<double, Dynamic, Dynamic> work(model);
    StateX x_next(model.num_coordinates());
    Eigen::MatrixXd A, B;
    ASSERT_TRUE(linearize_step(model, work, x, kTimeStep, plant_forces(model, s), StepIntegrator::rk4, x_next, A, B));
    const Eigen::MatrixXd G = momenta_gradient(model, x);
    EXPECT_LT(max_abs(momenta_gradient(model, x_next) * A - G) / max_abs(G), 3e-5) << dc.label;
  }
}

/// The fixed-size instantiation of linearize_step against the runtime-sized one, for RK4: the
/// same operations, except that the stages' products sum in another order at the two sizes
/// (detail::dense_product: whole columns, or blocks of rows; below n = 7 at fixed size the
/// coefficient-based product): round-off, 1e-12 of the largest entry.
template <int N, int NB>
void expect_fixed_equals_runtime(const Model<double, N, NB>& fixed, unsigned seed) {
  const ModelXd runtime = resize_model<Dynamic, Dynamic>(fixed).value;
  const int n = fixed.num_coordinates();
  std::mt19937 rng(seed);
  const State s = random_state(rng, n, fixed.num_links());
  const FloatingBaseState<double, N> x = plant_state<N>(s);
  GeneralizedForces<double, N, NB> f;
  f.base = s.tau0;
  f.joints = s.taum;
  StepLinearizationData<double, N, NB> work;
  FloatingBaseState<double, N> x_next;
  Eigen::Matrix<double, state_tangent_size(N), state_tangent_size(N)> A;
  Eigen::Matrix<double, state_tangent_size(N), N + 6> B;
  ASSERT_TRUE(linearize_step(fixed, work, x, 0.05, f, StepIntegrator::rk4, x_next, A, B));
  StepLinearizationData<double, Dynamic, Dynamic> work_x(runtime);
  StateX x_next_x(n);
  Eigen::MatrixXd A_x, B_x;
  ForcesX f_x(runtime);
  f_x.base = s.tau0;
  f_x.joints = s.taum;
  ASSERT_TRUE(linearize_step(runtime, work_x, plant_state(s), 0.05, f_x, StepIntegrator::rk4, x_next_x, A_x, B_x));
  SPART_EXPECT_NEAR_REL(Eigen::MatrixXd(A), A_x, 1e-12, "A");
  SPART_EXPECT_NEAR_REL(Eigen::MatrixXd(B), B_x, 1e-12, "B");
  EXPECT_LT((x_next.joint_rates - x_next_x.joint_rates).norm(), 1e-12 * (1 + x_next_x.joint_rates.norm()));
}

TEST(StepLinearization, FixedSizeNpsArmEqualsRuntimeSized) { expect_fixed_equals_runtime(nps_arm().model, 8); }

TEST(StepLinearization, FixedSizeSerial7EqualsRuntimeSized) {
  std::mt19937 rng(17);
  const auto serial = resize_model<7, 7>(random_tree({0, 1, 2, 3, 4, 5, 6}, rng));
  ASSERT_TRUE(serial.ok());
  expect_fixed_equals_runtime(serial.value, 9);
}

}  // namespace
}  // namespace spart::test::step_linearization
