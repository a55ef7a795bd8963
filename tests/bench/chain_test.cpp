// The benchmark's chains (src/bench/include/spart/bench/chain.hpp, docs/performance.md): valid
// models with the stated masses and geometry, the same at fixed and runtime sizes.
#include "spart/bench/chain.hpp"
#include "spart/spart.hpp"

#include <gtest/gtest.h>

namespace spart::test::bench_chain {  // named: the file shares a unity build with others
namespace {

TEST(BenchChain, StatedMassesAndGeometry) {
  const auto chain = spart::bench::chain_model<double, 7>();
  ASSERT_TRUE(validate(chain, ValidationOptions{true}).ok());  // physical mass properties
  EXPECT_DOUBLE_EQ(chain.total_mass(), 100.0 + 7 * 10.0);
  EXPECT_NEAR(chain.base().inertia(0, 0), 100.0 / 6.0, 1e-12);  // a 1 m cube
  // Stretched out (q = 0): the tip of link 7 is 0.5 + 7 * 0.4 m from the base CoM along x; the
  // axes alternate z, y, z, ... in the inertial frame.
  KinematicsData<double, 7> kin;
  forward_kinematics(chain, kin, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), VectorN<double, 7>::Zero());
  const Eigen::Vector3d tip = kin.r[7] + kin.R[7] * Eigen::Vector3d(0.2, 0, 0);
  EXPECT_LT((tip - Eigen::Vector3d(3.3, 0, 0)).norm(), 1e-14);
  for (int i = 1; i <= 7; ++i) {
    const Eigen::Vector3d expected = i % 2 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    EXPECT_LT((kin.axis[static_cast<std::size_t>(i)] - expected).norm(), 1e-15) << i;
  }
  const auto dynamic = spart::bench::chain_model<double, Dynamic>(7);
  ASSERT_EQ(dynamic.num_coordinates(), 7);
  for (int i = 0; i <= 7; ++i) {
    EXPECT_EQ(dynamic.body(i).parent, chain.body(i).parent);
    EXPECT_EQ(dynamic.body(i).R_joint, chain.body(i).R_joint);
    EXPECT_EQ(dynamic.body(i).p_joint, chain.body(i).p_joint);
    EXPECT_EQ(dynamic.body(i).inertia, chain.body(i).inertia);
  }
}

}  // namespace
}  // namespace spart::test::bench_chain
