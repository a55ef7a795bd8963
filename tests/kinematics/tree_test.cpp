// A branch that starts at a link other than the base: SPART's Velocities/Accelerations take
// link i-1 as the parent of link i, which is wrong there. spart propagates from the real parent.
#include "../support/random_models.hpp"
#include "../support/reference.hpp"

namespace spart::test {
namespace {

/// SPART's rule (parent = i - 1 for every link not on the base), for contrast only.
Eigen::VectorXd twists_with_previous_link_as_parent(const ModelXd& model, const KinematicsData<double, Dynamic, Dynamic>& d,
                                                    const Eigen::VectorXd& um) {
  Eigen::VectorXd t(6 * model.num_bodies());
  t.head<6>() = d.twist[0];
  for (int i = 1; i < model.num_bodies(); ++i) {
    const int p = model.body(i).parent == 0 ? 0 : i - 1;
    const Vector6<double> tp = t.segment<6>(6 * p);
    Vector6<double> ti;
    ti << tp.head<3>(), tp.tail<3>() + tp.head<3>().cross(d.r[static_cast<std::size_t>(i)] - d.r[static_cast<std::size_t>(p)]);
    if (model.body(i).moves()) ti += joint_twist_vector(model, d, i) * um(model.body(i).coordinate);
    t.segment<6>(6 * i) = ti;
  }
  return t;
}

TEST(BranchFromNonBaseLink, TwistsFollowTheRealParent) {
  std::mt19937 rng(42);
  // Bodies 5-7 form an arm mounted on link 2; body 8 hangs on link 3.
  const ModelXd model = random_tree({0, 1, 2, 3, 2, 5, 6, 3}, rng, JointMix::revolute);
  ASSERT_TRUE(validate(model, ValidationOptions{true}).ok());  // strict mass properties
  const State s = random_state(rng, model.num_coordinates());
  KinematicsData<double, Dynamic, Dynamic> d(model);
  forward_kinematics(model, d, s.R0, s.r0, s.qm);
  velocities(model, d, s.u0, s.um);
  Eigen::MatrixXd Nm;
  natural_orthogonal_complement(model, d, Nm);
  Eigen::VectorXd u(6 + model.num_coordinates());
  u << s.u0, s.um;
  const Eigen::VectorXd reference = Nm * u;  // Jacobians walk parent[] up to the base
  Eigen::VectorXd ours(6 * model.num_bodies());
  for (int i = 0; i < model.num_bodies(); ++i) ours.segment<6>(6 * i) = d.twist[static_cast<std::size_t>(i)];
  SPART_EXPECT_NEAR_REL(ours, reference, 1e-13, "twists on the branched tree");
  // The topology really exercises the case: the i-1 rule is off by O(1) on bodies 5 and 8.
  const Eigen::VectorXd wrong = twists_with_previous_link_as_parent(model, d, s.um);
  EXPECT_GT((wrong - reference).segment<6>(6 * 5).norm(), 1e-2);
  EXPECT_GT((wrong - reference).segment<6>(6 * 8).norm(), 1e-2);
  // Bodies before the branch are unaffected by either rule.
  EXPECT_LT((wrong - reference).head(6 * 5).norm(), 1e-12);
}

TEST(BranchFromNonBaseLink, FixedAndRuntimeSizedModelsAgreeBitForBit) {
  std::mt19937 rng(3);
  const ModelXd model = random_tree({0, 1, 2, 3, 2, 5, 6, 3}, rng, JointMix::mixed);
  const auto fixed = resize_model<8, 8>(model);
  ASSERT_TRUE(fixed.ok());
  const State s = random_state(rng, 8);
  KinematicsData<double, Dynamic, Dynamic> dd(model);
  KinematicsData<double, 8, 8> df;
  forward_kinematics(model, dd, s.R0, s.r0, s.qm);
  forward_kinematics(fixed.value, df, s.R0, s.r0, Eigen::Matrix<double, 8, 1>(s.qm));
  velocities(model, dd, s.u0, s.um);
  velocities(fixed.value, df, s.u0, Eigen::Matrix<double, 8, 1>(s.um));
  accelerations(model, dd, s.u0dot, s.umdot);
  accelerations(fixed.value, df, s.u0dot, Eigen::Matrix<double, 8, 1>(s.umdot));
  for (std::size_t i = 0; i < 9; ++i) {
    // Same operations in the same order on 3-vectors: equal to the last bit.
    EXPECT_EQ(dd.r[i], df.r[i]) << i;
    EXPECT_EQ(dd.twist[i], df.twist[i]) << i;
    EXPECT_EQ(dd.twist_rate[i], df.twist_rate[i]) << i;
  }
}

}  // namespace
}  // namespace spart::test
