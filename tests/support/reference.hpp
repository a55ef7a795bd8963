// Test support: SPART's reference values (tests/data/spart_reference) and comparisons.
#pragma once

#include "evaluate.hpp"
#include "spart/io/robot_json.hpp"

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace spart::test {

/// Folder with the copies of SPART's reference files (tests/data/spart_reference).
std::string reference_dir();
/// ../shared beside the checkout, or "" when absent.
std::string shared_dir();

struct ReferenceFile {
  std::string name;
  nlohmann::json json;
  io::NamedModel robot;
};

/// Names of the four reference files, without extension.
const std::vector<std::string>& reference_names();
ReferenceFile load_reference(const std::string& name);

/// Runs check(file, model, "fixed-size") with the file's model as a Model<double, N, NB>.
template <int N, int NB, class Check>
void check_fixed_size(const std::string& name, Check check) {
  const ReferenceFile f = load_reference(name);
  auto fixed = resize_model<N, NB>(f.robot.model);
  ASSERT_TRUE(fixed.ok()) << name;
  check(f, fixed.value, "fixed-size");
}

/// A MATLAB matrix stored as a list of rows (or a scalar).
Eigen::MatrixXd matrix(const nlohmann::json& v);
/// A MATLAB a x b x n array stored as a list of n matrices.
std::vector<Eigen::MatrixXd> stack(const nlohmann::json& v);

/// The inputs (R0, r0, qm, um, umdot, u0, u0dot) of one reference state.
State state_from_inputs(const nlohmann::json& inputs);

/// max |a - b| <= rel * max|b| (+ a floor of 1e-300 so an all-zero reference needs an exact 0).
::testing::AssertionResult near_relative(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, double rel);

}  // namespace spart::test

#define SPART_EXPECT_NEAR_REL(actual, expected, rel, what) \
  EXPECT_TRUE(::spart::test::near_relative((actual), (expected), (rel))) << (what)
