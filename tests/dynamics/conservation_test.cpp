// Physics: with no joint forces and no external wrenches the free-floating system conserves
// its linear momentum, its angular momentum (about the inertial origin and about its CoM) and
// its kinetic energy. 10 s of a 7-joint arm tumbling on a spacecraft, integrated by fixed-step
// RK4 with the base attitude as a unit quaternion (renormalized at every stage, so R0 stays
// on SO(3)) and accelerations from the O(n) forward dynamics.
#include "../support/random_models.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdio>

namespace spart::test {
namespace {

constexpr int kN = 7;
using ArmModel = Model<double, kN, kN>;
using Vq = VectorN<double, kN>;

struct Plant {
  Eigen::Quaterniond q0;  // base attitude, base frame -> inertial
  Eigen::Vector3d r0;
  Vq qm;
  Vector6<double> u0;  // [body-frame angular rate; inertial CoM velocity]
  Vq um;
};

struct Rate {
  Eigen::Quaterniond dq0;  // coefficients of dq/dt
  Eigen::Vector3d dr0;
  Vq dqm;
  Vector6<double> du0;
  Vq dum;
};

struct Simulator {
  const ArmModel& model;
  KinematicsData<double, kN, kN> kin{model};
  DynamicsData<double, kN, kN> dyn{model};
  bool ok = true;

  void update(const Plant& x) {
    update_kinematics(model, kin, x.q0.toRotationMatrix(), x.r0, x.qm, x.u0, x.um);
  }
  Rate rate(const Plant& x) {
    update(x);
    Rate r;
    const Eigen::Quaterniond w(0.0, x.u0(0), x.u0(1), x.u0(2));
    r.dq0.coeffs() = 0.5 * (x.q0 * w).coeffs();  // q' = q (0, omega_body) / 2
    r.dr0 = x.u0.tail<3>();
    r.dqm = x.um;
    ok = forward_dynamics(model, kin, dyn, Vector6<double>::Zero(), Vq::Zero(), Vector6<double>::Zero(),
                          Matrix6N<double, kN>::Zero(), r.du0, r.dum) && ok;
    return r;
  }
  static Plant advance(const Plant& x, const Rate& r, double h) {
    Plant y;
    y.q0.coeffs() = x.q0.coeffs() + h * r.dq0.coeffs();
    y.q0.normalize();
    y.r0 = x.r0 + h * r.dr0;
    y.qm = x.qm + h * r.dqm;
    y.u0 = x.u0 + h * r.du0;
    y.um = x.um + h * r.dum;
    return y;
  }
  Plant rk4(const Plant& x, double h) {
    const Rate k1 = rate(x);
    const Rate k2 = rate(advance(x, k1, h / 2));
    const Rate k3 = rate(advance(x, k2, h / 2));
    const Rate k4 = rate(advance(x, k3, h));
    Rate sum;
    sum.dq0.coeffs() = (k1.dq0.coeffs() + 2 * k2.dq0.coeffs() + 2 * k3.dq0.coeffs() + k4.dq0.coeffs()) / 6;
    sum.dr0 = (k1.dr0 + 2 * k2.dr0 + 2 * k3.dr0 + k4.dr0) / 6;
    sum.dqm = (k1.dqm + 2 * k2.dqm + 2 * k3.dqm + k4.dqm) / 6;
    sum.du0 = (k1.du0 + 2 * k2.du0 + 2 * k3.du0 + k4.du0) / 6;
    sum.dum = (k1.dum + 2 * k2.dum + 2 * k3.dum + k4.dum) / 6;
    return advance(x, sum, h);
  }
};

struct Invariants {
  Eigen::Vector3d linear, angular_origin, angular_com;
  double energy;
};

Invariants invariants(Simulator& sim, const Plant& x) {
  sim.update(x);
  const Eigen::Vector3d com = center_of_mass(sim.model, sim.kin);
  return {linear_momentum(sim.model, sim.kin), angular_momentum(sim.model, sim.kin, Eigen::Vector3d::Zero()),
          angular_momentum(sim.model, sim.kin, com), kinetic_energy(sim.model, sim.kin)};
}

TEST(FreeFloatingConservation, SevenJointArmTumblingTenSeconds) {
  std::mt19937 rng(2026);
  const auto built = resize_model<kN, kN>(random_tree({0, 1, 2, 3, 4, 5, 6}, rng, JointMix::revolute));
  ASSERT_TRUE(built.ok());
  const ArmModel& model = built.value;
  Simulator sim{model};
  Plant x;
  x.q0 = Eigen::Quaterniond(random_rotation(rng));
  x.r0 = Eigen::Vector3d(0.3, -0.2, 0.1);
  x.qm = Vq::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
  x.um = Vq::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
  x.u0 << 0.3, -0.2, 0.25, 0.05, -0.02, 0.01;
  const Invariants start = invariants(sim, x);
  const Vq q_start = x.qm;

  const double h = 0.002;  // 5000 steps
  Invariants worst{};
  double drift_linear = 0, drift_origin = 0, drift_com = 0, drift_energy = 0, quat_norm = 0;
  for (int step = 0; step < 5000; ++step) {
    x = sim.rk4(x, h);
    const Invariants now = invariants(sim, x);
    drift_linear = std::max(drift_linear, (now.linear - start.linear).norm() / start.linear.norm());
    drift_origin = std::max(drift_origin, (now.angular_origin - start.angular_origin).norm() / start.angular_origin.norm());
    drift_com = std::max(drift_com, (now.angular_com - start.angular_com).norm() / start.angular_com.norm());
    drift_energy = std::max(drift_energy, std::abs(now.energy - start.energy) / start.energy);
    quat_norm = std::max(quat_norm, std::abs(x.q0.norm() - 1));
    worst = now;
  }
  ASSERT_TRUE(sim.ok);
  // The arm really tumbles: the joints travel well over a radian.
  EXPECT_GT((x.qm - q_start).cwiseAbs().maxCoeff(), 1.0);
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
}  // namespace spart::test
