// Dynamics against SPART's own numbers (tests/data/spart_reference): every state of every
// file, composite inertias, H and C blocks, flying- and floating-base inverse dynamics,
// forward dynamics and H^-1 (against SPART's H), for the runtime-sized and the fixed-size model.
#include "../support/evaluate.hpp"
#include "../support/reference.hpp"

namespace spart::test {
namespace {

// SPART is self-consistent to ~1e-13 in these files (its own checks); the tolerance is 1e-9.
// H and C come here from other recursions than SPART's (same equations, other order of
// operations). Measured worst case over all files and states: 2.5e-14 relative (forward
// dynamics; cond(H) is 2.7e4 on kuka_iiwa's states). At 1e-15 the test fails, so it can.
constexpr double kRel = 1e-9;
// H^-1 times SPART's H (printed to 17 digits) is 1 to within cond(H) eps: cond(H) is 2.8e4 on
// kuka_iiwa's states; measured worst 1.3e-13 of the identity. 1e-11 leaves a factor 80.
constexpr double kInverseAbs = 1e-11;

const char* const kMatrixOutputs[] = {"M0_tilde", "H0",      "H0m",      "Hm",        "C0",       "C0m",
                                      "Cm0",      "Cm",      "tau0_ID",  "taum_ID",   "taum_FID", "u0dot_FID",
                                      "u0dot_FD", "umdot_FD"};

template <class Model>
void check_file(const ReferenceFile& f, const Model& model, const std::string& label) {
  const auto& states = f.json["states"];
  ASSERT_EQ(states.size(), 3u);
  for (std::size_t k = 0; k < states.size(); ++k) {
    const std::string where = f.name + " state " + std::to_string(k + 1) + " (" + label + ")";
    const State s = state_from_inputs(states[k]["inputs"]);
    const Outputs o = evaluate_dynamics(model, s);
    const auto& expected = states[k]["outputs"];
    for (const char* key : kMatrixOutputs) SPART_EXPECT_NEAR_REL(o.mat.at(key), matrix(expected[key]), kRel, where + " " + key);
    const auto ref = stack(expected["Mm_tilde"]);
    const auto& got = o.stacks.at("Mm_tilde");
    ASSERT_EQ(got.size(), ref.size()) << where;
    for (std::size_t i = 0; i < ref.size(); ++i)
      SPART_EXPECT_NEAR_REL(got[i], ref[i], kRel, where + " Mm_tilde[" + std::to_string(i + 1) + "]");
    // The Cholesky route solves the same equation.
    SPART_EXPECT_NEAR_REL(o.mat.at("u0dot_FDchol"), matrix(expected["u0dot_FD"]), kRel, where + " u0dot (Cholesky)");
    SPART_EXPECT_NEAR_REL(o.mat.at("umdot_FDchol"), matrix(expected["umdot_FD"]), kRel, where + " umdot (Cholesky)");
    EXPECT_EQ(o.mat.at("ok_FD")(0, 0), 1.0) << where;
    EXPECT_EQ(o.mat.at("ok_FID")(0, 0), 1.0) << where;
    EXPECT_EQ(o.mat.at("ok_FDchol")(0, 0), 1.0) << where;
    // H^-1 (an articulated-body recursion, no H formed) inverts SPART's H
    const Eigen::Index n = o.mat.at("Hinv").rows();
    Eigen::MatrixXd H(n, n);
    H << matrix(expected["H0"]), matrix(expected["H0m"]), matrix(expected["H0m"]).transpose(), matrix(expected["Hm"]);
    EXPECT_LT((o.mat.at("Hinv") * H - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), kInverseAbs) << where;
    EXPECT_EQ(o.mat.at("ok_Hinv")(0, 0), 1.0) << where;
  }
}

template <int N, int NB>
void check_fixed(const std::string& name) {
  check_fixed_size<N, NB>(name, [](const ReferenceFile& f, const auto& model, const std::string& label) {
    check_file(f, model, label);
  });
}

class SpartDynamicsReference : public ::testing::TestWithParam<std::string> {};

TEST_P(SpartDynamicsReference, RuntimeSizedModelMatchesEveryDynamicOutput) {
  const ReferenceFile f = load_reference(GetParam());
  check_file(f, f.robot.model, "runtime-sized");
}

INSTANTIATE_TEST_SUITE_P(AllFiles, SpartDynamicsReference, ::testing::ValuesIn(reference_names()));

TEST(SpartDynamicsReferenceFixed, SC_3DoF) { check_fixed<3, 5>("SC_3DoF"); }
TEST(SpartDynamicsReferenceFixed, KukaIiwa) { check_fixed<7, 7>("kuka_iiwa"); }
TEST(SpartDynamicsReferenceFixed, ManiSat) { check_fixed<4, 4>("ManiSat_2Arm_2_2"); }
TEST(SpartDynamicsReferenceFixed, DhPlanar) { check_fixed<4, 4>("DH_planar_4R"); }

}  // namespace
}  // namespace spart::test
