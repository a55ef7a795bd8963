// Kinematics of the NPS floating-simulator arm (SPART paper Table 2) at a few poses, printed
// as a table: a first tutorial (the plant loop of the same arm is examples/nps_fss/).
#include <spart/spart.hpp>

#include <cstdio>

int main() {
  const auto arm = spart::nps_arm();
  const auto& model = arm.model;
  spart::KinematicsData<double, 4> data(model);
  constexpr double deg = 3.14159265358979323846 / 180.0;

  std::printf("NPS floating spacecraft simulator arm: base %.0f kg, 4 links of %.0f kg, total %.0f kg\n",
              model.base().mass, model.body(1).mass, model.total_mass());
  std::printf("joint limits [deg]:");
  for (int i = 1; i <= 4; ++i)
    std::printf("  J%d %+.0f..%+.0f", i, model.body(i).limits.lower / deg, model.body(i).limits.upper / deg);
  std::printf("\n\n");

  const double poses[3][4] = {{0, 0, 0, 0}, {30, -45, 60, -20}, {-90, 115, -115, 115}};
  for (const auto& pose : poses) {
    const Eigen::Vector4d qm = Eigen::Vector4d(pose[0], pose[1], pose[2], pose[3]) * deg;
    const Eigen::Vector4d um(0.1, -0.05, 0.2, 0.0);  // rad/s
    spart::forward_kinematics(model, data, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), qm);
    spart::velocities(model, data, spart::Vector6<double>::Zero(), um);
    const Eigen::Vector3d ee = spart::point_on_body(data, 4, arm.end_effector.p);
    Eigen::Matrix<double, 6, 6> J0;
    Eigen::Matrix<double, 6, 4> Jm;
    spart::jacobian(model, data, 4, ee, J0, Jm);
    const Eigen::Vector3d com = spart::center_of_mass(model, data);

    std::printf("q = [%+6.1f %+6.1f %+6.1f %+6.1f] deg, qdot = [%.2f %.2f %.2f %.2f] rad/s, base at rest\n",
                pose[0], pose[1], pose[2], pose[3], um(0), um(1), um(2), um(3));
    std::printf("  %-6s %9s %9s %9s %11s %9s %9s\n", "body", "x [m]", "y [m]", "yaw[deg]", "wz [rad/s]",
                "vx [m/s]", "vy [m/s]");
    for (int i = 0; i <= 4; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double yaw = std::atan2(data.R[k](1, 0), data.R[k](0, 0)) / deg;
      std::printf("  %-6s %9.4f %9.4f %9.2f %11.4f %9.4f %9.4f\n", i == 0 ? "base" : ("link" + std::to_string(i)).c_str(),
                  data.r[k].x(), data.r[k].y(), yaw, data.twist[k](2), data.twist[k](3), data.twist[k](4));
    }
    const Eigen::Vector2d ee_v = (Jm * um).segment<2>(3);
    std::printf("  end-effector at (%.4f, %.4f) m, velocity (%.4f, %.4f) m/s; system CoM (%.4f, %.4f) m\n\n", ee.x(),
                ee.y(), ee_v.x(), ee_v.y(), com.x(), com.y());
  }
  return 0;
}
