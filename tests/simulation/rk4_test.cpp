// The plant integrator is fourth order in every part of the state, the attitude included:
// halving the step divides the error by 2^4 = 16. A tumbling 7-joint arm, 1 s, against a
// reference run with a step 16 times smaller.
#include "../support/random_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace spart::test::rk4 {  // named: the file shares a unity build with others
namespace {

constexpr int kN = 7;
using Plant = FloatingBasePlant<double, kN>;
using State = Plant::State;

State run(const Model<double, kN>& model, const State& start, double h, double duration) {
  Plant plant(model);
  Plant::Forces forces;
  forces.joints << 0.5, -0.3, 0.2, 0.1, -0.1, 0.05, 0.02;  // held: internal torques
  State x = start;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(plant.step(model, x, h, forces));
  return x;
}

/// Errors of x against the reference: attitude (angle between the two, rad), the rest (max abs).
std::pair<double, double> errors(const State& x, const State& ref) {
  const double attitude = x.base_attitude.angularDistance(ref.base_attitude);
  const double rest = std::max({(x.base_position - ref.base_position).cwiseAbs().maxCoeff(),
                                (x.joint_positions - ref.joint_positions).cwiseAbs().maxCoeff(),
                                (x.base_velocity - ref.base_velocity).cwiseAbs().maxCoeff(),
                                (x.joint_rates - ref.joint_rates).cwiseAbs().maxCoeff()});
  return {attitude, rest};
}

TEST(RungeKutta4, FourthOrderInAttitudeAndState) {
  std::mt19937 rng(41);
  const auto built = resize_model<kN, kN>(random_tree({0, 1, 2, 3, 4, 5, 6}, rng, JointMix::revolute));
  ASSERT_TRUE(built.ok());
  State start;
  start.base_attitude = Eigen::Quaterniond(random_rotation(rng));
  start.joint_positions.setConstant(0.4);
  start.joint_rates << 1.0, -0.8, 0.6, 0.9, -1.1, 0.7, 0.5;
  start.base_velocity << 0.8, -0.6, 1.2, 0.1, 0.0, -0.1;  // a fast spin: the attitude matters
  const double T = 1.0, h = 0.02;
  const State ref = run(built.value, start, h / 16, T);
  const auto e1 = errors(run(built.value, start, h, T), ref);
  const auto e2 = errors(run(built.value, start, h / 2, T), ref);
  const double ratio_attitude = e1.first / e2.first, ratio_rest = e1.second / e2.second;
  std::printf("h %.3f: attitude %.2e rad, state %.2e; h/2: %.2e, %.2e; ratios %.1f %.1f\n", h, e1.first,
              e1.second, e2.first, e2.second, ratio_attitude, ratio_rest);
  // A fourth-order method gives 16 (the reference's own error, 16^-4 of e1, is negligible).
  // Measured: 14.8 (attitude) and 14.1 (rest); with h = 0.02 on this fast spin the errors are not
  // yet fully asymptotic. Tried: taking the quaternion's rate at the step's start for every
  // stage gives 4.1 and a 30x larger attitude error: the bounds catch it.
  EXPECT_GT(ratio_attitude, 12.0);
  EXPECT_LT(ratio_attitude, 20.0);
  EXPECT_GT(ratio_rest, 12.0);
  EXPECT_LT(ratio_rest, 20.0);
  EXPECT_GT(e1.first, 1e-12);  // well above round-off, so the ratios mean something
}

}  // namespace
}  // namespace spart::test::rk4
