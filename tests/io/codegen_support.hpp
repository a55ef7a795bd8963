// Test support for the generated model headers: the runtime-loaded model of a test file and the
// comparison of every SPART quantity between fixed-size and runtime-sized algorithms.
#pragma once

#include "../support/paths.hpp"
#include "../support/random_models.hpp"
#include "../support/reference.hpp"
#include "spart/io/evaluate.hpp"
#include "spart/io/urdf.hpp"

#include <gtest/gtest.h>

namespace spart::test::codegen {

inline io::NamedModel runtime_model(const std::string& stem) {
  auto loaded = io::model_from_urdf_file(data_dir() + "/models/" + stem + ".urdf");
  EXPECT_TRUE(loaded.ok()) << loaded.error;
  return loaded.value;
}

/// Every SPART quantity at random states: fixed-size algorithms on the generated model
/// against runtime-sized ones on the loaded model. Both compute the same sums in possibly
/// different orders (Eigen's fixed and dynamic kernels): relative 1e-12 of each output's size.
template <class Generated>
void check_quantities(const char* stem, const Generated& generated) {
  const ModelXd runtime = runtime_model(stem).model;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    State s = random_state(rng, runtime.num_coordinates(), runtime.num_links());
    io::Outputs a = io::evaluate_kinematics(generated, s), b = io::evaluate_kinematics(runtime, s);
    io::Outputs ad = io::evaluate_dynamics(generated, s), bd = io::evaluate_dynamics(runtime, s);
    a.mat.insert(ad.mat.begin(), ad.mat.end());
    b.mat.insert(bd.mat.begin(), bd.mat.end());
    a.stacks.insert(ad.stacks.begin(), ad.stacks.end());
    b.stacks.insert(bd.stacks.begin(), bd.stacks.end());
    ASSERT_EQ(a.mat.size(), b.mat.size());
    ASSERT_GE(a.mat.size() + a.stacks.size(), 30u);
    for (const auto& [key, m] : b.mat) SPART_EXPECT_NEAR_REL(a.mat.at(key), m, 1e-12, std::string(stem) + " " + key);
    for (const auto& [key, list] : b.stacks)
      for (std::size_t k = 0; k < list.size(); ++k)
        SPART_EXPECT_NEAR_REL(a.stacks.at(key)[k], list[k], 1e-12, std::string(stem) + " " + key);
  }
}

}  // namespace spart::test::codegen
