// spart-nps-fss: the desired-reaction maneuver of the NPS floating-simulator arm (SPART paper
// Sec. 4.1, Fig. 4) in closed loop: plant (RK4 on the O(n) forward dynamics) and controller
// (desired-reaction maneuver + computed torque) at their own rates. Writes a CSV log and
// prints a summary. See docs/nps_fss.md.
#include "maneuver.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

void write_header(std::FILE* f) {
  std::fputs("time,base_x,base_y,base_z,base_qx,base_qy,base_qz,base_qw,base_wx,base_wy,base_wz,base_vx,base_vy,"
             "base_vz,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4,ee_x,ee_y,ee_yaw,ref_x,ref_y,path_error,"
             "orientation_error,pointing_error,j1_x,j1_y,j2_x,j2_y,j3_x,j3_y,j4_x,j4_y,"
             "momentum_x,momentum_y,momentum_z,angular_momentum_x,angular_momentum_y,angular_momentum_z,det_G\n",
             f);
}

void write_row(std::FILE* f, const spart::nps_fss::Sample& s) {
  const auto& x = s.state;
  std::fprintf(f, "%.6f", s.time);
  const auto put = [&](double v) { std::fprintf(f, ",%.10g", v); };
  for (int i = 0; i < 3; ++i) put(x.base_position(i));
  for (int i = 0; i < 4; ++i) put(x.base_attitude.coeffs()(i));  // x, y, z, w
  for (int i = 0; i < 6; ++i) put(x.base_velocity(i));
  for (int i = 0; i < 4; ++i) put(x.joint_positions(i));
  for (int i = 0; i < 4; ++i) put(x.joint_rates(i));
  for (int i = 0; i < 4; ++i) put(s.torques(i));
  put(s.end_effector.x());
  put(s.end_effector.y());
  put(s.end_effector_yaw);
  put(s.reference.x());
  put(s.reference.y());
  put(s.path_error);
  put(s.orientation_error);
  put(s.pointing_error);
  for (std::size_t j = 0; j < 4; ++j) {
    put(s.arm_points[j].x());
    put(s.arm_points[j].y());
  }
  for (int i = 0; i < 3; ++i) put(s.linear_momentum(i));
  for (int i = 0; i < 3; ++i) put(s.angular_momentum(i));
  put(s.determinant);
  std::fputc('\n', f);
}

void print_summary(const spart::nps_fss::Options& o, const spart::nps_fss::Summary& s) {
  std::printf("NPS floating spacecraft simulator arm: desired-reaction maneuver (SPART paper Sec. 4.1)\n");
  std::printf("  path            (%.3f, %.3f) -> (%.3f, %.3f) m in %.1f s, end-effector at 0 deg\n", s.path_start.x(),
              s.path_start.y(), s.path_end.x(), s.path_end.y(), o.path_time);
  std::printf("  run             %.1f s: %ld plant steps at %g Hz, %ld control steps at %g Hz%s\n", o.duration,
              s.plant_steps, o.plant_rate, s.control_steps, o.control_rate, o.realtime ? ", paced to the wall clock" : "");
  std::printf("  path error      max %.3g mm, RMS %.3g mm\n", s.path_error_max * 1e3, s.path_error_rms * 1e3);
  std::printf("  orientation     max error %.3g deg\n", s.orientation_error_max * kDeg);
  if (std::isnan(s.pointing_error_after))
    std::printf("  base pointing   %.2f deg at start; n/a after convergence (the run ends before %.1f s)\n",
                s.pointing_error_initial * kDeg, s.convergence_time);
  else
    std::printf("  base pointing   %.2f deg at start, max %.3g deg after %.1f s\n", s.pointing_error_initial * kDeg,
                s.pointing_error_after * kDeg, s.convergence_time);
  std::printf("  joint limits    closest: joint %d, %.1f deg from its limit%s\n", s.joint_limit_joint,
              s.joint_limit_margin * kDeg, s.joint_limit_margin < 0 ? " (VIOLATED)" : "");
  std::printf("  momentum drift  linear %.2e kg m/s, angular %.2e kg m^2/s\n", s.linear_momentum_drift,
              s.angular_momentum_drift);
  std::printf("  base            drifted %.3f m, turned %.1f deg; out of plane %.1e\n", s.base_travel,
              s.base_rotation * kDeg, s.out_of_plane);
  std::printf("  maneuver        min |det G| %.2e, peak joint torque %.2f N m\n", s.min_determinant, s.peak_torque);
  std::printf("  compute [us]    control step median %.2f  p99 %.2f  max %.2f\n", s.control_step.median,
              s.control_step.p99, s.control_step.max);
  std::printf("                  plant step   median %.2f  p99 %.2f  max %.2f\n", s.plant_step.median, s.plant_step.p99,
              s.plant_step.max);
  if (o.realtime)
    std::printf("  deadlines       %ld of %ld plant steps missed (latest by %.0f us)\n", s.deadline_misses,
                s.plant_steps, s.worst_lateness);
}

}  // namespace

int main(int argc, char** argv) {
  spart::nps_fss::Options o;
  std::string output = "nps_fss.csv";
  std::vector<double> start, end{o.path_end.x(), o.path_end.y()};
  std::vector<double> joints{o.initial_joints.begin(), o.initial_joints.end()};
  CLI::App app{"Desired-reaction maneuver of the NPS floating spacecraft simulator arm (SPART paper Fig. 4)",
               "spart-nps-fss"};
  app.add_option("-d,--duration", o.duration, "run length [s]")->capture_default_str();
  app.add_option("--path-time", o.path_time, "travel time along the path [s]")->capture_default_str();
  app.add_option("--plant-rate", o.plant_rate, "plant (RK4) rate [Hz]")->capture_default_str();
  app.add_option("--control-rate", o.control_rate, "controller rate [Hz]; the plant rate must be a multiple")
      ->capture_default_str();
  app.add_option("--path-start", start, "path start x y [m] (default: where the end-effector starts)")->expected(2);
  app.add_option("--path-end", end, "path end x y [m]")->expected(2)->capture_default_str();
  app.add_option("--joints", joints, "initial joint angles [rad]")->expected(4)->capture_default_str();
  app.add_option("--base-yaw", o.initial_base_yaw, "initial base yaw [rad] (default: end-effector at 0 deg)");
  app.add_option("--path-gain", o.path_gain, "end-effector position feedback [1/s]")->capture_default_str();
  app.add_option("--orientation-gain", o.orientation_gain, "end-effector orientation feedback [1/s]")
      ->capture_default_str();
  app.add_option("--pointing-gain", o.pointing_gain, "base pointing feedback [1/s]")->capture_default_str();
  app.add_option("--joint-stiffness", o.joint_stiffness, "computed-torque stiffness [1/s^2]")->capture_default_str();
  app.add_option("--joint-damping", o.joint_damping, "computed-torque damping [1/s]")->capture_default_str();
  app.add_option("--max-gain", o.max_gain, "upper bound of k in the adjugate form (Eq. 48)")->capture_default_str();
  app.add_option("-o,--output", output, "CSV log (one row per control step; '' for none)")->capture_default_str();
  app.add_flag("--realtime", o.realtime, "pace the loop to the wall clock and count missed deadlines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // --help exits 0; a bad command line exits 2
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!start.empty()) o.path_start = Eigen::Vector2d(start[0], start[1]);
  o.path_end = Eigen::Vector2d(end[0], end[1]);
  o.initial_joints = Eigen::Vector4d(joints[0], joints[1], joints[2], joints[3]);
  if (const std::string problem = spart::nps_fss::check(o); !problem.empty()) {
    std::fprintf(stderr, "spart-nps-fss: %s\n", problem.c_str());
    return 2;
  }

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv(nullptr, std::fclose);
  if (!output.empty()) {
    csv.reset(std::fopen(output.c_str(), "w"));
    if (!csv) {
      std::fprintf(stderr, "spart-nps-fss: cannot write %s\n", output.c_str());
      return 2;
    }
    write_header(csv.get());
  }
  const auto summary = spart::nps_fss::run(o, [&](const spart::nps_fss::Sample& s) {
    if (csv) write_row(csv.get(), s);
  });
  print_summary(o, summary);
  if (csv) std::printf("  log             %s\n", output.c_str());
  if (!summary.ok) {
    std::fprintf(stderr, "spart-nps-fss: %s\n", summary.error.c_str());
    return 1;
  }
  return 0;
}
