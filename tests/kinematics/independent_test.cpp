// Kinematics by independent routes, on random trees (serial, branched at the base,
// branched mid-arm, prismatic and fixed joints) and on SPART's reference models:
// twists = N u, twist rates = N udot + Ndot u, and Jacobians, Ndot, Jdot and twist rates
// against central finite differences along the motion.
#include "../support/motion.hpp"
#include "../support/random_models.hpp"
#include "../support/reference.hpp"

namespace spart::test {
namespace {

// Central differences with h = 1e-5 on quantities of order 1-10: truncation h^2/6 |f'''|
// and round-off eps |f| / h (~2e-11 |f|). Measured worst case on these models and seeds:
// 1.7e-10 relative to the largest entry; 1e-8 leaves a factor 60 for other compilers while
// any wrong term (a missing velocity product is O(1e-1) relative) still fails.
constexpr double kH = 1e-5;
constexpr double kFdRel = 1e-8;
// Exact identities evaluated in two different orders: round-off only (measured < 1e-15).
constexpr double kExactRel = 1e-13;

void check_all_routes(const ModelXd& model, std::mt19937& rng, const std::string& label) {
  ASSERT_TRUE(validate(model, ValidationOptions{false}).ok()) << label;
  const int nq = model.num_coordinates(), nb = model.num_bodies();
  Motion m{model, random_state(rng, nq)};
  const Data d = m.now();
  Data plus(model), minus(model);
  m.at(kH, plus);
  m.at(-kH, minus);

  // twists = N u; twist rates = N udot + Ndot u (Eq. 16, 24)
  Eigen::MatrixXd Nm, Nd, Nplus, Nminus;
  natural_orthogonal_complement(model, d, Nm);
  natural_orthogonal_complement_derivative(model, d, Nd);
  SPART_EXPECT_NEAR_REL(stacked(d.twist), Nm * m.qdot(), kExactRel, label + ": twists = N u");
  SPART_EXPECT_NEAR_REL(stacked(d.twist_rate), Nm * m.qddot() + Nd * m.qdot(), kExactRel,
                        label + ": twist rates = N udot + Ndot u");

  // Ndot against dN/dt
  natural_orthogonal_complement(model, plus, Nplus);
  natural_orthogonal_complement(model, minus, Nminus);
  SPART_EXPECT_NEAR_REL(Nd, (Nplus - Nminus) / (2 * kH), kFdRel, label + ": Ndot vs finite difference");

  // twist rates against d(twist)/dt
  SPART_EXPECT_NEAR_REL(stacked(d.twist_rate), (stacked(plus.twist) - stacked(minus.twist)) / (2 * kH), kFdRel,
                        label + ": twist rates vs finite difference");

  // Jacobian and its derivative of a point off the CoM on every body
  for (int i = 0; i < nb; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d local(0.3, -0.2, 0.15);
    const Eigen::Vector3d p = point_on_body(d, i, local);
    Matrix6<double> J0, J0d, J0p, J0m;
    Eigen::Matrix<double, 6, Dynamic> Jm, Jmd, Jmp, Jmm;
    jacobian(model, d, i, p, J0, Jm);
    jacobian_derivative(model, d, i, p, J0d, Jmd);
    Vector6<double> fd;
    fd.head<3>() = rotation_vector(plus.R[k] * minus.R[k].transpose()) / (2 * kH);
    fd.tail<3>() = (point_on_body(plus, i, local) - point_on_body(minus, i, local)) / (2 * kH);
    const std::string where = label + " body " + std::to_string(i);
    SPART_EXPECT_NEAR_REL(J0 * m.s.u0 + Jm * m.s.um, fd, kFdRel, where + ": J u vs finite difference");
    jacobian(model, plus, i, point_on_body(plus, i, local), J0p, Jmp);
    jacobian(model, minus, i, point_on_body(minus, i, local), J0m, Jmm);
    SPART_EXPECT_NEAR_REL(J0d, (J0p - J0m) / (2 * kH), kFdRel, where + ": J0dot vs finite difference");
    SPART_EXPECT_NEAR_REL(Jmd, (Jmp - Jmm) / (2 * kH), kFdRel, where + ": Jmdot vs finite difference");
    // At the CoM the Jacobian gives the body's twist.
    jacobian(model, d, i, d.r[k], J0, Jm);
    SPART_EXPECT_NEAR_REL(J0 * m.s.u0 + Jm * m.s.um, d.twist[k], kExactRel, where + ": J(CoM) u = twist");
  }
}

TEST(IndependentRoutes, RandomTrees) {
  std::mt19937 rng(20261213);
  for (const auto& t : topologies())
    for (int trial = 0; trial < 3; ++trial)
      check_all_routes(random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames), rng,
                       std::string(t.name) + " trial " + std::to_string(trial));
}

TEST(IndependentRoutes, SpartReferenceModels) {
  std::mt19937 rng(7);
  for (const auto& name : reference_names()) check_all_routes(load_reference(name).robot.model, rng, name);
}

// link_inertias (R I R^T, the upper half computed and mirrored) against Eigen's product of the
// three matrices: the same sums in another order, so round-off only (worst over 200,000 random
// rotations and inertias, full and diagonal: 5.4e-16 of the largest entry; asserted 1e-14), and
// exactly symmetric. A swapped index or an entry left unmirrored is an O(1) error.
void check_link_inertias(const ModelXd& model, std::mt19937& rng, const std::string& label) {
  const State s = random_state(rng, model.num_coordinates());
  KinematicsData<double, Dynamic, Dynamic> kin(model);
  forward_kinematics(model, kin, s.R0, s.r0, s.qm);
  link_inertias(model, kin);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Matrix3d expected = kin.R[k] * model.body(i).inertia * kin.R[k].transpose();
    const std::string where = label + " body " + std::to_string(i);
    SPART_EXPECT_NEAR_REL(kin.inertia[k], expected, 1e-14, where + ": R I R^T");
    EXPECT_TRUE(kin.inertia[k] == kin.inertia[k].transpose()) << where << ": exactly symmetric";
  }
}

TEST(IndependentRoutes, LinkInertiasAreRotatedAndExactlySymmetric) {
  std::mt19937 rng(20261214);
  for (const auto& t : topologies())
    check_link_inertias(random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames), rng, t.name);
  for (const auto& name : reference_names()) check_link_inertias(load_reference(name).robot.model, rng, name);
}

}  // namespace
}  // namespace spart::test
