// Generated model headers (`spart codegen`, run at build time on every model in tests/data/models
// that has a moving joint; odd_names.urdf checks the escaping of names):
// each builds the runtime-loaded model bit for bit (double, and float as a cast of it), and the
// fixed-size algorithms on it give the runtime-sized algorithms' numbers to round-off.
#include "../support/random_models.hpp"
#include "../support/reference.hpp"
#include "spart/io/evaluate.hpp"
#include "spart/io/urdf.hpp"

#include "generated_models.inc"  // SPART_GENERATED(namespace, "file stem") for every model

#include <gtest/gtest.h>

namespace spart::test::codegen {
namespace {

io::NamedModel runtime_model(const std::string& stem) {
  io::UrdfOptions o;
  o.spart_mass_properties = true;  // the generator ran with --spart-inertia too
  auto loaded = io::model_from_urdf_file(std::string(SPART_TEST_DATA_DIR) + "/models/" + stem + ".urdf", o);
  EXPECT_TRUE(loaded.ok()) << loaded.error;
  return loaded.value;
}

/// Bitwise equality of two bodies (every field; NaN cannot occur in a validated model).
template <class Scalar>
void expect_same_body(const Body<Scalar>& a, const Body<Scalar>& b, const std::string& where) {
  EXPECT_EQ(a.parent, b.parent) << where;
  EXPECT_EQ(a.joint, b.joint) << where;
  EXPECT_EQ(a.coordinate, b.coordinate) << where;
  EXPECT_TRUE(a.axis == b.axis) << where;
  EXPECT_TRUE(a.R_joint == b.R_joint) << where;
  EXPECT_TRUE(a.p_joint == b.p_joint) << where;
  EXPECT_TRUE(a.R_com == b.R_com) << where;
  EXPECT_TRUE(a.p_com == b.p_com) << where;
  EXPECT_EQ(a.mass, b.mass) << where;
  EXPECT_TRUE(a.inertia == b.inertia) << where;
  EXPECT_EQ(a.limits.lower, b.limits.lower) << where;
  EXPECT_EQ(a.limits.upper, b.limits.upper) << where;
  EXPECT_EQ(a.limits.velocity, b.limits.velocity) << where;
  EXPECT_EQ(a.limits.effort, b.limits.effort) << where;
}

template <class Generated>
void check_model(const char* stem, const Generated& generated, const char* const* body_names, const char* const* joint_names,
                 const char* const* coordinate_names) {
  const io::NamedModel named = runtime_model(stem);
  const ModelXd& runtime = named.model;
  ASSERT_EQ(generated.num_links(), runtime.num_links()) << stem;
  ASSERT_EQ(generated.num_coordinates(), runtime.num_coordinates()) << stem;
  for (int i = 0; i < runtime.num_bodies(); ++i) {
    expect_same_body(generated.body(i), runtime.body(i), std::string(stem) + " body " + std::to_string(i));
    EXPECT_EQ(body_names[i], named.body_names[static_cast<std::size_t>(i)]) << stem;
    EXPECT_EQ(joint_names[i], named.joint_names[static_cast<std::size_t>(i)]) << stem;
    if (runtime.body(i).moves() && i > 0) {
      EXPECT_EQ(coordinate_names[runtime.body(i).coordinate], named.joint_names[static_cast<std::size_t>(i)]) << stem;
    }
  }
}

#define SPART_GENERATED(ns, stem)                                                                    \
  TEST(Codegen, ns##_BuildsTheLoadedModel) {                                                         \
    check_model(stem, ns::make_model(), ns::body_names, ns::joint_names, ns::coordinate_names);      \
    const auto single = ns::make_model<float>();                                                     \
    const auto expected = runtime_model(stem).model.cast<float>();                                   \
    for (int i = 0; i < expected.num_bodies(); ++i)                                                  \
      expect_same_body(single.body(i), expected.body(i), std::string(stem) + " float body " + std::to_string(i)); \
  }
SPART_GENERATED_MODELS
#undef SPART_GENERATED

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

#define SPART_GENERATED(ns, stem) \
  TEST(Codegen, ns##_FixedSizeAlgorithmsMatchRuntimeSized) { check_quantities(stem, ns::make_model()); }
SPART_GENERATED_MODELS
#undef SPART_GENERATED

}  // namespace
}  // namespace spart::test::codegen
