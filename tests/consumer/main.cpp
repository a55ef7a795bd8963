#include <spart/spart.hpp>
#ifdef HAVE_SPART_IO
#include <spart/io/robot_json.hpp>
#endif

#include <cmath>
#include <cstdio>

int main() {
  const auto arm = spart::nps_arm();
  spart::KinematicsData<double, 4> data(arm.model);
  spart::forward_kinematics(arm.model, data, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector4d::Zero());
  // Stretched out along x: the last CoM is at 0.375 + 3 * 0.5 + 0.25 = 2.125 m.
  std::printf("last link CoM x = %.3f\n", data.r[4].x());
#ifdef HAVE_SPART_IO
  if (spart::io::robot_from_json_text("{").ok()) return 1;
#endif
  return std::abs(data.r[4].x() - 2.125) < 1e-12 ? 0 : 1;
}
