#include <spart/spart.hpp>
#ifdef HAVE_SPART_IO
#include <spart/io/robot_json.hpp>
#include <spart/io/urdf.hpp>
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
  // URDF through the installed spart::io (urdfdom found by spart's package config).
  const auto urdf = spart::io::model_from_urdf_string(
      R"(<robot name="r"><link name="base"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" )"
      R"(iyz="0" izz="1"/></inertial></link><link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" )"
      R"(ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link><joint name="j" type="continuous"><parent link="base"/>)"
      R"(<child link="a"/></joint></robot>)");
  if (!urdf.ok() || urdf.value.model.num_coordinates() != 1) {
    std::printf("URDF: %s\n", urdf.error.c_str());
    return 1;
  }
#endif
  return std::abs(data.r[4].x() - 2.125) < 1e-12 ? 0 : 1;
}
