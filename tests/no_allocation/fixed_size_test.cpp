// No heap use in any call, fixed-size models in double: the NPS arm, a tree with fixed joints,
// and a 7-joint arm (from n = 7 the plant step's linearization takes dense_product's columns).
#include "checks.hpp"

#include <random>

namespace spart::test {
namespace {

TEST(NoAllocation, FixedSizeNpsArm) {
  const auto arm = nps_arm();
  const Eigen::Vector4d q(0.1, 0.2, 0.3, 0.4);
  EXPECT_EQ(run_kinematics(arm.model, q, q, q), 0);
  EXPECT_EQ(run_dynamics(arm.model, q, q, q), 0);
}

TEST(NoAllocation, FixedSizeTreeWithFixedJoints) {
  std::mt19937 rng(5);
  const auto fixed = resize_model<5, 7>(random_tree({0, 1, 2, 3, 4, 2, 6}, rng, JointMix::mixed, {1, 5}));
  ASSERT_TRUE(fixed.ok());
  const Eigen::Matrix<double, 5, 1> q = Eigen::Matrix<double, 5, 1>::Constant(0.3);
  EXPECT_EQ(run_kinematics(fixed.value, q, q, q), 0);
  EXPECT_EQ(run_dynamics(fixed.value, q, q, q), 0);
}

TEST(NoAllocation, FixedSizeSerial7) {
  std::mt19937 rng(7);
  const auto serial = resize_model<7, 7>(random_tree({0, 1, 2, 3, 4, 5, 6}, rng));
  ASSERT_TRUE(serial.ok());
  const Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Constant(0.3);
  EXPECT_EQ(run_kinematics(serial.value, q, q, q), 0);
  EXPECT_EQ(run_dynamics(serial.value, q, q, q), 0);
}

}  // namespace
}  // namespace spart::test
