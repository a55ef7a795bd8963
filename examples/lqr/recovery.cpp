// Hold and recovery of the NPS floating-simulator arm on a flying base: the LQR design from the
// linearized plant step, the two controllers and the plant loop. See docs/control.md.
#include "recovery.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace spart::lqr_recovery {
namespace {

using ArmModel = Model<double, 4, 4>;
using State = FloatingBaseState<double, 4>;
using Forces = GeneralizedForces<double, 4, 4>;
constexpr int kFullStates = state_tangent_size(4), kFullInputs = 6 + 4;
using FullA = Eigen::Matrix<double, kFullStates, kFullStates>;
using FullB = Eigen::Matrix<double, kFullStates, kFullInputs>;

/// Where the planar coordinates sit in the full tangent [dtheta; dr0; dqm; u0; um] and in the
/// full input [tau0 (torque, base frame; force); taum].
constexpr std::array<int, kStates> kStateIndex{2, 3, 4, 6, 7, 8, 9, 12, 13, 14, 16, 17, 18, 19};
constexpr std::array<int, kInputs> kInputIndex{2, 3, 4, 6, 7, 8, 9};

constexpr int kTipBody = 4;  // the end-effector's link; its wrench is column kTipBody - 1

long steps_of(double seconds, double rate) { return std::lround(seconds * rate); }

/// The rotation vector of a base attitude (its log, in the base frame): the hold attitude is the
/// identity, so this is dtheta of the tangent (docs/dynamics.md).
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd turn(q.normalized());
  return turn.angle() * turn.axis();
}

/// Largest entry of M outside the planar rows and columns' block pattern (planar rows, other
/// columns, and other rows, planar columns).
template <class Derived, std::size_t R, std::size_t C>
double cross_coupling(const Eigen::MatrixBase<Derived>& M, const std::array<int, R>& rows,
                      const std::array<int, C>& cols) {
  const auto in = [](int i, const auto& set) { return std::find(set.begin(), set.end(), i) != set.end(); };
  double worst = 0;
  for (int i = 0; i < M.rows(); ++i)
    for (int j = 0; j < M.cols(); ++j)
      if (in(i, rows) != in(j, cols)) worst = std::max(worst, std::abs(M(i, j)));
  return worst;
}

/// The errors of a state the summary and the log read (plant kinematics in kin).
struct Errors {
  Eigen::Vector2d base, end_effector;
  double yaw;
  Eigen::Vector4d joints;
};
Errors errors_of(const KinematicsData<double, 4, 4>& kin, const Eigen::Vector3d& tip_point,
                 const Eigen::Vector3d& tip_hold, const State& x, const Eigen::Vector4d& hold_joints) {
  const PlanarState e = planar_error(x, hold_joints);
  return {e.segment<2>(1), (point_on_body(kin, kTipBody, tip_point) - tip_hold).head<2>(), e(0), e.segment<4>(3)};
}

}  // namespace

const char* name(Method m) { return m == Method::lqr ? "lqr" : "computed_torque"; }

std::string check(const Options& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.duration)) return "duration must be a positive number of seconds";
  if (!positive(o.plant_rate) || !positive(o.control_rate)) return "rates must be positive (Hz)";
  if (o.duration * o.plant_rate > 1e9) return "more than 1e9 plant steps: shorten the run or lower the plant rate";
  if (o.control_rate > o.plant_rate) return "the control rate cannot exceed the plant rate";
  const double ratio = o.plant_rate / o.control_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    return "the plant rate must be a whole multiple of the control rate (forces change on plant steps)";
  if (!o.hold_joints.allFinite()) return "hold joints must be finite";
  const auto arm = nps_arm();
  for (int i = 0; i < 4; ++i) {
    const auto& limits = arm.model.body(i + 1).limits;
    if (o.hold_joints(i) < limits.lower || o.hold_joints(i) > limits.upper)
      return "hold joint " + std::to_string(i + 1) + " is outside its limits";
  }
  if (!o.impulse.allFinite()) return "the impulse must be finite";
  if (!std::isfinite(o.disturbance_time) || o.disturbance_time < 0) return "disturbance time must be >= 0 s";
  if (steps_of(o.pulse_time, o.plant_rate) < 1) return "the pulse must last at least one plant step";
  if (steps_of(o.disturbance_time + o.pulse_time, o.plant_rate) >= steps_of(o.duration, o.plant_rate))
    return "the disturbance must end before the run does";
  if (!positive(o.max_force) || !positive(o.max_wheel) || !positive(o.max_joint_torque))
    return "actuator limits must be positive";
  for (double s : {o.q_position, o.q_attitude, o.q_joint, o.q_velocity, o.q_rate, o.r_force, o.r_wheel, o.r_joint})
    if (!positive(s)) return "LQR weights (acceptable values) must be positive";
  for (double g : {o.base_stiffness, o.base_damping, o.joint_stiffness, o.joint_damping})
    if (!std::isfinite(g) || g < 0) return "computed-torque gains must be finite and not negative";
  if (!positive(o.settle_position) || !positive(o.settle_angle)) return "settling bands must be positive";
  return {};
}

PlanarState planar_error(const State& x, const Eigen::Vector4d& hold_joints) {
  PlanarState e;
  e << rotation_vector(x.base_attitude).z(), x.base_position.head<2>(), x.joint_positions - hold_joints,
      x.base_velocity.segment<3>(2), x.joint_rates;
  return e;
}

Design design(const Options& o) {
  Design d;
  if (std::string e = check(o); !e.empty()) {
    d.error = e;
    return d;
  }
  const auto arm = nps_arm();
  // One plant step linearized at the hold state (at rest, no forces: x+ = x), then composed over
  // the control period: x_{k+1} = A1 x_k + B1 tau with tau held, so A = A1^m and
  // B = sum over j = 0 .. m-1 of A1^j B1.
  StepLinearizationData<double, 4, 4> work(arm.model);
  State hold, next;
  hold.joint_positions = o.hold_joints;
  FullA A1, A = FullA::Identity();
  FullB B1, B = FullB::Zero();
  Forces thrust;  // none at the hold; the thrusters' force is fixed in the base, as the plant applies it
  thrust.frames.base_force = ForceFrame::body;
  if (!linearize_step(arm.model, work, hold, 1.0 / o.plant_rate, thrust, StepIntegrator::rk4, next, A1, B1)) {
    d.error = "the plant step could not be linearized at the hold configuration";
    return d;
  }
  for (long j = 0; j < std::lround(o.plant_rate / o.control_rate); ++j) {
    B = A1 * B + B1;
    A = A1 * A;
  }
  d.out_of_plane_coupling = std::max(cross_coupling(A, kStateIndex, kStateIndex), cross_coupling(B, kStateIndex, kInputIndex)) /
                            std::max(A.cwiseAbs().maxCoeff(), B.cwiseAbs().maxCoeff());
  if (!(d.out_of_plane_coupling <= 1e-12)) {  // zero for the planar arm; else the planar blocks are not the plant
    d.error = "the linearization couples the plane with the out-of-plane motion";
    return d;
  }
  for (int i = 0; i < kStates; ++i) {
    for (int j = 0; j < kStates; ++j) d.A(i, j) = A(kStateIndex[std::size_t(i)], kStateIndex[std::size_t(j)]);
    for (int j = 0; j < kInputs; ++j) d.B(i, j) = B(kStateIndex[std::size_t(i)], kInputIndex[std::size_t(j)]);
  }

  PlanarState q_scale;
  q_scale << o.q_attitude, o.q_position, o.q_position, Eigen::Vector4d::Constant(o.q_joint), o.q_rate, o.q_velocity,
      o.q_velocity, Eigen::Vector4d::Constant(o.q_rate);
  PlanarInput r_scale;
  r_scale << o.r_wheel, o.r_force, o.r_force, Eigen::Vector4d::Constant(o.r_joint);
  d.Q = q_scale.cwiseInverse().cwiseAbs2().asDiagonal();
  d.R = r_scale.cwiseInverse().cwiseAbs2().asDiagonal();

  // P <- Q + A^T P (A - B K), K = (R + B^T P B)^-1 B^T P A, from P = Q until P stops changing. It
  // converges like the closed loop decays, rho^2 per iteration: ~10^3 iterations for rho ~ 0.99.
  constexpr int kMaxIterations = 100000;
  d.P = d.Q;
  for (d.iterations = 1; d.iterations <= kMaxIterations; ++d.iterations) {
    const Eigen::LLT<Eigen::Matrix<double, kInputs, kInputs>> S(d.R + d.B.transpose() * d.P * d.B);
    d.K = S.solve(d.B.transpose() * d.P * d.A);
    StateMatrix next_P = d.Q + d.A.transpose() * d.P * (d.A - d.B * d.K);
    next_P = (0.5 * (next_P + next_P.transpose())).eval();
    const double change = (next_P - d.P).cwiseAbs().maxCoeff();
    d.P = next_P;
    if (change <= 1e-12 * d.P.cwiseAbs().maxCoeff()) break;
  }
  if (d.iterations > kMaxIterations || !d.P.allFinite()) {
    d.error = "the Riccati iteration did not converge";
    return d;
  }
  d.K = (d.R + d.B.transpose() * d.P * d.B).llt().solve(d.B.transpose() * d.P * d.A);
  d.spectral_radius = Eigen::EigenSolver<StateMatrix>(d.A - d.B * d.K, false).eigenvalues().cwiseAbs().maxCoeff();
  d.ok = d.spectral_radius < 1;
  if (!d.ok) d.error = "the LQR closed loop is not stable";
  return d;
}

Summary run(const Options& o, Method method, const std::function<void(const Sample&)>& log) {
  Summary sum;
  if (std::string e = check(o); !e.empty()) {
    sum.error = e;
    return sum;
  }
  Design lqr;
  if (method == Method::lqr) {
    lqr = design(o);
    if (!lqr.ok) {
      sum.error = lqr.error;
      return sum;
    }
  }
  const auto arm = nps_arm();
  const ArmModel& model = arm.model;
  FloatingBasePlant<double, 4> plant(model);
  Forces forces;
  forces.frames.base_force = ForceFrame::body;  // the thrusters turn with the base; the push stays inertial
  State x;
  x.joint_positions = o.hold_joints;
  plant.update(model, x);
  const Eigen::Vector3d tip_hold = point_on_body(plant.kinematics(), kTipBody, arm.end_effector.p);

  ComputedTorqueOptions<double, 4> ct_options;
  ct_options.stiffness.setConstant(o.joint_stiffness);
  ct_options.damping.setConstant(o.joint_damping);
  ComputedTorque<double, 4> computed_torque(model, ct_options);
  KinematicsData<double, 4, 4> kin(model);  // the controller's own workspaces
  DynamicsData<double, 4, 4> dyn(model);

  const double h = 1.0 / o.plant_rate;
  const long steps = steps_of(o.duration, o.plant_rate), per_control = std::lround(o.plant_rate / o.control_rate);
  const long push_begin = steps_of(o.disturbance_time, o.plant_rate),
             push_end = push_begin + steps_of(o.pulse_time, o.plant_rate);
  const Eigen::Vector3d push_force(o.impulse.x() / (double(push_end - push_begin) * h),
                                   o.impulse.y() / (double(push_end - push_begin) * h), 0.0);
  double last_outside = -1;  // time of the last plant step with an error outside its band
  PlanarInput input = PlanarInput::Zero();
  bool pushed = false;
  PlanarInput limits;
  limits << o.max_wheel, o.max_force, o.max_force, Eigen::Vector4d::Constant(o.max_joint_torque);
  const auto sample = [&](double t, const Errors& err) {
    Sample s;
    s.time = t;
    s.state = x;
    s.input = input;
    s.base_error = err.base;
    s.yaw_error = err.yaw;
    s.end_effector_error = err.end_effector;
    s.joint_error = err.joints;
    if (pushed) s.disturbance = push_force.head<2>();
    return s;
  };

  for (long k = 0; k < steps; ++k) {
    const double t = double(k) * h;
    const KinematicsData<double, 4, 4>& plant_kin = plant.kinematics();  // of x
    pushed = k >= push_begin && k < push_end;
    if (k % per_control == 0) {
      bool reacted = true;  // the computed-torque call succeeded
      if (method == Method::lqr) {
        input = -lqr.K * planar_error(x, o.hold_joints);
      } else {
        // Base-reaction compensation with a PD on the base pose as its desired acceleration.
        update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                          x.joint_rates);
        Vector6<double> base_acceleration;
        base_acceleration << -o.base_stiffness * rotation_vector(x.base_attitude) -
                                 o.base_damping * x.base_velocity.head<3>(),
            -o.base_stiffness * x.base_position - o.base_damping * x.base_velocity.tail<3>();
        reacted = computed_torque.base_reaction(model, kin, dyn, base_acceleration, x.joint_positions, o.hold_joints,
                                                Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), Vector6<double>::Zero(),
                                                Matrix6N<double, 4>::Zero());
        const Vector6<double>& tau0 = computed_torque.base_force();  // force in inertial axes
        const Eigen::Vector3d thrust = x.base_rotation().transpose() * tau0.tail<3>();  // in the base's
        input << tau0(2), thrust(0), thrust(1), computed_torque.torques();  // the table's actuators only
      }
      ++sum.control_steps;
      if (!reacted || !input.allFinite()) {
        sum.error = std::string(name(method)) + " controller failed at t = " + std::to_string(t) + " s";
        break;
      }
      const PlanarInput clipped = input.cwiseMax(-limits).cwiseMin(limits);
      if (clipped != input) sum.saturated += 1;
      input = clipped;
      forces.base << 0, 0, input(0), input(1), input(2), 0;
      forces.joints = input.tail<4>();
      sum.peak_wheel = std::max(sum.peak_wheel, std::abs(input(0)));
      sum.peak_force = std::max(sum.peak_force, input.segment<2>(1).norm());
      sum.peak_joint_torque = std::max(sum.peak_joint_torque, input.tail<4>().cwiseAbs().maxCoeff());
      if (log) log(sample(t, errors_of(plant_kin, arm.end_effector.p, tip_hold, x, o.hold_joints)));
    }
    // The push: a force at the end-effector point, as a wrench [torque; force] at link 4's CoM.
    const Eigen::Vector3d lever = point_on_body(plant_kin, kTipBody, arm.end_effector.p) - plant_kin.r[kTipBody];
    const Eigen::Vector3d push = pushed ? push_force : Eigen::Vector3d::Zero();
    forces.link_wrenches.col(kTipBody - 1) << lever.cross(push), push;
    if (!plant.step(model, x, h, forces) || !x.joint_positions.allFinite()) {
      sum.error = "plant dynamics failed at t = " + std::to_string(t) + " s";
      break;
    }
    ++sum.plant_steps;
    sum.thruster_impulse += input.segment<2>(1).norm() * h;
    const double t_next = double(k + 1) * h;
    plant.update(model, x);
    const Errors err = errors_of(plant.kinematics(), arm.end_effector.p, tip_hold, x, o.hold_joints);
    sum.peak_base_error = std::max(sum.peak_base_error, err.base.norm());
    sum.peak_yaw_error = std::max(sum.peak_yaw_error, std::abs(err.yaw));
    sum.peak_end_effector_error = std::max(sum.peak_end_effector_error, err.end_effector.norm());
    sum.peak_joint_error = std::max(sum.peak_joint_error, err.joints.cwiseAbs().maxCoeff());
    sum.final_error = std::max({err.base.norm() / o.settle_position, err.end_effector.norm() / o.settle_position,
                                std::abs(err.yaw) / o.settle_angle, err.joints.cwiseAbs().maxCoeff() / o.settle_angle});
    if (!(sum.final_error <= 1)) last_outside = t_next;  // NaN counts as outside
    const Eigen::Vector3d tilt = x.base_attitude.toRotationMatrix().col(2) - Eigen::Vector3d::UnitZ();
    sum.out_of_plane = std::max({sum.out_of_plane, std::abs(x.base_position.z()), tilt.norm(),
                                 x.base_velocity.head<2>().cwiseAbs().maxCoeff(), std::abs(x.base_velocity(5))});
    if (k + 1 == steps && log) log(sample(t_next, err));
  }
  const double t_end = double(sum.plant_steps) * h, t_push = double(push_begin) * h;
  sum.settling_time = last_outside >= t_end ? std::numeric_limits<double>::quiet_NaN()
                                            : std::max(0.0, last_outside - t_push);
  if (sum.control_steps > 0) sum.saturated /= double(sum.control_steps);
  sum.ok = sum.error.empty();
  return sum;
}

}  // namespace spart::lqr_recovery
