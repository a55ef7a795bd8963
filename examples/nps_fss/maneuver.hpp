// The SPART paper's desired-reaction maneuver (Sec. 4.1, Fig. 4) on the NPS Floating
// Spacecraft Simulator arm: the end-effector follows a straight path at constant orientation
// (0 deg) while the arm's redundant degree of freedom keeps the base pointing at the
// end-effector; the base position is left free. Plant and controller run at their own rates.
#pragma once

#include <spart/spart.hpp>

#include <array>
#include <functional>
#include <limits>
#include <string>

namespace spart::nps_fss {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Options {
  double duration = 10.0;       ///< s, the whole run
  double path_time = 8.0;       ///< s, travel along the path (minimum-jerk timing); then held
  double plant_rate = 1000.0;   ///< Hz, RK4 steps of the plant
  double control_rate = 100.0;  ///< Hz, controller updates (torques held in between)
  /// Path end points (inertial x, y in m). NaN start: the end-effector's initial position.
  Eigen::Vector2d path_start{kNaN, kNaN};
  Eigen::Vector2d path_end{1.12, -1.30};
  /// Initial joint angles (rad); the base starts at the origin, at rest.
  Eigen::Vector4d initial_joints{0.161, -0.694, -0.007, 1.578};
  /// Initial base yaw (rad). NaN: the one that puts the end-effector at 0 deg.
  double initial_base_yaw = kNaN;
  double path_gain = 5.0;         ///< 1/s, end-effector position feedback
  double orientation_gain = 5.0;  ///< 1/s, end-effector orientation feedback
  double pointing_gain = 5.0;     ///< 1/s, base pointing feedback
  double joint_stiffness = 400.0; ///< 1/s^2, joint-level computed torque (20 rad/s, critically damped)
  double joint_damping = 40.0;    ///< 1/s
  double max_gain = 5e3;          ///< upper bound of k in the adjugate form (Eq. 48)
  bool realtime = false;          ///< pace the plant steps to the wall clock
};

/// Empty when the options are usable, else what is wrong with them.
std::string check(const Options& options);

/// One logged instant (every control step, and the end).
struct Sample {
  double time = 0;
  FloatingBaseState<double, 4> state;
  Eigen::Vector4d torques = Eigen::Vector4d::Zero();  ///< joint torques applied from this instant (end: the last ones)
  Eigen::Vector2d end_effector = Eigen::Vector2d::Zero();
  double end_effector_yaw = 0;
  Eigen::Vector2d reference = Eigen::Vector2d::Zero();  ///< where on the path it should be
  double path_error = 0;         ///< |end_effector - reference| (m)
  double orientation_error = 0;  ///< end-effector yaw - 0 (rad)
  double pointing_error = 0;     ///< base x axis vs direction base CoM -> end-effector (rad)
  /// Joint origins and end-effector in the plane (for plotting the arm).
  std::array<Eigen::Vector2d, 5> arm_points{};
  Eigen::Vector3d linear_momentum = Eigen::Vector3d::Zero();   ///< kg m/s
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  ///< about the inertial origin, kg m^2/s
  double determinant = 0;        ///< |det G| of the maneuver (distance from its singularities)
};

struct Timing {
  double median = 0, p99 = 0, max = 0;  ///< microseconds
};

struct Summary {
  bool ok = false;          ///< the run completed (no failed dynamics or controller call)
  std::string error;        ///< why not
  long control_steps = 0, plant_steps = 0;
  Eigen::Vector2d path_start = Eigen::Vector2d::Zero(), path_end = Eigen::Vector2d::Zero();
  double path_error_max = 0, path_error_rms = 0;  ///< m, over every plant step
  double orientation_error_max = 0;               ///< rad
  double convergence_time = 0;                    ///< s, 5 pointing time constants
  double pointing_error_initial = 0;              ///< rad
  double pointing_error_after = 0;  ///< rad, max after convergence_time (NaN: the run ended before)
  double joint_limit_margin = 0;  ///< rad, smallest distance to a limit (negative: violated)
  int joint_limit_joint = 0;      ///< which joint (1-based) came closest
  double linear_momentum_drift = 0, angular_momentum_drift = 0;  ///< max |M(t) - M(0)|
  double out_of_plane = 0;        ///< max |z|, |roll|, |pitch| and their rates: the table keeps it planar
  double base_travel = 0;         ///< m, how far the free base drifted
  double base_rotation = 0;       ///< rad, how far the base turned (final - initial yaw)
  double min_determinant = 0;     ///< smallest |det G| met (NaN: no control step ran)
  double peak_torque = 0;         ///< N m
  Timing control_step, plant_step;
  long deadline_misses = 0;       ///< realtime: plant steps that finished after their wall-clock deadline
  double worst_lateness = 0;      ///< realtime: the latest one finished this long after its deadline (us)
};

/// Runs the maneuver; log (optional) gets a Sample at every control step and at the end.
Summary run(const Options& options, const std::function<void(const Sample&)>& log = {});

}  // namespace spart::nps_fss
