// The control loop of the embedded images, also run on the host to give the values the
// images must reproduce. The NPS floating-simulator arm (SPART paper Table 2) on a
// free-floating base, starting at rest. Each control step (100 Hz):
//   kinematics -> the end-effector's floating-base Jacobian and resolved motion-rate towards
//   a point moving on a straight line (planar x, y) -> computed-torque joint torques for the
//   floating base -> 10 plant steps of 1 ms (RK4 on the O(n) forward dynamics).
// ArmController and ArmPlant are the two sides, which the FreeRTOS images run as separate tasks
// (examples/freertos); ControlLoop runs them one after the other.
// Fixed sizes, noexcept, no allocation: what a flight controller runs.
#pragma once

#include "rejoin.hpp"

#include <spart/spart.hpp>

namespace spart::embedded {

template <class Scalar>
struct LoopReport {
  bool ok = true;                     ///< every controller and plant call succeeded
  int steps = 0;                      ///< control steps run
  Scalar max_path_error = Scalar(0);  ///< m, |end-effector - reference| over the control steps
};

/// What the loop does on a given arm: where it starts, which rows of the end-effector's twist it
/// controls and where the reference point goes.
template <class Scalar, int N>
struct LoopSetup {
  DhModel<Scalar, N, N> arm;
  VectorN<Scalar, N> initial_joints = VectorN<Scalar, N>::Zero();
  Vector6<Scalar> task_rows = Vector6<Scalar>::Ones();  ///< [omega; v] rows controlled
  Vector3<Scalar> offset = Vector3<Scalar>::Zero();     ///< path of the reference point (m)
};

/// The flight computer's side of the loop: from a measured state to joint torques.
/// sense() computes the kinematics and velocities of the measured state; control() then finds
/// the end-effector's floating-base Jacobian, resolved motion-rate towards a point moving on a
/// straight line (minimum-jerk timing), and computed-torque joint torques for the floating base.
template <class Scalar, int N>
class ArmController {
 public:
  static constexpr Scalar path_time() { return Scalar(2); }

  /// Starts at rest in the setup's initial joint angles (the reference line starts at the
  /// end-effector's position there).
  explicit ArmController(const LoopSetup<Scalar, N>& setup)
      : arm_(setup.arm), offset_(setup.offset), rows_(setup.task_rows.template tail<3>()), kin_(arm_.model),
        dyn_(arm_.model),
        rates_(arm_.model, rates_options(arm_, setup.task_rows)), torques_(arm_.model, torque_options()),
        q_ref_(setup.initial_joints) {
    sense(initial_state(setup));
    start_ = end_effector();
  }

  static FloatingBaseState<Scalar, N> initial_state(const LoopSetup<Scalar, N>& setup) noexcept {
    FloatingBaseState<Scalar, N> x{};
    x.joint_positions = setup.initial_joints;
    return x;
  }

  /// The kinematics and velocities of a measured state: the start of every control step.
  void sense(const FloatingBaseState<Scalar, N>& x) noexcept {
    update_kinematics(arm_.model, kin_, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                      x.joint_rates);
    joints_ = x.joint_positions;
  }

  /// The torques at time t (s since the start) on the kinematics of sense(); the joint
  /// reference advances by dt (s, the time since the previous control step). False when the
  /// rate or torque solve failed (the torques are then not to be applied): the joint reference
  /// then keeps its last value, so that a step on a non-finite state does not poison the steps
  /// after it.
  bool control(Scalar t, Scalar dt) noexcept {
    Vector3<Scalar> reference, velocity;
    task(t, reference, velocity);
    const Vector3<Scalar> p = end_effector();
    path_error_ = (p - reference).norm();
    if (path_error_ > max_path_error_) max_path_error_ = path_error_;
    if (rejoin_.active(t)) rejoin_.add(t, reference, velocity);

    Vector6<Scalar> twist = Vector6<Scalar>::Zero();
    twist.template tail<3>() = velocity + Scalar(5) * (reference - p);
    const Vector6<Scalar> momentum = Vector6<Scalar>::Zero();  // starts at rest, no external force
    const VectorN<Scalar, N>& qdot_ref = rates_(arm_.model, kin_, dyn_, twist, momentum);
    if (!rates_.ok() || !qdot_ref.allFinite()) return false;
    // After a restart the joint reference takes over from the held torques: the measured joint
    // angles, offset so that the computed torque's acceleration command,
    // K_d (qdot_ref - qdot) + K_p (q_ref - q), is the acceleration the held torques give.
    VectorN<Scalar, N> q_from = q_ref_;
    if (restarting_) q_from = joints_ + (held_acceleration_ - damping() * (qdot_ref - kin_.joint_rates)) / stiffness();
    const VectorN<Scalar, N> q_ref = q_from + dt * qdot_ref;
    const VectorN<Scalar, N> zero = VectorN<Scalar, N>::Zero();
    const Matrix6N<Scalar, N> no_wrenches = Matrix6N<Scalar, N>::Zero();
    if (!torques_(arm_.model, kin_, dyn_, joints_, q_ref, qdot_ref, zero, Vector6<Scalar>::Zero(), no_wrenches))
      return false;
    q_ref_ = q_ref;
    restarting_ = false;
    return true;
  }

  /// The largest acceleration (m/s^2) the rejoining adds to the task's reference point.
  static constexpr Scalar rejoin_acceleration() { return Scalar(0.3); }
  /// The shortest rejoining window (s).
  static constexpr Scalar shortest_rejoin() { return Scalar(0.3); }

  /// Restarts from the state of the last sense(), at time t (s), after a period in which the
  /// controller's torques were not applied (the drives held `held`, N m, e.g. their safe
  /// command at the measured rates): the reference the controller integrated no longer
  /// describes the arm, and tracking it would start with a jump in torque. The next successful
  /// control() takes over bumplessly:
  ///  - its torques are `held` (up to rounding): the joint reference restarts from the measured
  ///    joint angles, offset by what the joint-space PD needs for the acceleration `held` gives
  ///    (forward dynamics, whose inverse dynamics are `held`); the offset then decays with the
  ///    computed-torque loop's own error dynamics (critically damped, 20 rad/s);
  ///  - the reference point restarts from the end-effector's measured position and velocity and
  ///    its acceleration under `held`, and rejoins the task's point at the end of a window
  ///    (rejoin.hpp; rejoin_end()): the shortest in which the position and velocity
  ///    differences need at most rejoin_acceleration(), and at least shortest_rejoin(). A
  ///    restart inside the window of an earlier one keeps that window: restarts faster than
  ///    the windows would otherwise keep the reference near the arm and the arm off its task.
  /// False when the forward dynamics failed (no restart then).
  bool restart(Scalar t, const VectorN<Scalar, N>& held) noexcept {
    Vector6<Scalar> base_acceleration;
    const Matrix6N<Scalar, N> no_wrenches = Matrix6N<Scalar, N>::Zero();
    if (!forward_dynamics(arm_.model, kin_, dyn_, Vector6<Scalar>::Zero().eval(), held, Vector6<Scalar>::Zero().eval(),
                          no_wrenches, base_acceleration, held_acceleration_) ||
        !held_acceleration_.allFinite())
      return false;
    restarting_ = true;
    if (rejoin_.active(t)) return true;
    Vector3<Scalar> reference, velocity, acceleration;
    task(t, reference, velocity, acceleration);
    rejoin_.start(t, rows_.cwiseProduct(end_effector() - reference), rows_.cwiseProduct(end_effector_velocity() - velocity),
                  rows_.cwiseProduct(end_effector_acceleration() - acceleration), rejoin_acceleration(),
                  shortest_rejoin());
    return true;
  }

  /// The end of the last restart's rejoining window (s); -1 before the first restart.
  Scalar rejoin_end() const noexcept { return rejoin_.end(); }

  const VectorN<Scalar, N>& torques() const noexcept { return torques_.torques(); }
  Scalar max_path_error() const noexcept { return max_path_error_; }
  /// |end-effector - reference| of the last control() (m).
  Scalar path_error() const noexcept { return path_error_; }
  /// |end-effector - the task's point at time t| in the state of the last sense() (m).
  Scalar path_error_at(Scalar t) const noexcept {
    Vector3<Scalar> reference, velocity;
    task(t, reference, velocity);
    return (end_effector() - reference).norm();
  }
  /// The joint reference the torques track.
  const VectorN<Scalar, N>& joint_reference() const noexcept { return q_ref_; }
  /// The end-effector's position in the state of the last sense().
  Vector3<Scalar> end_effector() const noexcept { return point_on_body(kin_, N, arm_.end_effector.p); }
  /// The end-effector's velocity in the state of the last sense().
  Vector3<Scalar> end_effector_velocity() const noexcept {
    const Vector6<Scalar>& t = kin_.twist[static_cast<std::size_t>(N)];
    return t.template tail<3>() + t.template head<3>().cross(end_effector() - kin_.r[static_cast<std::size_t>(N)]);
  }
  /// The end-effector's acceleration for the twist rates in kinematics() (those of the last
  /// forward or inverse dynamics).
  Vector3<Scalar> end_effector_acceleration() const noexcept {
    const auto k = static_cast<std::size_t>(N);
    const Vector3<Scalar> r = end_effector() - kin_.r[k], w = kin_.twist[k].template head<3>();
    return kin_.twist_rate[k].template tail<3>() + kin_.twist_rate[k].template head<3>().cross(r) + w.cross(w.cross(r));
  }
  const Model<Scalar, N, N>& model() const noexcept { return arm_.model; }
  KinematicsData<Scalar, N>& kinematics() noexcept { return kin_; }
  DynamicsData<Scalar, N>& dynamics() noexcept { return dyn_; }

 private:
  static typename ResolvedMotionRate<Scalar, N>::Options rates_options(const DhModel<Scalar, N, N>& arm,
                                                                       const Vector6<Scalar>& rows) {
    typename ResolvedMotionRate<Scalar, N>::Options o;
    o.body = N;
    o.point = arm.end_effector.p;
    o.floating_base = true;
    o.task_rows = rows;
    o.damping = Scalar(1e-3);
    return o;
  }
  /// The task: the reference point and its velocity at time t, on the straight line with
  /// minimum-jerk timing, at rest at its end after path_time().
  void task(Scalar t, Vector3<Scalar>& reference, Vector3<Scalar>& velocity) const noexcept {
    const Scalar s = t < path_time() ? t / path_time() : Scalar(1);
    const Scalar blend = s * s * s * (Scalar(10) - Scalar(15) * s + Scalar(6) * s * s);
    const Scalar speed = t < path_time() ? Scalar(30) * s * s * (Scalar(1) - s) * (Scalar(1) - s) / path_time() : Scalar(0);
    reference = start_ + blend * offset_;
    velocity = speed * offset_;
  }
  /// The same with the point's acceleration.
  void task(Scalar t, Vector3<Scalar>& reference, Vector3<Scalar>& velocity, Vector3<Scalar>& acceleration) const noexcept {
    task(t, reference, velocity);
    const Scalar s = t < path_time() ? t / path_time() : Scalar(1), T = path_time();
    acceleration = (t < path_time() ? Scalar(60) * s * (Scalar(1) - s) * (Scalar(1) - Scalar(2) * s) / (T * T) : Scalar(0)) * offset_;
  }
  static constexpr Scalar stiffness() { return Scalar(400); }
  static constexpr Scalar damping() { return Scalar(40); }
  static typename ComputedTorque<Scalar, N>::Options torque_options() {
    typename ComputedTorque<Scalar, N>::Options o;
    o.stiffness.setConstant(stiffness());
    o.damping.setConstant(damping());
    return o;
  }
  DhModel<Scalar, N, N> arm_;
  Vector3<Scalar> offset_;
  Vector3<Scalar> rows_;  ///< the controlled rows of the point's velocity (1 = controlled)
  KinematicsData<Scalar, N> kin_;
  DynamicsData<Scalar, N> dyn_;
  ResolvedMotionRate<Scalar, N> rates_;
  ComputedTorque<Scalar, N> torques_;
  VectorN<Scalar, N> q_ref_;
  VectorN<Scalar, N> joints_ = VectorN<Scalar, N>::Zero();  ///< of the last sense()
  Vector3<Scalar> start_ = Vector3<Scalar>::Zero();
  Scalar max_path_error_ = Scalar(0);
  Scalar path_error_ = Scalar(0);
  VectorN<Scalar, N> held_acceleration_ = VectorN<Scalar, N>::Zero();  ///< of the torques a restart takes over from
  Rejoin<Scalar> rejoin_;
  bool restarting_ = false;
};

/// The simulated arm standing in for the hardware: RK4 on the O(n) forward dynamics, the
/// joint torques held over each step.
template <class Scalar, int N>
class ArmPlant {
 public:
  explicit ArmPlant(const LoopSetup<Scalar, N>& setup)
      : model_(setup.arm.model), plant_(model_), state_(ArmController<Scalar, N>::initial_state(setup)) {}

  /// One step of h seconds with the given joint torques; false when the step failed.
  bool step(Scalar h, const VectorN<Scalar, N>& torques) noexcept {
    forces_.joints = torques;
    return plant_.step(model_, state_, h, forces_);
  }
  const FloatingBaseState<Scalar, N>& state() const noexcept { return state_; }
  const Model<Scalar, N, N>& model() const noexcept { return model_; }
  /// 1/2 u^T H u of the current state (J).
  Scalar kinetic_energy() noexcept {
    plant_.update(model_, state_);
    return spart::kinetic_energy(model_, plant_.kinematics());
  }

 private:
  Model<Scalar, N, N> model_;
  FloatingBasePlant<Scalar, N> plant_;
  FloatingBaseState<Scalar, N> state_;
  typename FloatingBasePlant<Scalar, N>::Forces forces_{};
};

/// Controller and plant in one sequential loop (the bare-metal images and their host reference):
/// each control period (100 Hz) runs the controller on the current state, then 10 plant steps
/// of 1 ms with its torques.
template <class Scalar, int N>
class ControlLoop {
 public:
  static constexpr int plant_steps_per_control = 10;
  static constexpr Scalar control_period() { return Scalar(0.01); }

  explicit ControlLoop(const LoopSetup<Scalar, N>& setup) : controller_(setup), plant_(setup) {}

  /// One control period: the controller, then the plant steps it drives.
  void step() noexcept {
    control();
    advance();
  }

  /// The kinematics and velocities of the current (measured) state.
  void sense() noexcept { controller_.sense(plant_.state()); }

  /// The rest of a control step, on the kinematics of sense().
  void control() noexcept {
    const Scalar t = Scalar(report_.steps) * control_period();
    report_.ok = controller_.control(t, control_period()) && report_.ok;
    report_.max_path_error = controller_.max_path_error();
  }

  /// The plant over one control period, then the next control step's kinematics.
  void advance() noexcept {
    bool integrated = true;
    for (int k = 0; k < plant_steps_per_control; ++k) integrated = plant_step() && integrated;
    report_.ok = report_.ok && integrated;
    ++report_.steps;
    sense();
  }

  /// One plant step of 1 ms with the torques held.
  bool plant_step() noexcept {
    return plant_.step(control_period() / Scalar(plant_steps_per_control), controller_.torques());
  }

  const FloatingBaseState<Scalar, N>& state() const noexcept { return plant_.state(); }
  const LoopReport<Scalar>& report() const noexcept { return report_; }
  Vector3<Scalar> end_effector() const noexcept { return controller_.end_effector(); }
  const Model<Scalar, N, N>& model() const noexcept { return controller_.model(); }
  KinematicsData<Scalar, N>& kinematics() noexcept { return controller_.kinematics(); }
  DynamicsData<Scalar, N>& dynamics() noexcept { return controller_.dynamics(); }

 private:
  ArmController<Scalar, N> controller_;
  ArmPlant<Scalar, N> plant_;
  LoopReport<Scalar> report_{};
};

/// The NPS floating-simulator arm (4 joints, planar): the end-effector's x, y follow a 0.39 m line.
template <class Scalar>
LoopSetup<Scalar, 4> nps_setup() {
  LoopSetup<Scalar, 4> s{nps_arm<Scalar>()};
  s.initial_joints << Scalar(0.161), Scalar(-0.694), Scalar(-0.007), Scalar(1.578);
  s.task_rows << Scalar(0), Scalar(0), Scalar(0), Scalar(1), Scalar(1), Scalar(0);
  s.offset << Scalar(-0.3), Scalar(0.25), Scalar(0);
  return s;
}

/// A 7-joint spatial arm on a floating base (base 100 kg, 1 m cube; links 10 kg, 0.4 m, axes
/// alternating by +-90 deg twists): the end-effector's x, y, z follow a 0.29 m line.
template <class Scalar>
LoopSetup<Scalar, 7> seven_joint_setup() {
  DhTable<Scalar, 7> t;
  t.base_mass = Scalar(100);
  t.base_inertia = Matrix3<Scalar>::Identity() * (Scalar(100) * Scalar(2) / Scalar(12));
  t.base_to_first_joint.p << Scalar(0), Scalar(0), Scalar(0.5);
  const Scalar half_pi = Scalar(1.5707963267948966);
  for (int i = 0; i < 7; ++i) {
    DhRow<Scalar>& r = t.rows[static_cast<std::size_t>(i)];
    r.a = Scalar(0.4);
    r.alpha = i % 2 == 0 ? half_pi : -half_pi;
    r.com_to_next << Scalar(0.2), Scalar(0), Scalar(0);
    r.mass = Scalar(10);
    r.inertia.diagonal() << Scalar(10) * Scalar(0.005) / Scalar(12), Scalar(10) * Scalar(0.1625) / Scalar(12),
        Scalar(10) * Scalar(0.1625) / Scalar(12);
  }
  LoopSetup<Scalar, 7> s{model_from_dh(t).value};
  s.initial_joints << Scalar(0.3), Scalar(0.5), Scalar(-0.4), Scalar(0.8), Scalar(0.2), Scalar(-0.6), Scalar(0.4);
  s.task_rows << Scalar(0), Scalar(0), Scalar(0), Scalar(1), Scalar(1), Scalar(1);
  s.offset << Scalar(-0.2), Scalar(0.15), Scalar(0.1);
  return s;
}

/// Number of control steps the images run (3 s of the maneuver).
inline constexpr int loop_steps = 300;

/// The values compared between host and target: joint angles, base position and attitude
/// (quaternion w, x, y, z), end-effector position, largest path error.
template <class Scalar>
struct Outcome {
  Scalar values[15] = {};
  static constexpr int size = 15;
};

template <class Scalar, int N>
Outcome<Scalar> outcome(const FloatingBaseState<Scalar, N>& x, const Vector3<Scalar>& end_effector,
                        Scalar max_path_error) noexcept {
  Outcome<Scalar> o;
  int k = 0;
  for (int i = 0; i < 4; ++i) o.values[k++] = x.joint_positions(i);
  for (int i = 0; i < 3; ++i) o.values[k++] = x.base_position(i);
  o.values[k++] = x.base_attitude.w();
  o.values[k++] = x.base_attitude.x();
  o.values[k++] = x.base_attitude.y();
  o.values[k++] = x.base_attitude.z();
  for (int i = 0; i < 3; ++i) o.values[k++] = end_effector(i);
  o.values[k++] = max_path_error;
  return o;
}

template <class Scalar>
Outcome<Scalar> outcome(const ControlLoop<Scalar, 4>& loop) noexcept {
  return outcome(loop.state(), loop.end_effector(), loop.report().max_path_error);
}

/// The largest |got - reference| and its index; a NaN is the largest of all (the first one found).
template <class Scalar>
double largest_difference(const Outcome<Scalar>& got, const double (&reference)[15], int& index) noexcept {
  double worst = 0;
  index = 0;
  for (int i = 0; i < got.size; ++i) {
    const double d = static_cast<double>(got.values[i]) - reference[i];
    if (d != d) {
      index = i;
      return d;
    }
    const double magnitude = d < 0 ? -d : d;
    if (magnitude > worst) {
      worst = magnitude;
      index = i;
    }
  }
  return worst;
}

inline const char* const outcome_names[15] = {"q1", "q2", "q3", "q4", "r0x", "r0y", "r0z", "qw", "qx", "qy", "qz",
                                               "eex", "eey", "eez", "max_path_error"};

}  // namespace spart::embedded
