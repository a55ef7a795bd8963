// The NPS floating-simulator arm on a flying base (thrusters and a reaction wheel on the base,
// torques at the joints) holding a configuration and recovering from an impulsive push on its
// end-effector: a discrete LQR designed from the linearized plant step, against computed torque
// with base-reaction compensation. See docs/control.md, "LQR about a hold configuration".
#pragma once

#include <spart/spart.hpp>

#include <functional>
#include <string>

namespace spart::lqr_recovery {

/// The planar part of the state tangent [dtheta_z; dr0_x, dr0_y; dqm; omega_z; v_x, v_y; dum]
/// and of the inputs [wheel torque; thruster force x, y; joint torques]: the air-bearing
/// table's degrees of freedom and the simulator's actuators.
inline constexpr int kStates = 14, kInputs = 7;
using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
using InputMatrix = Eigen::Matrix<double, kStates, kInputs>;
using Gain = Eigen::Matrix<double, kInputs, kStates>;
using PlanarState = Eigen::Matrix<double, kStates, 1>;
using PlanarInput = Eigen::Matrix<double, kInputs, 1>;

enum class Method { lqr, computed_torque };
const char* name(Method m);

struct Options {
  double duration = 5.0;        ///< s, the whole run
  double plant_rate = 1000.0;   ///< Hz, RK4 steps of the plant
  double control_rate = 100.0;  ///< Hz, controller updates (forces held in between)
  /// The hold configuration (rad); the base holds the origin at yaw 0.
  Eigen::Vector4d hold_joints{0.161, -0.694, -0.007, 1.578};
  /// The disturbance: a constant force on the end-effector point (inertial x, y) over
  /// pulse_time from disturbance_time, of total impulse `impulse`. Unknown to the controllers.
  Eigen::Vector2d impulse{0.0, 0.2};  ///< N s
  double disturbance_time = 0.5;      ///< s
  double pulse_time = 0.02;           ///< s
  /// The actuators' limits, the same for both controllers: commands beyond them are clipped
  /// (each thruster axis, the wheel and each joint on its own).
  double max_force = 1.0;         ///< N, thruster force along the base's x and along its y (fixed in the base)
  double max_wheel = 1.0;         ///< N m, reaction-wheel torque
  double max_joint_torque = 5.0;  ///< N m
  /// LQR weights by Bryson's rule: Q and R diagonal, each 1 / (acceptable value)^2; the inputs'
  /// acceptable values are the actuators' limits.
  double q_position = 0.002;     ///< m, base position
  double q_attitude = 0.003;     ///< rad, base yaw
  double q_joint = 0.003;        ///< rad, joint angles
  double q_velocity = 0.05;      ///< m/s, base velocity
  double q_rate = 0.1;           ///< rad/s, base yaw rate and joint rates
  double r_force = 1.0;          ///< N, thruster force per axis
  double r_wheel = 1.0;          ///< N m, reaction-wheel torque
  double r_joint = 5.0;          ///< N m, joint torques
  /// Computed torque: base acceleration from a PD on its pose (1/s^2, 1/s), joints tracking the
  /// hold configuration (as the desired-reaction example's joint level).
  double base_stiffness = 4.0, base_damping = 4.0;
  double joint_stiffness = 400.0, joint_damping = 40.0;
  /// Settled: base and end-effector within settle_position of their hold positions, base yaw and
  /// every joint within settle_angle of theirs, from then to the end of the run.
  double settle_position = 1e-3;  ///< m
  double settle_angle = 1e-3;     ///< rad
};

/// Empty when the options are usable, else what is wrong with them.
std::string check(const Options& options);

/// The discrete plant about the hold configuration over one control period and its LQR gain.
struct Design {
  bool ok = false;
  std::string error;
  StateMatrix A = StateMatrix::Zero();  ///< x+ = A x + B tau over one control period (ZOH)
  InputMatrix B = InputMatrix::Zero();
  Gain K = Gain::Zero();                ///< tau = -K x
  StateMatrix P = StateMatrix::Zero();  ///< the Riccati equation's solution
  StateMatrix Q = StateMatrix::Zero();
  Eigen::Matrix<double, kInputs, kInputs> R = Eigen::Matrix<double, kInputs, kInputs>::Zero();
  int iterations = 0;                   ///< Riccati iterations to convergence
  double spectral_radius = 0;           ///< of A - B K: the closed loop's slowest decay per period
  /// Largest entry coupling the planar coordinates with the out-of-plane ones in the full
  /// (20 x 20, 20 x 10) linearization, relative to the largest entry: zero for a planar system.
  double out_of_plane_coupling = 0;
};

/// Linearizes the plant step at the hold configuration (at rest, no forces: an equilibrium),
/// composes the plant's steps over one control period, and iterates the Riccati equation.
Design design(const Options& options);

/// The planar tangent of a state relative to the hold configuration (the LQR's x).
PlanarState planar_error(const FloatingBaseState<double, 4>& x, const Eigen::Vector4d& hold_joints);

/// One logged instant (every control step, and the end).
struct Sample {
  double time = 0;
  FloatingBaseState<double, 4> state;
  PlanarInput input = PlanarInput::Zero();  ///< [wheel torque; thruster force x, y; joint torques] applied from here
  Eigen::Vector2d base_error = Eigen::Vector2d::Zero();          ///< m, r0 - hold
  double yaw_error = 0;                                          ///< rad
  Eigen::Vector2d end_effector_error = Eigen::Vector2d::Zero();  ///< m, from its hold position
  Eigen::Vector4d joint_error = Eigen::Vector4d::Zero();         ///< rad
  Eigen::Vector2d disturbance = Eigen::Vector2d::Zero();         ///< N, the push on the end-effector
};

struct Summary {
  bool ok = false;       ///< the run completed (no failed dynamics or controller call)
  std::string error;     ///< why not
  long control_steps = 0, plant_steps = 0;
  double settling_time = 0;  ///< s after the disturbance began (NaN: not settled by the end)
  double peak_base_error = 0, peak_yaw_error = 0, peak_end_effector_error = 0, peak_joint_error = 0;
  double final_error = 0;     ///< largest of the errors at the end, each divided by its settling band
  double peak_force = 0;      ///< N, |thruster force|
  double peak_wheel = 0;      ///< N m
  double peak_joint_torque = 0;
  double saturated = 0;         ///< fraction of the control steps with a command clipped
  double thruster_impulse = 0;  ///< N s, integral of |thruster force| (fuel)
  double out_of_plane = 0;      ///< max |z|, tilt, roll/pitch rate and vertical speed
};

/// Runs the hold-and-recover loop with one controller; log (optional) gets a Sample at every
/// control step and at the end. The LQR method uses design(options) (computed here once).
Summary run(const Options& options, Method method, const std::function<void(const Sample&)>& log = {});

}  // namespace spart::lqr_recovery
