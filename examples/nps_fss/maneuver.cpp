// The desired-reaction maneuver of the NPS floating-simulator arm: controller, plant loop and
// the figures of the summary. See docs/nps_fss.md.
#include "maneuver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace spart::nps_fss {
namespace {

using Arm = DhModel<double, 4, 4>;
using ArmModel = Model<double, 4, 4>;
using Kinematics = KinematicsData<double, 4, 4>;
using Dynamics = DynamicsData<double, 4, 4>;
using State = FloatingBaseState<double, 4>;

/// Angle in (-pi, pi].
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
/// Rotation about z of a planar attitude.
double yaw(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// The straight path with minimum-jerk timing: zero velocity and acceleration at both ends.
struct Path {
  Eigen::Vector2d start, end;
  double time;
  void at(double t, Eigen::Vector2d& p, Eigen::Vector2d& v) const {
    const double s = std::clamp(t / time, 0.0, 1.0);
    const double f = s * s * s * (10 - 15 * s + 6 * s * s), df = 30 * s * s * (1 - s) * (1 - s) / time;
    p = start + f * (end - start);
    v = df * (end - start);
  }
};

/// Base yaw rate and end-effector twist through the desired-reaction maneuver (Eq. 46-49, base
/// rows: yaw rate; task rows: end-effector yaw rate, x, y velocity), then joint torques from
/// computed torque (floating-base inverse dynamics plus PD) on the integrated joint reference.
class Controller {
 public:
  Controller(const Arm& arm, const Options& o, const Path& path)
      : arm_(arm), options_(o), path_(path), drm_(arm.model, drm_options(arm, o)),
        joints_(arm.model, joint_options(o)) {}

  /// Torques to hold over the next control period dt, from the measured state x at time t
  /// (kin holds its kinematics). false when a call failed.
  bool update(const ArmModel& model, Kinematics& kin, Dynamics& dyn, const State& x, double t, double dt,
              Eigen::Vector4d& torques) {
    const Eigen::Vector3d p = point_on_body(kin, 4, arm_.end_effector.p);
    Eigen::Vector2d p_ref, v_ref;
    path_.at(t, p_ref, v_ref);
    Vector6<double> task = Vector6<double>::Zero();
    task(2) = options_.orientation_gain * wrap(0.0 - yaw(kin.R[4] * arm_.end_effector.R));
    task.segment<2>(3) = v_ref + options_.path_gain * (p_ref - p.head<2>());
    // Pointing: phi = direction base CoM -> end-effector; its rate from the commanded
    // end-effector velocity and the measured base velocity, plus feedback on the heading.
    const Eigen::Vector2d d = p.head<2>() - x.base_position.head<2>();
    const Eigen::Vector2d d_rate = task.segment<2>(3) - x.base_velocity.segment<2>(3);
    const double phi = std::atan2(d.y(), d.x());
    const double phi_rate = (d.x() * d_rate.y() - d.y() * d_rate.x()) / d.squaredNorm();
    Vector6<double> base = Vector6<double>::Zero();
    base(2) = phi_rate + options_.pointing_gain * wrap(phi - yaw(kin.R[0]));
    // M' = H0 u0 + H0m um, the momentum the maneuver must respect (zero here, measured anyway):
    // the base rows of H u are [angular momentum about r0, base frame; linear momentum], O(n).
    Vector6<double> momentum;
    momentum << kin.R[0].transpose() * angular_momentum(model, kin, kin.r[0]), linear_momentum(model, kin);
    const Eigen::Vector4d rates = drm_(model, kin, dyn, base, task, momentum);
    if (!started_) {
      q_des_ = x.joint_positions;
      rates_previous_ = rates;
      started_ = true;
    }
    const Eigen::Vector4d accelerations = (rates - rates_previous_) / dt;  // backward difference
    rates_previous_ = rates;
    const bool ok = joints_(model, kin, dyn, x.joint_positions, q_des_, rates, accelerations, Vector6<double>::Zero(),
                            Matrix6N<double, 4>::Zero());
    q_des_ += dt * rates;
    torques = joints_.torques();
    return ok && torques.allFinite();
  }

  double determinant() const { return drm_.determinant_magnitude(); }

 private:
  static ReactionManeuverOptions<double> drm_options(const Arm& arm, const Options& o) {
    ReactionManeuverOptions<double> d;
    d.body = 4;
    d.point = arm.end_effector.p;
    d.base_rows << 0, 0, 1, 0, 0, 0;  // base yaw rate
    d.task_rows << 0, 0, 1, 1, 1, 0;  // end-effector yaw rate, x and y velocity
    d.max_gain = o.max_gain;
    return d;
  }
  static ComputedTorqueOptions<double, 4> joint_options(const Options& o) {
    ComputedTorqueOptions<double, 4> c;
    c.stiffness.setConstant(o.joint_stiffness);
    c.damping.setConstant(o.joint_damping);
    return c;
  }

  const Arm& arm_;
  Options options_;
  Path path_;
  ReactionManeuver<double, 4> drm_;
  ComputedTorque<double, 4> joints_;
  Eigen::Vector4d q_des_ = Eigen::Vector4d::Zero(), rates_previous_ = Eigen::Vector4d::Zero();
  bool started_ = false;
};

/// Everything the log and the summary read from a state (kin holds its kinematics).
Sample observe(const Arm& arm, const Kinematics& kin, const Path& path, const State& x, double t) {
  Sample s;
  s.time = t;
  s.state = x;
  const Eigen::Vector3d p = point_on_body(kin, 4, arm.end_effector.p);
  Eigen::Vector2d v_ref;
  path.at(t, s.reference, v_ref);
  s.end_effector = p.head<2>();
  s.end_effector_yaw = yaw(kin.R[4] * arm.end_effector.R);
  s.path_error = (s.end_effector - s.reference).norm();
  s.orientation_error = wrap(s.end_effector_yaw);
  const Eigen::Vector2d d = s.end_effector - x.base_position.head<2>();
  s.pointing_error = wrap(std::atan2(d.y(), d.x()) - yaw(kin.R[0]));
  for (std::size_t i = 0; i < 4; ++i) s.arm_points[i] = kin.r_joint[i + 1].head<2>();
  s.arm_points[4] = s.end_effector;
  s.linear_momentum = linear_momentum(arm.model, kin);
  s.angular_momentum = angular_momentum(arm.model, kin, Eigen::Vector3d::Zero());
  return s;
}

Timing timing(std::vector<double>& us) {
  Timing t;
  if (us.empty()) return t;
  std::sort(us.begin(), us.end());
  // nearest rank: the smallest value with at least a fraction f of the samples at or below it
  const auto at = [&](double f) {
    const auto rank = static_cast<std::size_t>(std::ceil(f * double(us.size())));
    return us[std::clamp<std::size_t>(rank, 1, us.size()) - 1];
  };
  t.median = at(0.5);
  t.p99 = at(0.99);
  t.max = us.back();
  return t;
}

long steps_of(double seconds, double rate) { return std::lround(seconds * rate); }

}  // namespace

std::string check(const Options& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.duration)) return "duration must be a positive number of seconds";
  if (!positive(o.path_time)) return "path time must be a positive number of seconds";
  if (!positive(o.plant_rate) || !positive(o.control_rate)) return "rates must be positive (Hz)";
  if (o.control_rate > o.plant_rate) return "the control rate cannot exceed the plant rate";
  const double ratio = o.plant_rate / o.control_rate;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    return "the plant rate must be a whole multiple of the control rate (torques change on plant steps)";
  if (steps_of(o.duration, o.plant_rate) < 1) return "duration shorter than one plant step";
  if (!o.path_end.allFinite()) return "path end must be finite";
  if (o.path_start.hasNaN() && !o.path_start.array().isNaN().all()) return "give both coordinates of the path start";
  if (!o.initial_joints.allFinite()) return "initial joints must be finite";
  const Arm arm = nps_arm();
  for (int i = 0; i < 4; ++i) {
    const auto& limits = arm.model.body(i + 1).limits;
    if (o.initial_joints(i) < limits.lower || o.initial_joints(i) > limits.upper)
      return "initial joint " + std::to_string(i + 1) + " is outside its limits";
  }
  if (std::isinf(o.initial_base_yaw)) return "initial base yaw must be finite";
  for (double g : {o.path_gain, o.orientation_gain, o.pointing_gain, o.joint_stiffness, o.joint_damping})
    if (!std::isfinite(g) || g < 0) return "gains must be finite and not negative";
  if (!positive(o.max_gain)) return "max gain must be positive";
  return {};
}

Summary run(const Options& o, const std::function<void(const Sample&)>& log) {
  Summary sum;
  if (std::string e = check(o); !e.empty()) {
    sum.error = e;
    return sum;
  }
  const Arm arm = nps_arm();
  const ArmModel& model = arm.model;
  FloatingBasePlant<double, 4> plant(model);
  FloatingBasePlant<double, 4>::Forces forces;
  State x;
  x.joint_positions = o.initial_joints;
  plant.update(model, x);
  const double yaw0 = std::isnan(o.initial_base_yaw)
                          ? -yaw(plant.kinematics().R[4] * arm.end_effector.R)  // end-effector at 0 deg
                          : o.initial_base_yaw;
  x.base_attitude = Eigen::Quaterniond(Eigen::AngleAxisd(yaw0, Eigen::Vector3d::UnitZ()));
  plant.update(model, x);
  Path path{o.path_start, o.path_end, o.path_time};
  if (path.start.hasNaN()) path.start = point_on_body(plant.kinematics(), 4, arm.end_effector.p).head<2>();
  sum.path_start = path.start;
  sum.path_end = path.end;

  Controller controller(arm, o, path);
  Kinematics kin(model);  // the controller's own (a flight computer does not share the plant's)
  Dynamics dyn(model);
  const double h = 1.0 / o.plant_rate, dt = 1.0 / o.control_rate;
  const long steps = steps_of(o.duration, o.plant_rate), per_control = std::lround(o.plant_rate / o.control_rate);
  sum.convergence_time = o.pointing_gain > 0 ? 5.0 / o.pointing_gain : o.duration;

  std::vector<double> control_us, plant_us;
  control_us.reserve(static_cast<std::size_t>(steps / per_control + 1));
  plant_us.reserve(static_cast<std::size_t>(steps));
  const Sample first = observe(arm, plant.kinematics(), path, x, 0.0);
  sum.pointing_error_initial = std::abs(first.pointing_error);
  sum.pointing_error_after = sum.convergence_time < o.duration ? 0.0 : kNaN;  // NaN: never settled
  sum.min_determinant = kNaN;  // until the first control step
  const auto limit_margins = [&](const State& s) {
    for (int i = 0; i < 4; ++i) {
      const auto& limits = model.body(i + 1).limits;
      const double margin = std::min(s.joint_positions(i) - limits.lower, limits.upper - s.joint_positions(i));
      if (sum.joint_limit_joint == 0 || margin < sum.joint_limit_margin) {
        sum.joint_limit_margin = margin;
        sum.joint_limit_joint = i + 1;
      }
    }
  };
  limit_margins(x);
  double squared_error = 0;
  using Clock = std::chrono::steady_clock;
  const auto micros = [](Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); };
  const Clock::time_point wall_start = Clock::now();

  for (long k = 0; k < steps; ++k) {
    const double t = double(k) * h;
    if (k % per_control == 0) {
      const auto c0 = Clock::now();
      update_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions, x.base_velocity,
                        x.joint_rates);
      const bool ok = controller.update(model, kin, dyn, x, t, dt, forces.joints);
      control_us.push_back(micros(Clock::now() - c0));
      ++sum.control_steps;
      if (!ok) {
        sum.error = "controller failed at t = " + std::to_string(t) + " s";
        break;
      }
      sum.min_determinant = std::isnan(sum.min_determinant) ? controller.determinant()
                                                            : std::min(sum.min_determinant, controller.determinant());
      sum.peak_torque = std::max(sum.peak_torque, forces.joints.cwiseAbs().maxCoeff());
      if (log) {
        Sample s = observe(arm, plant.kinematics(), path, x, t);
        s.torques = forces.joints;
        s.determinant = controller.determinant();
        log(s);
      }
    }
    const auto p0 = Clock::now();
    const bool ok = plant.step(model, x, h, forces);
    const auto p1 = Clock::now();
    plant_us.push_back(micros(p1 - p0));
    ++sum.plant_steps;
    if (!ok || !x.joint_positions.allFinite()) {
      sum.error = "plant dynamics failed at t = " + std::to_string(t) + " s";
      break;
    }
    if (o.realtime) {
      const auto deadline = wall_start + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(double(k + 1) * h));
      const auto now = Clock::now();
      if (now > deadline) {  // late: count it and go on at once (the loop catches up)
        ++sum.deadline_misses;
        sum.worst_lateness = std::max(sum.worst_lateness, micros(now - deadline));
      } else {
        std::this_thread::sleep_until(deadline);
      }
    }
    // figures of the summary, at every plant step
    const double t_next = double(k + 1) * h;
    plant.update(model, x);
    const Sample s = observe(arm, plant.kinematics(), path, x, t_next);
    sum.path_error_max = std::max(sum.path_error_max, s.path_error);
    squared_error += s.path_error * s.path_error;
    sum.orientation_error_max = std::max(sum.orientation_error_max, std::abs(s.orientation_error));
    if (t_next >= sum.convergence_time && !std::isnan(sum.pointing_error_after))
      sum.pointing_error_after = std::max(sum.pointing_error_after, std::abs(s.pointing_error));
    limit_margins(x);
    sum.linear_momentum_drift = std::max(sum.linear_momentum_drift, (s.linear_momentum - first.linear_momentum).norm());
    sum.angular_momentum_drift =
        std::max(sum.angular_momentum_drift, (s.angular_momentum - first.angular_momentum).norm());
    const Eigen::Vector3d tilt = x.base_attitude.toRotationMatrix().col(2) - Eigen::Vector3d::UnitZ();
    sum.out_of_plane = std::max({sum.out_of_plane, std::abs(x.base_position.z()), tilt.norm(),
                                 x.base_velocity.head<2>().cwiseAbs().maxCoeff(), std::abs(x.base_velocity(5))});
    if (k + 1 == steps && log) {
      Sample last = s;
      last.torques = forces.joints;
      last.determinant = controller.determinant();
      log(last);
    }
  }
  sum.path_error_rms = sum.plant_steps > 0 ? std::sqrt(squared_error / double(sum.plant_steps)) : 0;
  sum.base_travel = x.base_position.norm();
  sum.base_rotation = wrap(yaw(x.base_rotation()) - yaw0);
  sum.control_step = timing(control_us);
  sum.plant_step = timing(plant_us);
  sum.ok = sum.error.empty();
  return sum;
}

}  // namespace spart::nps_fss
