// Kinematics against SPART's own numbers (tests/data/spart_reference, copied from
// ../shared/reference/spart): every state of every file, every kinematic output.
#include "../support/evaluate.hpp"
#include "../support/reference.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

namespace spart::test {
namespace {

// SPART is self-consistent to ~1e-13 in these files; round-off of a different but
// equivalent evaluation order stays well below 1e-12. The bound is the 1e-10 relative that
// docs/kinematics.md states.
constexpr double kRel = 1e-10;

const char* const kMatrixOutputs[] = {"rJ", "rL", "e", "g", "t0", "tL", "t0dot", "tLdot", "I0", "P0", "pm",
                                      "N", "Ndot", "r_com", "J0", "Jm", "J0dot", "Jmdot"};
const char* const kStackOutputs[] = {"RJ", "RL", "Im"};

void compare_all(const Outputs& o, const nlohmann::json& expected, double rel, const std::string& where) {
  for (const char* key : kMatrixOutputs) SPART_EXPECT_NEAR_REL(o.mat.at(key), matrix(expected[key]), rel, where + " " + key);
  for (const char* key : kStackOutputs) {
    const auto ref = stack(expected[key]);
    const auto& got = o.stacks.at(key);
    ASSERT_EQ(got.size(), ref.size()) << where << " " << key;
    for (std::size_t k = 0; k < ref.size(); ++k)
      SPART_EXPECT_NEAR_REL(got[k], ref[k], rel, where + " " + key + "[" + std::to_string(k + 1) + "]");
  }
}

template <class Model>
void check_file(const ReferenceFile& f, const Model& model, const std::string& label) {
  const auto& states = f.json["states"];
  ASSERT_EQ(states.size(), 3u);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const State s = state_from_inputs(states[k]["inputs"]);
    compare_all(evaluate_kinematics(model, s), states[k]["outputs"], kRel,
                f.name + " state " + std::to_string(k + 1) + " (" + label + ")");
  }
}

template <int N, int NB>
void check_fixed(const std::string& name) {
  check_fixed_size<N, NB>(name, [](const ReferenceFile& f, const auto& model, const std::string& label) {
    check_file(f, model, label);
  });
}

class SpartReference : public ::testing::TestWithParam<std::string> {};

TEST_P(SpartReference, RuntimeSizedModelMatchesEveryKinematicOutput) {
  const ReferenceFile f = load_reference(GetParam());
  ASSERT_EQ(f.robot.model.num_links(), f.json["robot"]["n_links_joints"].get<int>());
  check_file(f, f.robot.model, "runtime-sized");
}

INSTANTIATE_TEST_SUITE_P(AllFiles, SpartReference, ::testing::ValuesIn(reference_names()));

TEST(SpartReferenceFixed, SC_3DoF) { check_fixed<3, 5>("SC_3DoF"); }
TEST(SpartReferenceFixed, KukaIiwa) { check_fixed<7, 7>("kuka_iiwa"); }
TEST(SpartReferenceFixed, ManiSat) { check_fixed<4, 4>("ManiSat_2Arm_2_2"); }
TEST(SpartReferenceFixed, DhPlanar) { check_fixed<4, 4>("DH_planar_4R"); }

/// The DH test builds its model from meta.DH_data, not from the stored struct.
TEST(SpartReferenceDh, ModelFromDhTableMatches) {
  const ReferenceFile f = load_reference("DH_planar_4R");
  const auto& dh = f.json["meta"]["DH_data"];
  DhTable<double, Dynamic> table;
  table.rows.resize(dh["n"].get<std::size_t>());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& man = dh["man"][i];
    DhRow<double>& r = table.rows[i];
    r.type = static_cast<JointType>(man["type"].get<int>());
    r.d = man["DH"]["d"].get<double>();
    r.theta = man["DH"]["theta"].get<double>();
    r.a = man["DH"]["a"].get<double>();
    r.alpha = man["DH"]["alpha"].get<double>();
    r.com_to_next = matrix(man["b"]);
    r.mass = man["mass"].get<double>();
    r.inertia = matrix(man["I"]);
  }
  const Eigen::Matrix4d T = matrix(dh["base"]["T_L0_J1"]);
  table.base_to_first_joint = {T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>()};
  table.base_mass = dh["base"]["mass"].get<double>();
  table.base_inertia = matrix(dh["base"]["I"]);
  table.end_effector_theta = dh["EE"]["theta"].get<double>();
  table.end_effector_d = dh["EE"]["d"].get<double>();
  const auto built = model_from_dh(table);
  ASSERT_TRUE(built.ok()) << describe(built.error.code) << " at body " << built.error.body;
  SPART_EXPECT_NEAR_REL(built.value.end_effector.matrix(), matrix(f.json["meta"]["T_Ln_EE"]), 1e-15, "T_Ln_EE");
  check_file(f, built.value.model, "from DH table");
}

/// The NPS floating-simulator arm is the paper's exemplary system; SPART's DH_planar_4R
/// file was built from the same table, so the ready model reproduces it too.
TEST(SpartReferenceDh, NpsArmIsTheReferencePlanarArm) {
  const ReferenceFile f = load_reference("DH_planar_4R");
  check_file(f, nps_arm().model, "nps_arm()");
}

/// The copies in tests/data are the shared reference files, byte for byte.
TEST(ReferenceData, CopiesMatchShared) {
  const std::string shared = shared_dir();
  if (shared.empty()) GTEST_SKIP() << "../shared is not beside this checkout; the copies in tests/data are used alone";
  for (const auto& name : reference_names()) {
    auto read = [](const std::string& p) {
      std::ifstream in(p, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string a = read(reference_dir() + "/" + name + ".json");
    const std::string b = read(shared + "/reference/spart/" + name + ".json");
    EXPECT_FALSE(b.empty()) << name;
    EXPECT_EQ(a, b) << name << ": tests/data copy differs from ../shared";
  }
}

}  // namespace
}  // namespace spart::test
