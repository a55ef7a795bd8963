// spart/simulation/floating_base_plant.hpp - a simulated spacecraft-manipulator system: the
// O(n) forward dynamics integrated by fixed-step RK4 (what a controller is tested against).
#pragma once

#include "spart/dynamics/forward_dynamics.hpp"
#include "spart/kinematics/update_kinematics.hpp"
#include "spart/simulation/rk4.hpp"
#include "spart/so3.hpp"

namespace spart {

/// Everything that drives the plant: base generalized force tau0 = [torque (base frame); force],
/// joint forces taum, and external wrenches [torque; force] at the base's and each link's CoM
/// (one column per link, fixed-joint links included). The frames say where tau0's force and the
/// wrenches are fixed: inertial (the default) or in their bodies, turning with them (a
/// spacecraft's thrusters). Zero by default; for a Dynamic model build it from the model (the
/// default one is empty).
template <class Scalar, int N, int NB = N>
struct GeneralizedForces {
  Vector6<Scalar> base = Vector6<Scalar>::Zero();
  VectorN<Scalar, N> joints = detail::default_vector<Scalar, N>(Scalar(0));
  Vector6<Scalar> base_wrench = Vector6<Scalar>::Zero();
  Matrix6N<Scalar, NB> link_wrenches = default_wrenches();
  ForceFrames frames{};

  GeneralizedForces() = default;
  explicit GeneralizedForces(const Model<Scalar, N, NB>& model)
      : joints(VectorN<Scalar, N>::Zero(model.num_coordinates())),
        link_wrenches(Matrix6N<Scalar, NB>::Zero(6, model.num_links())) {}

 private:
  static Matrix6N<Scalar, NB> default_wrenches() {
    if constexpr (NB == Dynamic) return Matrix6N<Scalar, NB>();
    else return Matrix6N<Scalar, NB>::Zero();
  }
};

/// H u' + C u = tau + N^T w integrated in time: u' from forward_dynamics (O(n)), the
/// configuration from u (attitude as a unit quaternion, see RungeKutta4). Build once from the
/// model; step() allocates nothing. step() returns false when forward dynamics failed at any
/// stage (a joint that moves no inertia, or a non-finite state or force): the state is then
/// unreliable (NaN), and the caller decides what to do (stop the run, report it). States and
/// forces must be sized for the model (FloatingBaseState(n), GeneralizedForces(model) when
/// Dynamic; checked in debug builds).
template <class Scalar, int N, int NB = N>
class FloatingBasePlant {
 public:
  using State = FloatingBaseState<Scalar, N>;
  using Rate = FloatingBaseRate<Scalar, N>;
  using Forces = GeneralizedForces<Scalar, N, NB>;

  explicit FloatingBasePlant(const Model<Scalar, N, NB>& model)
      : kin_(model), dyn_(model), rk4_(model.num_coordinates()), rate_(model.num_coordinates()) {}

  /// One step of length h with the forces held over it (zero-order hold, as a digital
  /// controller applies them).
  bool step(const Model<Scalar, N, NB>& model, State& x, Scalar h, const Forces& forces) noexcept {
    bool ok = true;
    rk4_.step(x, Scalar(0), h, [&](const State& s, Scalar, Rate& r) { ok = rate(model, s, forces, r) && ok; });
    return ok;
  }

  /// One semi-implicit (symplectic) Euler step of length h with the forces held, as MPC codes
  /// discretize: u+ = u + h FD(x), then r0+ = r0 + h r0dot+, qm+ = qm + h um+ and the attitude
  /// turned by h w0+ in the base frame (R0+ = R0 exp([h w0+ x])). First order; one forward
  /// dynamics per step. Returns false as step() does.
  bool step_semi_implicit_euler(const Model<Scalar, N, NB>& model, State& x, Scalar h, const Forces& forces) noexcept {
    x.base_attitude.normalize();  // as RungeKutta4::step: the dynamics see a rotation
    const bool ok = rate(model, x, forces, rate_);
    semi_implicit_euler_update(x, rate_, h);
    return ok;
  }

  /// Semi-implicit Euler's update of x by h given the rate r at x: u first, then the
  /// configuration with the new u (step_semi_implicit_euler's last part, and its linearization's).
  static void semi_implicit_euler_update(State& x, const Rate& r, Scalar h) noexcept {
    x.base_velocity += h * r.base_acceleration;
    x.joint_rates += h * r.joint_accelerations;
    x.base_position += h * x.base_velocity.template tail<3>();
    x.joint_positions += h * x.joint_rates;
    x.base_attitude = x.base_attitude * rotation_quaternion(Vector3<Scalar>(h * x.base_velocity.template head<3>()));
  }

  /// One step with the forces recomputed at every RK4 stage (continuous-time control):
  /// forces(kin, dyn, state, t, Forces&) sees the kinematics of the stage's state
  /// (update_kinematics done) and may use kin and dyn for its own calls; the plant recomputes
  /// the kinematics afterwards. The Forces it is handed hold the previous stage's values.
  /// force_function must not throw (step() is noexcept).
  template <class ForceFunction>
  bool step(const Model<Scalar, N, NB>& model, State& x, Scalar t, Scalar h, Forces& forces,
            ForceFunction&& force_function) noexcept {
    bool ok = true;
    rk4_.step(x, t, h, [&](const State& s, Scalar ts, Rate& r) {
      update(model, s);
      force_function(kin_, dyn_, s, ts, forces);
      ok = rate(model, s, forces, r) && ok;
    });
    return ok;
  }

  /// The time derivative of x under the forces (one forward-dynamics evaluation).
  bool rate(const Model<Scalar, N, NB>& model, const State& x, const Forces& forces, Rate& r) noexcept {
    eigen_assert(forces.joints.size() == model.num_coordinates() && forces.link_wrenches.cols() == model.num_links());
    update(model, x);
    r.base_velocity = x.base_velocity;
    r.joint_rates = x.joint_rates;
    return forward_dynamics(model, kin_, dyn_, forces.frames, forces.base, forces.joints, forces.base_wrench,
                            forces.link_wrenches, r.base_acceleration, r.joint_accelerations);
  }

  /// Kinematics of x (poses, inertias, twists) into kinematics(): read the end-effector, the
  /// momentum, ... of the state after a step.
  void update(const Model<Scalar, N, NB>& model, const State& x) noexcept {
    update_kinematics(model, kin_, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                      x.joint_rates);
  }

  const KinematicsData<Scalar, N, NB>& kinematics() const noexcept { return kin_; }
  KinematicsData<Scalar, N, NB>& kinematics() noexcept { return kin_; }
  DynamicsData<Scalar, N, NB>& dynamics() noexcept { return dyn_; }

 private:
  KinematicsData<Scalar, N, NB> kin_;
  DynamicsData<Scalar, N, NB> dyn_;
  RungeKutta4<Scalar, N> rk4_;
  Rate rate_;
};

}  // namespace spart
