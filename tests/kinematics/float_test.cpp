// The float instantiation (Cortex-M4F has a single-precision FPU only) against double.
#include "../support/evaluate.hpp"
#include "../support/reference.hpp"

namespace spart::test {
namespace {

// Tolerance, derived: unit round-off of float u = 2^-24 = 6e-8. Every output of the 7-joint
// arm is a chain of at most 7 frame compositions (3x3 products, 3 rounded multiply-adds per
// entry) on inputs already rounded to float, plus, for twists and twist rates, a sum of up to
// 7 joint contributions of similar depth. A first-order bound of 7 levels x ~10 roundings x u
// gives 4e-6 relative to the largest entry of each output; we assert 1e-5.
// Measured on this suite: worst 2.5e-7.
constexpr double kKinematicsFloatRel = 1e-5;

TEST(FloatInstantiation, SevenJointArmAgreesWithDouble) {
  const ReferenceFile f = load_reference("kuka_iiwa");
  const auto fixed = resize_model<7, 7>(f.robot.model);
  ASSERT_TRUE(fixed.ok());
  const Model<float, 7, 7> model_f = fixed.value.cast<float>();
  ASSERT_TRUE(validate(model_f, ValidationOptions{false}).ok());
  for (const auto& st : f.json["states"]) {
    const State s = state_from_inputs(st["inputs"]);
    const Outputs d = evaluate_kinematics(fixed.value, s);
    const Outputs fl = evaluate_kinematics(model_f, s);
    for (const auto& [key, value] : d.mat) SPART_EXPECT_NEAR_REL(fl.mat.at(key), value, kKinematicsFloatRel, "float " + key);
    for (const auto& [key, list] : d.stacks)
      for (std::size_t k = 0; k < list.size(); ++k)
        SPART_EXPECT_NEAR_REL(fl.stacks.at(key)[k], list[k], kKinematicsFloatRel, "float " + key);
  }
}

}  // namespace
}  // namespace spart::test
