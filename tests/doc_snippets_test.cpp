// The code blocks of docs/control.md, docs/simulation.md and docs/analysis.md compile and run as written: CMake
// copies each block into the build tree and this file includes it with the context the text
// names (the NPS arm, its workspaces and a measured state).
#include <spart/spart.hpp>

#include <gtest/gtest.h>

namespace {

TEST(DocSnippets, ControlMd) {
  const auto arm = spart::nps_arm();
  const auto& model = arm.model;
  spart::KinematicsData<double, 4> kin(model);
  spart::DynamicsData<double, 4> dyn(model);
  const Eigen::Vector4d q(0.2, 1.0, 1.2, 0.8), qdot = Eigen::Vector4d::Zero(), q_des(0.25, 0.95, 1.2, 0.8);
  const spart::Vector6<double> u0 = spart::Vector6<double>::Zero();
  const Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d r0 = Eigen::Vector3d::Zero();
#include "control_md_snippet.inc"
  EXPECT_TRUE(configured);
  EXPECT_TRUE(ok);
  EXPECT_TRUE(rates.allFinite() && rates2.allFinite() && torques.allFinite() && joint_torques.allFinite());
  EXPECT_GT(thrusters.norm(), 0.0);  // the arm's motion needs a base force to cancel
}

TEST(DocSnippets, SimulationMd) {
#include "simulation_md_snippet.inc"
  EXPECT_TRUE(tip.allFinite());
  EXPECT_GT(x.base_velocity.norm(), 0.0);  // the torques moved the free base
}

TEST(DocSnippets, AnalysisMd) {
#include "analysis_md_snippet.inc"
  EXPECT_GT(km, 0.0);
  EXPECT_EQ(at_limit, 1);  // the line along -x; the other three end at a singularity
}

}  // namespace
