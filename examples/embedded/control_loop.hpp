// The control loop of the embedded images, also run on the host to give the values the
// images must reproduce. The NPS floating-simulator arm (SPART paper Table 2) on a
// free-floating base, starting at rest. Each control step (100 Hz):
//   kinematics -> the end-effector's floating-base Jacobian and resolved motion-rate towards
//   a point moving on a straight line (planar x, y) -> computed-torque joint torques for the
//   floating base -> 10 plant steps of 1 ms (RK4 on the O(n) forward dynamics).
// Fixed sizes, noexcept, no allocation: what a flight controller runs.
#pragma once

#include <spart/spart.hpp>

namespace spart::embedded {

template <class Scalar>
struct LoopReport {
  bool ok = true;                     ///< every controller and plant call succeeded
  int steps = 0;                      ///< control steps run
  Scalar max_path_error = Scalar(0);  ///< m, |end-effector - reference| over the control steps
};

template <class Scalar>
class ControlLoop {
 public:
  static constexpr int N = 4;
  static constexpr int plant_steps_per_control = 10;
  static constexpr Scalar control_period() { return Scalar(0.01); }
  static constexpr Scalar path_time() { return Scalar(2); }

  ControlLoop()
      : arm_(nps_arm<Scalar>()), kin_(arm_.model), dyn_(arm_.model), plant_(arm_.model),
        rates_(arm_.model, rates_options(arm_)), torques_(arm_.model, torque_options()) {
    state_.joint_positions << Scalar(0.161), Scalar(-0.694), Scalar(-0.007), Scalar(1.578);
    q_ref_ = state_.joint_positions;
    update();
    start_ = end_effector();
  }

  /// One control step and the plant steps it drives.
  void step() noexcept {
    const Scalar t = Scalar(report_.steps) * control_period();
    // Minimum-jerk timing along the line start -> start + offset.
    const Scalar s = t < path_time() ? t / path_time() : Scalar(1);
    const Scalar blend = s * s * s * (Scalar(10) - Scalar(15) * s + Scalar(6) * s * s);
    const Scalar speed = t < path_time() ? Scalar(30) * s * s * (Scalar(1) - s) * (Scalar(1) - s) / path_time() : Scalar(0);
    const Vector3<Scalar> offset(Scalar(-0.3), Scalar(0.25), Scalar(0));
    const Vector3<Scalar> reference = start_ + blend * offset;
    const Vector3<Scalar> p = end_effector();
    const Scalar error = (p - reference).norm();
    if (error > report_.max_path_error) report_.max_path_error = error;

    Vector6<Scalar> twist = Vector6<Scalar>::Zero();
    twist.template tail<3>() = speed * offset + Scalar(5) * (reference - p);
    const Vector6<Scalar> momentum = Vector6<Scalar>::Zero();  // starts at rest, no external force
    const VectorN<Scalar, N>& qdot_ref = rates_(arm_.model, kin_, dyn_, twist, momentum);
    q_ref_ += control_period() * qdot_ref;
    const VectorN<Scalar, N> zero = VectorN<Scalar, N>::Zero();
    const Matrix6N<Scalar, N> no_wrenches = Matrix6N<Scalar, N>::Zero();
    const bool controlled = rates_.ok() && torques_(arm_.model, kin_, dyn_, state_.joint_positions, q_ref_, qdot_ref, zero,
                                                    Vector6<Scalar>::Zero(), no_wrenches);
    forces_.joints = torques_.torques();
    bool integrated = true;
    for (int k = 0; k < plant_steps_per_control; ++k)
      integrated = plant_.step(arm_.model, state_, control_period() / Scalar(plant_steps_per_control), forces_) && integrated;
    report_.ok = report_.ok && controlled && integrated;
    ++report_.steps;
    update();
  }

  const FloatingBaseState<Scalar, N>& state() const noexcept { return state_; }
  const LoopReport<Scalar>& report() const noexcept { return report_; }
  Vector3<Scalar> end_effector() const noexcept { return point_on_body(kin_, N, arm_.end_effector.p); }

 private:
  static typename ResolvedMotionRate<Scalar, N>::Options rates_options(const DhModel<Scalar, N, N>& arm) {
    typename ResolvedMotionRate<Scalar, N>::Options o;
    o.body = N;
    o.point = arm.end_effector.p;
    o.floating_base = true;
    o.task_rows << Scalar(0), Scalar(0), Scalar(0), Scalar(1), Scalar(1), Scalar(0);  // planar x, y
    o.damping = Scalar(1e-3);
    return o;
  }
  static typename ComputedTorque<Scalar, N>::Options torque_options() {
    typename ComputedTorque<Scalar, N>::Options o;
    o.stiffness.setConstant(Scalar(400));
    o.damping.setConstant(Scalar(40));
    return o;
  }
  void update() noexcept {
    update_kinematics(arm_.model, kin_, state_.base_rotation(), state_.base_position, state_.joint_positions,
                      state_.base_velocity, state_.joint_rates);
  }

  DhModel<Scalar, N, N> arm_;
  KinematicsData<Scalar, N> kin_;
  DynamicsData<Scalar, N> dyn_;
  FloatingBasePlant<Scalar, N> plant_;
  ResolvedMotionRate<Scalar, N> rates_;
  ComputedTorque<Scalar, N> torques_;
  typename FloatingBasePlant<Scalar, N>::Forces forces_{};
  FloatingBaseState<Scalar, N> state_{};
  VectorN<Scalar, N> q_ref_ = VectorN<Scalar, N>::Zero();
  Vector3<Scalar> start_ = Vector3<Scalar>::Zero();
  LoopReport<Scalar> report_{};
};

/// Number of control steps the images run (3 s of the maneuver).
inline constexpr int loop_steps = 300;

/// The values compared between host and target: joint angles, base position and attitude
/// (quaternion w, x, y, z), end-effector position, largest path error.
template <class Scalar>
struct Outcome {
  Scalar values[15] = {};
  static constexpr int size = 15;
};

template <class Scalar>
Outcome<Scalar> outcome(const ControlLoop<Scalar>& loop) noexcept {
  Outcome<Scalar> o;
  const auto& x = loop.state();
  int k = 0;
  for (int i = 0; i < 4; ++i) o.values[k++] = x.joint_positions(i);
  for (int i = 0; i < 3; ++i) o.values[k++] = x.base_position(i);
  o.values[k++] = x.base_attitude.w();
  o.values[k++] = x.base_attitude.x();
  o.values[k++] = x.base_attitude.y();
  o.values[k++] = x.base_attitude.z();
  const Vector3<Scalar> p = loop.end_effector();
  for (int i = 0; i < 3; ++i) o.values[k++] = p(i);
  o.values[k++] = loop.report().max_path_error;
  return o;
}

inline const char* const outcome_names[15] = {"q1", "q2", "q3", "q4", "r0x", "r0y", "r0z", "qw", "qx", "qy", "qz",
                                               "eex", "eey", "eez", "max_path_error"};

}  // namespace spart::embedded
