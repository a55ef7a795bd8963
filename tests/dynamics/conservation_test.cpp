// Physics: with no joint forces and no external wrenches the free-floating system conserves
// its linear momentum, its angular momentum (about the inertial origin and about its CoM) and
// its kinetic energy. 10 s of a 7-joint arm tumbling on a spacecraft, integrated by the
// library's FloatingBasePlant (fixed-step RK4, base attitude as a unit quaternion renormalized
// at every stage, accelerations from the O(n) forward dynamics).
#include "../support/random_models.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdio>

namespace spart::test::conservation {  // named: the file shares a unity build with others
namespace {

constexpr int kN = 7;
using ArmModel = Model<double, kN, kN>;
using Vq = VectorN<double, kN>;

using Plant = FloatingBasePlant<double, kN, kN>;
using State = Plant::State;

struct Invariants {
  Eigen::Vector3d linear, angular_origin, angular_com;
  double energy;
};

Invariants invariants(const ArmModel& model, Plant& plant, const State& x) {
  plant.update(model, x);
  const auto& kin = plant.kinematics();
  const Eigen::Vector3d com = center_of_mass(model, kin);
  return {linear_momentum(model, kin), angular_momentum(model, kin, Eigen::Vector3d::Zero()),
          angular_momentum(model, kin, com), kinetic_energy(model, kin)};
}

TEST(FreeFloatingConservation, SevenJointArmTumblingTenSeconds) {
  std::mt19937 rng(2026);
  const auto built = resize_model<kN, kN>(random_tree({0, 1, 2, 3, 4, 5, 6}, rng, JointMix::revolute));
  ASSERT_TRUE(built.ok());
  const ArmModel& model = built.value;
  Plant plant(model);
  const Plant::Forces none;  // free floating: no joint forces, no wrenches
  State x;
  x.base_attitude = Eigen::Quaterniond(random_rotation(rng));
  x.base_position = Eigen::Vector3d(0.3, -0.2, 0.1);
  x.joint_positions = Vq::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
  x.joint_rates = Vq::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
  x.base_velocity << 0.3, -0.2, 0.25, 0.05, -0.02, 0.01;
  const Invariants start = invariants(model, plant, x);
  const Vq q_start = x.joint_positions;

  const double h = 0.002;  // 5000 steps
  bool ok = true;
  double drift_linear = 0, drift_origin = 0, drift_com = 0, drift_energy = 0, quat_norm = 0;
  for (int step = 0; step < 5000; ++step) {
    ok = plant.step(model, x, h, none) && ok;
    const Invariants now = invariants(model, plant, x);
    drift_linear = std::max(drift_linear, (now.linear - start.linear).norm() / start.linear.norm());
    drift_origin = std::max(drift_origin, (now.angular_origin - start.angular_origin).norm() / start.angular_origin.norm());
    drift_com = std::max(drift_com, (now.angular_com - start.angular_com).norm() / start.angular_com.norm());
    drift_energy = std::max(drift_energy, std::abs(now.energy - start.energy) / start.energy);
    quat_norm = std::max(quat_norm, std::abs(x.base_attitude.norm() - 1));
  }
  ASSERT_TRUE(ok);
  // The arm really tumbles: the joints travel well over a radian.
  EXPECT_GT((x.joint_positions - q_start).cwiseAbs().maxCoeff(), 1.0);
  std::printf("10 s, h = %g: relative drift  linear %.2e  angular(origin) %.2e  angular(CoM) %.2e  energy %.2e\n", h,
              drift_linear, drift_origin, drift_com, drift_energy);
  // RK4's global error is O(h^4): with rates ~1 rad/s and h = 2 ms, ~(1e-3)^4 x 10 s x the
  // rates' scale ~ 1e-11 relative. Measured (this seed): every invariant drifts 2e-11 to 4e-11
  // relative over the 10 s (none is linear in the integrated state, so RK4 does not keep any
  // exactly). Asserted: 1e-9, ~30x above. Tried: dropping the gyroscopic term omega x I omega
  // from forward dynamics makes the angular momentum drift by 1e-2.
  EXPECT_LT(drift_linear, 1e-9);
  EXPECT_LT(drift_origin, 1e-9);
  EXPECT_LT(drift_com, 1e-9);
  EXPECT_LT(drift_energy, 1e-9);
  EXPECT_LT(quat_norm, 1e-15);
}

}  // namespace
}  // namespace spart::test::conservation
