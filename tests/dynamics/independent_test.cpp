// Dynamics by independent routes, on random trees (serial, branched at the base, branched
// mid-arm, prismatic and fixed joints) and on SPART's reference models, each route its own test:
// H = N^T M N, C = N^T (M Ndot + Mdot N), Hdot = C + C^T, C u = ID(0), columns of H from ID,
// FD = H^-1 (tau - C u + N^T w), FD(ID) = id for a flying and a floating base, momentum and
// energy from H.
#include "../support/dynamics_cases.hpp"

#include <map>

namespace spart::test {
namespace {

using DynData = DynamicsData<double, Dynamic, Dynamic>;

Eigen::VectorXd stack2(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd out(a.size() + b.size());
  out << a, b;
  return out;
}
/// [wF0; wFm(:)], the wrench stack N^T multiplies.
Eigen::VectorXd wrench_stack(const State& s) {
  return stack2(s.wF0, Eigen::Map<const Eigen::VectorXd>(s.wFm.data(), s.wFm.size()));
}

Eigen::MatrixXd recursive_C(const ModelXd& model, const Data& kin) {
  DynData dyn(model);
  Eigen::MatrixXd C;
  convective_inertia(model, kin, dyn, C);
  return C;
}
/// [tau0; taum] of flying-base inverse dynamics (on a copy of the kinematics).
Eigen::VectorXd inverse(const ModelXd& model, Data kin, const Eigen::VectorXd& udot,
                        const Vector6<double>& wF0, const Eigen::MatrixXd& wFm) {
  DynData dyn(model);
  Vector6<double> tau0 = Vector6<double>::Zero();
  Eigen::VectorXd taum;
  inverse_dynamics(model, kin, dyn, udot.head<6>(), udot.tail(udot.size() - 6), wF0, wFm, tau0, taum);
  return stack2(tau0, taum);
}
/// [u0dot; umdot] of the O(n) forward dynamics; the twist rates it leaves in `kin`.
Eigen::VectorXd forward(const ModelXd& model, Data& kin, const Eigen::VectorXd& tau,
                        const Vector6<double>& wF0, const Eigen::MatrixXd& wFm) {
  DynData dyn(model);
  Vector6<double> u0dot = Vector6<double>::Zero();
  Eigen::VectorXd umdot;
  EXPECT_TRUE(forward_dynamics(model, kin, dyn, tau.head<6>(), tau.tail(tau.size() - 6), wF0, wFm, u0dot, umdot));
  return stack2(u0dot, umdot);
}

// Exact identities evaluated by two different routes: round-off only. Entries of H and C
// reach ~1e3 on these models (150 kg base, ~1 m lever arms); measured worst case 2e-15 of the
// largest entry. 1e-12 leaves a factor 500 for other compilers and still fails on any wrong term.
constexpr double kExactRel = 1e-12;
// Through a solve (forward dynamics inverts H; cond(H) of order 1e4 on kuka_iiwa), round-off
// grows towards cond * eps; measured worst 2e-13 (FD(ID(udot)) on kuka_iiwa). 1e-11 leaves 50x.
constexpr double kSolveRel = 1e-11;
// Central difference h = 1e-5: truncation (h^2 / 6) |d3H/dt3| and round-off eps |H| / h;
// measured worst 1.1e-10 of max|Hdot|. A wrong C (without Mdot, or with the full rate of the
// rotated inertia instead of SPART's half) is off by O(1) relative.
constexpr double kH = 1e-5;
constexpr double kFdRel = 1e-8;

TEST(DynamicsRoutes, RecursiveInertiaEqualsNtMN) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    const Data kin = m.now();
    Eigen::MatrixXd Nm;
    natural_orthogonal_complement(c.model, kin, Nm);
    const Eigen::MatrixXd H = recursive_H(c.model, kin);
    SPART_EXPECT_NEAR_REL(H, Nm.transpose() * block_inertia(c.model, kin) * Nm, kExactRel, c.label);
    // and the blocks are the same numbers
    DynData dyn(c.model);
    Matrix6<double> H0 = Matrix6<double>::Zero();
    Eigen::MatrixXd H0m, Hm;
    generalized_inertia(c.model, kin, dyn, H0, H0m, Hm);
    const int nq = c.model.num_coordinates();
    EXPECT_TRUE((H0 == H.topLeftCorner<6, 6>())) << c.label;
    EXPECT_TRUE(H0m == H.topRightCorner(6, nq)) << c.label;
    EXPECT_TRUE(Hm == H.bottomRightCorner(nq, nq)) << c.label;
    EXPECT_TRUE(H == H.transpose()) << c.label;
    // the O(n) base rows (one shift per column instead of a walk) give the same blocks
    Matrix6<double> B0 = Matrix6<double>::Zero();
    Eigen::MatrixXd B0m;
    generalized_inertia_base_rows(c.model, kin, dyn, B0, B0m);
    EXPECT_TRUE((B0 == H0)) << c.label;
    SPART_EXPECT_NEAR_REL(B0m, H0m, kExactRel, c.label + " base rows");
  }
}

TEST(DynamicsRoutes, InertiaOnEveryCoordinateLayout) {
  // H's entries between joints take one of three routes by how the coordinates lie on the tree
  // (detail::coordinate_layout): each topology must reach the route named here, so that the
  // test above covers all three, and a model whose coordinates are not numbered along its arms
  // (here serial7 numbered backwards) takes the walk and gives the same H, permuted.
  using detail::CoordinateLayout;
  const std::map<std::string, CoordinateLayout> expected = {
      {"serial7", CoordinateLayout::serial},
      {"serial_with_fixed_joints", CoordinateLayout::serial},
      {"branched_at_base", CoordinateLayout::runs_from_base},
      {"arms_from_base_with_fixed", CoordinateLayout::runs_from_base},
      {"branched_mid_arm", CoordinateLayout::tree},
      {"with_fixed_joints", CoordinateLayout::tree},
      {"serial7_shaped", CoordinateLayout::serial},
      {"with_fixed_joints_shaped", CoordinateLayout::tree}};
  std::mt19937 rng(8);
  for (const auto& t : topologies()) {
    ASSERT_EQ(expected.count(t.name), 1u) << t.name;
    const ModelXd m = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    EXPECT_EQ(detail::coordinate_layout(m), expected.at(t.name)) << t.name;
  }
  const ModelXd forward = random_tree({0, 1, 2, 3, 4, 5, 6}, rng);
  ModelXd backward = forward;
  const int nq = forward.num_coordinates();
  for (int i = 1; i <= backward.num_links(); ++i) backward.edit_body(i).coordinate = nq - 1 - forward.body(i).coordinate;
  ASSERT_TRUE(validate(backward, ValidationOptions{true}).ok());  // the strict check, as random_tree builds
  EXPECT_EQ(detail::coordinate_layout(backward), CoordinateLayout::tree);
  State s = random_state(rng, nq, forward.num_links());
  State s_backward = s;
  s_backward.qm = s.qm.reverse();
  s_backward.um = s.um.reverse();
  const Eigen::MatrixXd H = recursive_H(forward, Motion{forward, s}.now());
  const Eigen::MatrixXd H_backward = recursive_H(backward, Motion{backward, s_backward}.now());
  Eigen::PermutationMatrix<Eigen::Dynamic> reverse(6 + nq);
  for (int i = 0; i < 6 + nq; ++i) reverse.indices()(i) = i < 6 ? i : 6 + nq - 1 - (i - 6);
  SPART_EXPECT_NEAR_REL(H_backward, reverse.transpose() * H * reverse, kExactRel, "serial7 numbered backwards");
}

/// H at fixed sizes (loops bounded at compile time) against the runtime-sized H of the same model.
template <int N, int NB>
void expect_fixed_size_inertia_matches(const ModelXd& model, const State& s, const std::string& label) {
  const auto fixed = resize_model<N, NB>(model);
  ASSERT_TRUE(fixed.ok()) << label;
  KinematicsData<double, N, NB> kin;
  DynamicsData<double, N, NB> dyn;
  update_kinematics(fixed.value, kin, s.R0, s.r0, VectorN<double, N>(s.qm), s.u0, VectorN<double, N>(s.um));
  JointSpaceMatrix<double, N> H;
  generalized_inertia(fixed.value, kin, dyn, H);
  SPART_EXPECT_NEAR_REL(H, recursive_H(model, Motion{model, s}.now()), kExactRel, label);
  EXPECT_TRUE(H == H.transpose()) << label;
}

TEST(DynamicsRoutes, FixedSizeInertiaEqualsRuntimeSized) {
  std::mt19937 rng(9);
  const auto model = [&](const char* name) {
    for (const auto& t : topologies())
      if (std::string(t.name) == name) return random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    ADD_FAILURE() << name;
    return ModelXd(1, 1);
  };
  const auto state = [&](const ModelXd& m) { return random_state(rng, m.num_coordinates(), m.num_links()); };
  const ModelXd serial = model("serial7"), serial_fixed = model("serial_with_fixed_joints"),
                runs = model("arms_from_base_with_fixed"), tree = model("branched_mid_arm"),
                shaped = model("serial7_shaped");
  expect_fixed_size_inertia_matches<7, 7>(serial, state(serial), "serial7");
  expect_fixed_size_inertia_matches<7, 7>(shaped, state(shaped), "serial7_shaped");
  expect_fixed_size_inertia_matches<4, 6>(serial_fixed, state(serial_fixed), "serial_with_fixed_joints");
  expect_fixed_size_inertia_matches<5, 7>(runs, state(runs), "arms_from_base_with_fixed");
  expect_fixed_size_inertia_matches<8, 8>(tree, state(tree), "branched_mid_arm");
}

TEST(DynamicsRoutes, RecursiveConvectiveEqualsNtOfMNdotPlusMdotN) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    const Data kin = m.now();
    Eigen::MatrixXd Nm, Nd;
    natural_orthogonal_complement(c.model, kin, Nm);
    natural_orthogonal_complement_derivative(c.model, kin, Nd);
    const Eigen::MatrixXd expected =
        Nm.transpose() * (block_inertia(c.model, kin) * Nd + block_inertia_rate(c.model, kin) * Nm);
    SPART_EXPECT_NEAR_REL(recursive_C(c.model, kin), expected, kExactRel, c.label);
  }
}

TEST(DynamicsRoutes, InertiaRateEqualsCPlusCTranspose) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    const Data kin = m.now();
    Data plus(c.model), minus(c.model);
    m.at(kH, plus);
    m.at(-kH, minus);
    const Eigen::MatrixXd Hdot = (recursive_H(c.model, plus) - recursive_H(c.model, minus)) / (2 * kH);
    const Eigen::MatrixXd C = recursive_C(c.model, kin);
    SPART_EXPECT_NEAR_REL(C + C.transpose(), Hdot, kFdRel, c.label);
  }
}

TEST(DynamicsRoutes, ConvectiveTimesRatesEqualsInverseDynamicsAtRest) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    const Data kin = m.now();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6 + c.model.num_coordinates());
    const Eigen::VectorXd bias = inverse(c.model, kin, zero, Vector6<double>::Zero(),
                                         Eigen::MatrixXd::Zero(6, c.model.num_links()));
    SPART_EXPECT_NEAR_REL(recursive_C(c.model, kin) * m.qdot(), bias, kExactRel, c.label);
  }
}

TEST(DynamicsRoutes, InertiaColumnsFromInverseDynamics) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    const Data kin = m.now();
    const int n = 6 + c.model.num_coordinates();
    const Vector6<double> w0 = Vector6<double>::Zero();
    const Eigen::MatrixXd wm = Eigen::MatrixXd::Zero(6, c.model.num_links());
    const Eigen::VectorXd bias = inverse(c.model, kin, Eigen::VectorXd::Zero(n), w0, wm);
    Eigen::MatrixXd H(n, n);
    for (int j = 0; j < n; ++j)
      H.col(j) = inverse(c.model, kin, Eigen::VectorXd::Unit(n, j), w0, wm) - bias;
    SPART_EXPECT_NEAR_REL(H, recursive_H(c.model, kin), kExactRel, c.label);
  }
}

TEST(DynamicsRoutes, ForwardDynamicsSolvesTheEquationOfMotion) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    Data kin = m.now();
    Eigen::MatrixXd Nm, Nd;
    natural_orthogonal_complement(c.model, kin, Nm);
    natural_orthogonal_complement_derivative(c.model, kin, Nd);
    const Eigen::MatrixXd M = block_inertia(c.model, kin);
    const Eigen::MatrixXd H = Nm.transpose() * M * Nm;
    const Eigen::MatrixXd C = Nm.transpose() * (M * Nd + block_inertia_rate(c.model, kin) * Nm);
    const Eigen::VectorXd tau = stack2(c.state.tau0, c.state.taum);
    const Eigen::VectorXd expected =
        H.ldlt().solve(tau - C * m.qdot() + Nm.transpose() * wrench_stack(c.state));
    const Eigen::VectorXd udot = forward(c.model, kin, tau, c.state.wF0, c.state.wFm);
    SPART_EXPECT_NEAR_REL(udot, expected, kSolveRel, c.label);
    // The twist rates it leaves are those of its accelerations.
    SPART_EXPECT_NEAR_REL(stacked(kin.twist_rate), Nm * udot + Nd * m.qdot(), kExactRel, c.label + " twist rates");
    // The Cholesky route agrees.
    DynData dyn(c.model);
    DenseDynamicsData<double, Dynamic> dense(c.model);
    Vector6<double> u0dot = Vector6<double>::Zero();
    Eigen::VectorXd umdot;
    ASSERT_TRUE(forward_dynamics_cholesky(c.model, kin, dyn, dense, c.state.tau0, c.state.taum, c.state.wF0,
                                          c.state.wFm, u0dot, umdot));
    SPART_EXPECT_NEAR_REL(stack2(u0dot, umdot), expected, kSolveRel, c.label + " Cholesky");
  }
}

TEST(DynamicsRoutes, ForwardAfterInverseIsIdentityFlyingBase) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    Data kin = m.now();
    const Eigen::VectorXd tau = inverse(c.model, kin, m.qddot(), c.state.wF0, c.state.wFm);
    SPART_EXPECT_NEAR_REL(forward(c.model, kin, tau, c.state.wF0, c.state.wFm), m.qddot(), kSolveRel,
                          c.label + ": FD(ID(udot)) = udot");
    const Eigen::VectorXd given = stack2(c.state.tau0, c.state.taum);
    const Eigen::VectorXd udot = forward(c.model, kin, given, c.state.wF0, c.state.wFm);
    SPART_EXPECT_NEAR_REL(inverse(c.model, kin, udot, c.state.wF0, c.state.wFm), given, kSolveRel,
                          c.label + ": ID(FD(tau)) = tau");
  }
}

TEST(DynamicsRoutes, FloatingBaseInverseDynamics) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    Data kin = m.now();
    DynData dyn(c.model);
    Vector6<double> u0dot = Vector6<double>::Zero();
    Eigen::VectorXd taum;
    ASSERT_TRUE(floating_inverse_dynamics(c.model, kin, dyn, c.state.umdot, c.state.wF0, c.state.wFm,
                                          u0dot, taum));
    // consistent with H and C: H [u0dot; umdot] + C u - N^T w = [0; taum]
    Eigen::MatrixXd Nm;
    natural_orthogonal_complement(c.model, kin, Nm);
    const Eigen::VectorXd udot = stack2(u0dot, c.state.umdot);
    const Eigen::VectorXd lhs = recursive_H(c.model, kin) * udot + recursive_C(c.model, kin) * m.qdot() -
                                Nm.transpose() * wrench_stack(c.state);
    SPART_EXPECT_NEAR_REL(lhs, stack2(Vector6<double>::Zero(), taum), kSolveRel, c.label + ": equation of motion");
    // the twist rates it leaves are those of [u0dot; umdot]
    Data check = kin;
    accelerations(c.model, check, u0dot, c.state.umdot);
    SPART_EXPECT_NEAR_REL(stacked(kin.twist_rate), stacked(check.twist_rate), kExactRel, c.label + " twist rates");
    // forward dynamics with an unactuated base gives back u0dot and umdot
    const Eigen::VectorXd tau = stack2(Vector6<double>::Zero(), taum);
    SPART_EXPECT_NEAR_REL(forward(c.model, kin, tau, c.state.wF0, c.state.wFm), udot, kSolveRel,
                          c.label + ": FD(floating ID) = udot");
  }
}

TEST(DynamicsRoutes, MomentumAndEnergyFromInertia) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Motion m{c.model, c.state};
    const Data kin = m.now();
    const Eigen::MatrixXd H = recursive_H(c.model, kin);
    const Eigen::VectorXd u = m.qdot();
    EXPECT_NEAR(kinetic_energy(c.model, kin), 0.5 * u.dot(H * u), kExactRel * 0.5 * u.dot(H * u)) << c.label;
    // The base rows of H u: [angular momentum about r0, base frame; linear momentum].
    const Vector6<double> base_rows = H.topRows<6>() * u;
    const Eigen::Vector3d L = linear_momentum(c.model, kin);
    SPART_EXPECT_NEAR_REL(L, base_rows.tail<3>(), kExactRel, c.label + " linear");
    const Eigen::Vector3d h_r0 = kin.R[0] * base_rows.head<3>();
    SPART_EXPECT_NEAR_REL(angular_momentum(c.model, kin, kin.r[0]), h_r0, kExactRel, c.label + " about r0");
    SPART_EXPECT_NEAR_REL(angular_momentum(c.model, kin, Eigen::Vector3d::Zero()), h_r0 + kin.r[0].cross(L),
                          kExactRel, c.label + " about the origin");
    const Eigen::Vector3d com = center_of_mass(c.model, kin);
    SPART_EXPECT_NEAR_REL(angular_momentum(c.model, kin, com), h_r0 - (com - kin.r[0]).cross(L), kExactRel,
                          c.label + " about the CoM");
  }
}

}  // namespace
}  // namespace spart::test
