// The inverse of H by the articulated-body recursion (inverse_generalized_inertia) against
// independent routes: H from the composite-body recursion, H^-1 by Cholesky, forward dynamics
// as H^-1 (tau - C u + N^T w), fixed sizes against runtime sizes, coordinates out of body
// order, and a joint that moves no inertia (against SPART's own H: reference_test.cpp).
#include "../support/dynamics_cases.hpp"

namespace spart::test::inverse_inertia {
namespace {

using DynData = DynamicsData<double, Dynamic, Dynamic>;

Eigen::MatrixXd inverse_of_H(const ModelXd& model, const Data& kin, bool* ok = nullptr) {
  DynData dyn(model);
  InverseInertiaData<double, Dynamic, Dynamic> work(model);
  Eigen::MatrixXd Hinv;
  const bool solved = inverse_generalized_inertia(model, kin, dyn, work, Hinv);
  if (ok) *ok = solved;
  else EXPECT_TRUE(solved);
  return Hinv;
}

// H^-1 H - 1 and H^-1 against Cholesky's inverse: each route rounds through a solve, so the
// error grows as cond(H) eps; cond(H) reaches 2.8e4 on kuka_iiwa (a 150 kg base against ~1 kg
// links on the random trees gives up to ~1e4). Measured worst (-O1 and -O3): 4.1e-14 (H^-1 H - 1,
// max entry), 5e-15 (against Cholesky, relative to max |H^-1|), 2.8e-15 (against forward
// dynamics), 3e-16 (coordinates numbered backwards against body order). 1e-11 leaves a factor
// 200 and still fails on any wrong term, which is off by O(1).
constexpr double kSolveRel = 1e-11;

TEST(InverseInertia, TimesHIsTheIdentity) {
  for (const DynamicsCase& c : dynamics_cases()) {
    const Data kin = Motion{c.model, c.state}.now();
    const Eigen::MatrixXd H = recursive_H(c.model, kin);
    const Eigen::MatrixXd Hinv = inverse_of_H(c.model, kin);
    const Eigen::Index n = H.rows();
    ASSERT_EQ(Hinv.rows(), n) << c.label;
    ASSERT_EQ(Hinv.cols(), n) << c.label;
    EXPECT_TRUE(Hinv == Hinv.transpose()) << c.label;
    EXPECT_LT(max_abs(Hinv * H - Eigen::MatrixXd::Identity(n, n)), kSolveRel) << c.label;
    const Eigen::MatrixXd by_cholesky = H.llt().solve(Eigen::MatrixXd::Identity(n, n));
    SPART_EXPECT_NEAR_REL(Hinv, by_cholesky, kSolveRel, c.label + " against Cholesky");
  }
}

TEST(InverseInertia, SolvesTheEquationOfMotion) {
  // udot = H^-1 (tau - (C u - N^T w)), the bracket from inverse dynamics at udot = 0, against
  // the O(n) forward dynamics (another recursion: velocity terms and loads included).
  for (const DynamicsCase& c : dynamics_cases()) {
    Data kin = Motion{c.model, c.state}.now();
    const int nq = c.model.num_coordinates();
    DynData dyn(c.model);
    Vector6<double> bias0 = Vector6<double>::Zero();
    Eigen::VectorXd biasm;
    inverse_dynamics(c.model, kin, dyn, Vector6<double>::Zero(), Eigen::VectorXd::Zero(nq), c.state.wF0, c.state.wFm, bias0, biasm);
    Eigen::VectorXd rhs(6 + nq);
    rhs << c.state.tau0 - bias0, c.state.taum - biasm;
    const Eigen::VectorXd udot = inverse_of_H(c.model, kin) * rhs;
    Vector6<double> u0dot = Vector6<double>::Zero();
    Eigen::VectorXd umdot;
    ASSERT_TRUE(forward_dynamics(c.model, kin, dyn, c.state.tau0, c.state.taum, c.state.wF0, c.state.wFm, u0dot, umdot))
        << c.label;
    Eigen::VectorXd fd(6 + nq);
    fd << u0dot, umdot;
    SPART_EXPECT_NEAR_REL(udot, fd, kSolveRel, c.label);
  }
}

/// The fixed-size H^-1 (loops bounded at compile time) against the runtime-sized one.
template <int N, int NB>
void expect_fixed_size_matches(const ModelXd& model, const State& s, const std::string& label) {
  const auto fixed = resize_model<N, NB>(model);
  ASSERT_TRUE(fixed.ok()) << label;
  KinematicsData<double, N, NB> kin;
  DynamicsData<double, N, NB> dyn;
  InverseInertiaData<double, N, NB> work;
  update_kinematics(fixed.value, kin, s.R0, s.r0, VectorN<double, N>(s.qm), s.u0, VectorN<double, N>(s.um));
  JointSpaceMatrix<double, N> Hinv;
  EXPECT_TRUE(inverse_generalized_inertia(fixed.value, kin, dyn, work, Hinv)) << label;
  // the same operations in the same order (measured: equal to the bit), up to how Eigen may
  // vectorize the fixed-size products
  SPART_EXPECT_NEAR_REL(Hinv, inverse_of_H(model, Motion{model, s}.now()), 1e-13, label);
}

TEST(InverseInertia, FixedSizeEqualsRuntimeSized) {
  std::mt19937 rng(12);
  for (const auto& t : topologies()) {
    const ModelXd m = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    const State s = random_state(rng, m.num_coordinates(), m.num_links());
    const std::string name = t.name;
    if (name == "serial7") expect_fixed_size_matches<7, 7>(m, s, name);
    if (name == "branched_mid_arm") expect_fixed_size_matches<8, 8>(m, s, name);
    if (name == "serial_with_fixed_joints") expect_fixed_size_matches<4, 6>(m, s, name);
  }
}

TEST(InverseInertia, CoordinatesOutOfBodyOrder) {
  // Coordinates numbered against the body order take the column-by-column route: serial7 and
  // a tree numbered backwards give H^-1 H = 1 and the same H^-1 as body order, permuted.
  std::mt19937 rng(21);
  for (const std::vector<int>& parents : {std::vector<int>{0, 1, 2, 3, 4, 5, 6}, std::vector<int>{0, 1, 2, 3, 2, 5, 6, 3}}) {
    const ModelXd forward = random_tree(parents, rng);
    ModelXd backward = forward;
    const int nq = forward.num_coordinates();
    for (int i = 1; i <= backward.num_links(); ++i) backward.edit_body(i).coordinate = nq - 1 - forward.body(i).coordinate;
    ASSERT_TRUE(validate(backward, ValidationOptions{true}).ok());  // the strict check, as random_tree builds
    const State s = random_state(rng, nq, forward.num_links());
    State s_backward = s;
    s_backward.qm = s.qm.reverse();
    s_backward.um = s.um.reverse();
    const Data kin = Motion{backward, s_backward}.now();
    const Eigen::MatrixXd Hinv = inverse_of_H(backward, kin);
    EXPECT_LT(max_abs(Hinv * recursive_H(backward, kin) - Eigen::MatrixXd::Identity(6 + nq, 6 + nq)), kSolveRel);
    EXPECT_TRUE(Hinv == Hinv.transpose());
    Eigen::PermutationMatrix<Eigen::Dynamic> reverse(6 + nq);
    for (int i = 0; i < 6 + nq; ++i) reverse.indices()(i) = i < 6 ? i : 6 + nq - 1 - (i - 6);
    const Eigen::MatrixXd in_body_order = inverse_of_H(forward, Motion{forward, s}.now());
    SPART_EXPECT_NEAR_REL(Hinv, reverse.transpose() * in_body_order * reverse, kSolveRel, "numbered backwards");
  }
}

TEST(InverseInertia, JointThatMovesNoInertiaIsReported) {
  // The tip link of a serial arm without mass or inertia: its joint moves nothing, H is
  // singular, and the pivot of that joint is 0.
  std::mt19937 rng(5);
  ModelXd m = random_tree({0, 1, 2, 3}, rng, JointMix::revolute);
  m.edit_body(4).mass = 0.0;
  m.edit_body(4).inertia.setZero();
  const State s = random_state(rng, m.num_coordinates(), m.num_links());
  bool ok = true;
  inverse_of_H(m, Motion{m, s}.now(), &ok);
  EXPECT_FALSE(ok);
  // and a non-finite configuration gives false, not a number that looks right
  const ModelXd sound = random_tree({0, 1, 2, 3}, rng, JointMix::revolute);
  State bad = random_state(rng, sound.num_coordinates(), sound.num_links());
  bad.qm(1) = std::numeric_limits<double>::quiet_NaN();
  ok = true;
  inverse_of_H(sound, Motion{sound, bad}.now(), &ok);
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace spart::test::inverse_inertia
