// Generated model headers (`spart codegen`, run at build time on every model in tests/data/models
// that has a moving joint; odd_names.urdf checks the escaping of names):
// each builds the runtime-loaded model bit for bit (double, and float as a cast of it). The
// quantities from the fixed-size algorithms are checked per model in generated files
// (codegen_quantities_<model>.cpp, one translation unit each, see tests/CMakeLists.txt).
#include "codegen_support.hpp"

#include "generated_models.inc"  // SPART_GENERATED(namespace, "file stem") for every model

#include <gtest/gtest.h>

namespace spart::test::codegen {
namespace {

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
    EXPECT_TRUE(generated.shape(i).recorded) << stem << " body " << i;  // make_model records the shapes
    EXPECT_EQ(generated.shape(i), runtime.shape(i)) << stem << " body " << i;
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
    { expect_same_body(single.body(i), expected.body(i), std::string(stem) + " float body " + std::to_string(i)); \
      EXPECT_EQ(single.shape(i), expected.shape(i)) << stem << " float body " << i; }                 \
  }
SPART_GENERATED_MODELS
#undef SPART_GENERATED


}  // namespace
}  // namespace spart::test::codegen
