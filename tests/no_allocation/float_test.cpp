// No heap use in any call, the float instantiation (single-precision FPU targets).
#include "checks.hpp"

namespace spart::test {
namespace {

TEST(NoAllocation, FixedSizeNpsArmFloat) {
  const auto arm = nps_arm<float>();
  const Eigen::Vector4f q(0.1f, 0.2f, 0.3f, 0.4f);
  EXPECT_EQ(run_kinematics(arm.model, q, q, q), 0);
  EXPECT_EQ(run_dynamics(arm.model, q, q, q), 0);
}

}  // namespace
}  // namespace spart::test
