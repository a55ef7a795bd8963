// spart-lqr: the NPS floating-simulator arm on a flying base holds a configuration and recovers
// from a push on its end-effector, under a discrete LQR designed from spart's linearized plant
// step and under computed torque with base-reaction compensation. Prints the design and both
// controllers' settling times and peaks, and logs a CSV for plot.py. See docs/control.md.
#include "recovery.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace {

using spart::lqr_recovery::Method;
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

void write_header(std::FILE* f) {
  std::fputs("time,controller,base_x,base_y,q1,q2,q3,q4,base_wz,base_vx,base_vy,qd1,qd2,qd3,qd4,"
             "wheel_torque,force_x,force_y,tau1,tau2,tau3,tau4,yaw_error,ee_error_x,ee_error_y,"
             "joint_error1,joint_error2,joint_error3,joint_error4,push_x,push_y\n",
             f);
}

void write_row(std::FILE* f, Method m, const spart::lqr_recovery::Sample& s) {
  std::fprintf(f, "%.6f,%s", s.time, spart::lqr_recovery::name(m));
  const auto put = [&](double v) { std::fprintf(f, ",%.10g", v); };
  const auto& x = s.state;
  put(x.base_position.x());
  put(x.base_position.y());
  for (int i = 0; i < 4; ++i) put(x.joint_positions(i));
  for (int i = 2; i < 5; ++i) put(x.base_velocity(i));  // yaw rate, velocity x, y
  for (int i = 0; i < 4; ++i) put(x.joint_rates(i));
  for (int i = 0; i < 7; ++i) put(s.input(i));
  put(s.yaw_error);
  put(s.end_effector_error.x());
  put(s.end_effector_error.y());
  for (int i = 0; i < 4; ++i) put(s.joint_error(i));
  put(s.disturbance.x());
  put(s.disturbance.y());
  std::fputc('\n', f);
}

void print_design(const spart::lqr_recovery::Options& o, const spart::lqr_recovery::Design& d) {
  const double period = 1.0 / o.control_rate;
  std::printf("  LQR design      %d Riccati iterations; closed loop: spectral radius %.5f per %.0f ms "
              "(slowest time constant %.2f s)\n",
              d.iterations, d.spectral_radius, period * 1e3, -period / std::log(d.spectral_radius));
  std::printf("                  out-of-plane coupling of the linearization %.1e (planar blocks used)\n",
              d.out_of_plane_coupling);
}

void print_table(const spart::lqr_recovery::Options& o, const std::vector<Method>& methods,
                 const std::vector<spart::lqr_recovery::Summary>& sums) {
  std::printf("  %-28s", "");
  for (Method m : methods) std::printf("%16s", m == Method::lqr ? "LQR" : "computed torque");
  std::printf("\n");
  const auto row = [&](const char* label, auto value, const char* format) {
    std::printf("  %-28s", label);
    for (const auto& s : sums) std::printf(format, value(s));
    std::printf("\n");
  };
  using S = spart::lqr_recovery::Summary;
  std::printf("  %-28s", "settling time [s]");
  for (const auto& s : sums)
    if (std::isnan(s.settling_time))
      std::printf("%16s", "not settled");
    else
      std::printf("%16.2f", s.settling_time);
  std::printf("\n");
  row("peak base error [mm]", [](const S& s) { return s.peak_base_error * 1e3; }, "%16.2f");
  row("peak base yaw error [deg]", [](const S& s) { return s.peak_yaw_error * kDegPerRad; }, "%16.3f");
  row("peak end-effector error [mm]", [](const S& s) { return s.peak_end_effector_error * 1e3; }, "%16.2f");
  row("peak joint error [deg]", [](const S& s) { return s.peak_joint_error * kDegPerRad; }, "%16.3f");
  row("peak thruster force [N]", [](const S& s) { return s.peak_force; }, "%16.3f");
  row("peak wheel torque [N m]", [](const S& s) { return s.peak_wheel; }, "%16.3f");
  row("peak joint torque [N m]", [](const S& s) { return s.peak_joint_torque; }, "%16.3f");
  row("time saturated [%]", [](const S& s) { return s.saturated * 100; }, "%16.1f");
  row("thruster impulse [N s]", [](const S& s) { return s.thruster_impulse; }, "%16.3f");
  row("out of plane", [](const S& s) { return s.out_of_plane; }, "%16.1e");
  std::printf("  settled: base and end-effector within %.2g mm, yaw and joints within %.2g deg, to the end\n",
              o.settle_position * 1e3, o.settle_angle * kDegPerRad);
}

}  // namespace

int main(int argc, char** argv) {
  spart::lqr_recovery::Options o;
  std::string output = "lqr.csv", controller = "both";
  std::vector<double> impulse{o.impulse.x(), o.impulse.y()};
  std::vector<double> joints{o.hold_joints.begin(), o.hold_joints.end()};
  CLI::App app{"NPS floating-simulator arm on a flying base: LQR against computed torque after a push",
               "spart-lqr"};
  app.add_option("-d,--duration", o.duration, "run length [s]")->capture_default_str();
  app.add_option("--plant-rate", o.plant_rate, "plant (RK4) rate [Hz]")->capture_default_str();
  app.add_option("--control-rate", o.control_rate, "controller rate [Hz]; the plant rate must be a multiple")
      ->capture_default_str();
  app.add_option("--joints", joints, "hold configuration [rad]")->expected(4)->capture_default_str();
  app.add_option("--impulse", impulse, "push on the end-effector, inertial x y [N s]")->expected(2)
      ->capture_default_str();
  app.add_option("--push-time", o.disturbance_time, "when the push begins [s]")->capture_default_str();
  app.add_option("--pulse", o.pulse_time, "how long the push lasts [s]")->capture_default_str();
  app.add_option("--controller", controller, "which controllers to run")
      ->check(CLI::IsMember({"both", "lqr", "computed_torque"}))
      ->capture_default_str();
  app.add_option("--max-force", o.max_force, "thruster force limit per axis [N]")->capture_default_str();
  app.add_option("--max-wheel", o.max_wheel, "reaction-wheel torque limit [N m]")->capture_default_str();
  app.add_option("--max-joint-torque", o.max_joint_torque, "joint torque limit [N m]")->capture_default_str();
  app.add_option("--q-position", o.q_position, "LQR: acceptable base position error [m]")->capture_default_str();
  app.add_option("--q-attitude", o.q_attitude, "LQR: acceptable base yaw error [rad]")->capture_default_str();
  app.add_option("--q-joint", o.q_joint, "LQR: acceptable joint error [rad]")->capture_default_str();
  app.add_option("--q-velocity", o.q_velocity, "LQR: acceptable base speed [m/s]")->capture_default_str();
  app.add_option("--q-rate", o.q_rate, "LQR: acceptable base yaw and joint rates [rad/s]")->capture_default_str();
  app.add_option("--r-force", o.r_force, "LQR: acceptable thruster force [N]")->capture_default_str();
  app.add_option("--r-wheel", o.r_wheel, "LQR: acceptable wheel torque [N m]")->capture_default_str();
  app.add_option("--r-joint", o.r_joint, "LQR: acceptable joint torque [N m]")->capture_default_str();
  app.add_option("--base-stiffness", o.base_stiffness, "computed torque: base PD stiffness [1/s^2]")
      ->capture_default_str();
  app.add_option("--base-damping", o.base_damping, "computed torque: base PD damping [1/s]")->capture_default_str();
  app.add_option("--joint-stiffness", o.joint_stiffness, "computed torque: joint stiffness [1/s^2]")
      ->capture_default_str();
  app.add_option("--joint-damping", o.joint_damping, "computed torque: joint damping [1/s]")->capture_default_str();
  app.add_option("-o,--output", output, "CSV log (one row per control step and controller; '' for none)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // --help exits 0; a bad command line exits 2
    return app.exit(e) == 0 ? 0 : 2;
  }
  o.impulse = Eigen::Vector2d(impulse[0], impulse[1]);
  o.hold_joints = Eigen::Vector4d(joints[0], joints[1], joints[2], joints[3]);
  if (const std::string problem = spart::lqr_recovery::check(o); !problem.empty()) {
    std::fprintf(stderr, "spart-lqr: %s\n", problem.c_str());
    return 2;
  }
  std::vector<Method> methods;
  if (controller != "computed_torque") methods.push_back(Method::lqr);
  if (controller != "lqr") methods.push_back(Method::computed_torque);

  std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv(nullptr, std::fclose);
  if (!output.empty()) {
    csv.reset(std::fopen(output.c_str(), "w"));
    if (!csv) {
      std::fprintf(stderr, "spart-lqr: cannot write %s\n", output.c_str());
      return 2;
    }
    write_header(csv.get());
  }
  std::printf("NPS floating spacecraft simulator arm on a flying base: hold, push, recover\n");
  std::printf("  push            (%.3g, %.3g) N s on the end-effector over %.0f ms from t = %.2f s\n", o.impulse.x(),
              o.impulse.y(), o.pulse_time * 1e3, o.disturbance_time);
  std::printf("  run             %.1f s: plant at %g Hz, controllers at %g Hz\n", o.duration, o.plant_rate,
              o.control_rate);
  if (controller != "computed_torque") {
    const spart::lqr_recovery::Design d = spart::lqr_recovery::design(o);
    if (!d.ok) {
      std::fprintf(stderr, "spart-lqr: %s\n", d.error.c_str());
      return 1;
    }
    print_design(o, d);
  }
  std::vector<spart::lqr_recovery::Summary> sums;
  for (Method m : methods) {
    sums.push_back(spart::lqr_recovery::run(o, m, [&](const spart::lqr_recovery::Sample& s) {
      if (csv) write_row(csv.get(), m, s);
    }));
  }
  print_table(o, methods, sums);
  if (csv) std::printf("  log             %s\n", output.c_str());
  for (const auto& s : sums) {
    if (!s.ok) {
      std::fprintf(stderr, "spart-lqr: %s\n", s.error.c_str());
      return 1;
    }
  }
  return 0;
}
