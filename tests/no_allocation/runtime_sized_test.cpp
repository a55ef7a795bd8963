// No heap use in any call on runtime-sized models (Eigen::Dynamic), once the model and the
// workspaces are built.
#include "checks.hpp"

#include <random>
#include <vector>

namespace spart::test {
namespace {

TEST(NoAllocation, RuntimeSizedModelAllocatesOnlyWhenBuilt) {
  std::mt19937 rng(6);
  const ModelXd model = random_tree({0, 1, 2, 3, 2, 5, 6, 3}, rng);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.num_coordinates(), 0.3);
  EXPECT_EQ(run_kinematics(model, q, q, q), 0);
  EXPECT_EQ(run_dynamics(model, q, q, q), 0);
}

TEST(NoAllocation, RuntimeSizedArmsOnTheBase) {  // H's entries arm by arm (runs_from_base)
  std::mt19937 rng(7);
  const ModelXd model = random_tree({0, 1, 2, 0, 4, 5}, rng);
  ASSERT_EQ(detail::coordinate_layout(model), detail::CoordinateLayout::runs_from_base);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.num_coordinates(), 0.3);
  EXPECT_EQ(run_kinematics(model, q, q, q), 0);
  EXPECT_EQ(run_dynamics(model, q, q, q), 0);
}

TEST(NoAllocation, RuntimeSizedLongChainDynamics) {  // H of 46 x 46: Eigen's blocked Cholesky
  std::mt19937 rng(8);
  std::vector<int> parents(40);
  for (int i = 0; i < 40; ++i) parents[static_cast<std::size_t>(i)] = i;
  const ModelXd model = random_tree(parents, rng);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.num_coordinates(), 0.05);
  EXPECT_EQ(run_dynamics(model, q, q, q), 0);
}

}  // namespace
}  // namespace spart::test
