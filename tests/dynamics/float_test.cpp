// Dynamics in float (Cortex-M4F has a single-precision FPU only) against double, on two
// 7-joint arms: SPART's kuka_iiwa and a random 7-link serial arm on a 150 kg spacecraft.
#include "../support/evaluate.hpp"
#include "../support/random_models.hpp"
#include "../support/reference.hpp"

#include <Eigen/Eigenvalues>

namespace spart::test {
namespace {

/// max |a - b| / max |b|
double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

double condition_number(const Eigen::MatrixXd& H) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  return es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
}

struct FloatErrors {
  double inertia = 0, convective = 0, inverse = 0, forward = 0, floating = 0, inverse_inertia = 0, cond = 0;
  double id_derivatives = 0, fd_derivatives = 0;
};

FloatErrors compare(const Model<double, 7, 7>& model, const State& s) {
  const Model<float, 7, 7> model_f = model.cast<float>();
  const Outputs d = evaluate_dynamics(model, s);
  const Outputs f = evaluate_dynamics(model_f, s);
  EXPECT_EQ(f.mat.at("ok_FD")(0, 0), 1.0);
  EXPECT_EQ(f.mat.at("ok_Hinv")(0, 0), 1.0);
  FloatErrors e;
  e.inertia = relative_error(f.mat.at("H"), d.mat.at("H"));
  e.convective = relative_error(f.mat.at("C"), d.mat.at("C"));
  Eigen::VectorXd tau_d(13), tau_f(13), fd_d(13), fd_f(13), fid_d(13), fid_f(13);
  tau_d << d.mat.at("tau0_ID"), d.mat.at("taum_ID");
  tau_f << f.mat.at("tau0_ID"), f.mat.at("taum_ID");
  fd_d << d.mat.at("u0dot_FD"), d.mat.at("umdot_FD");
  fd_f << f.mat.at("u0dot_FD"), f.mat.at("umdot_FD");
  fid_d << d.mat.at("u0dot_FID"), d.mat.at("taum_FID");
  fid_f << f.mat.at("u0dot_FID"), f.mat.at("taum_FID");
  e.inverse = relative_error(tau_f, tau_d);
  e.forward = relative_error(fd_f, fd_d);
  e.floating = relative_error(fid_f, fid_d);
  e.inverse_inertia = relative_error(f.mat.at("Hinv"), d.mat.at("Hinv"));
  EXPECT_EQ(f.mat.at("ok_dudot")(0, 0), 1.0);
  for (const char* key : {"dtau_dq", "dtau_du", "dtau_dudot"})
    e.id_derivatives = std::max(e.id_derivatives, relative_error(f.mat.at(key), d.mat.at(key)));
  for (const char* key : {"dudot_dq", "dudot_du", "dudot_dtau"})
    e.fd_derivatives = std::max(e.fd_derivatives, relative_error(f.mat.at(key), d.mat.at(key)));
  e.cond = condition_number(d.mat.at("H"));
  return e;
}

// Float's unit round-off is u = 6e-8. H, C and inverse dynamics are sums of products along
// paths of at most 7 bodies (each step a shift: a cross product, a few rounded multiply-adds)
// on inputs already rounded to float: a first-order bound of ~7 levels x ~20 roundings x u is
// ~1e-5 of the largest entry; measured worst 3.4e-7 (C, kuka_iiwa). Asserted: 3e-6.
constexpr double kFloatRel = 3e-6;
// Forward dynamics (and floating-base ID, which solves the 6x6 base block) also invert an
// inertia; the worst-case bound cond(H) u is 1.6e-3 on kuka_iiwa (cond 2.8e4) and 9e-5 on the
// spacecraft arm (cond 1.5e3), but the errors are far from it: measured worst 2.4e-6 (FD),
// 3.5e-6 (floating ID) and 7.7e-7 (H^-1), all on the spacecraft arm. Asserted: 3e-5.
constexpr double kFloatSolveRel = 3e-5;
// The forward-dynamics derivatives multiply H^-1 (error up to cond(H) u) by inverse dynamics'
// derivatives, whose largest entries (the base rows) are not where H^-1's are: measured worst
// 3.1e-5 of the largest entry on kuka_iiwa (cond 2.8e4; 5e-6 to 1.1e-5 on the spacecraft arm),
// against the worst-case 1.6e-3. Asserted: 2e-4.
constexpr double kFloatDerivativesRel = 2e-4;

void check(const Model<double, 7, 7>& model, const State& s, const std::string& where) {
  const FloatErrors e = compare(model, s);
  EXPECT_LT(e.inertia, kFloatRel) << where << " H";
  EXPECT_LT(e.convective, kFloatRel) << where << " C";
  EXPECT_LT(e.inverse, kFloatRel) << where << " inverse dynamics";
  EXPECT_LT(e.forward, kFloatSolveRel) << where << " forward dynamics, cond(H) = " << e.cond;
  EXPECT_LT(e.floating, kFloatSolveRel) << where << " floating-base inverse dynamics";
  EXPECT_LT(e.inverse_inertia, kFloatSolveRel) << where << " H^-1";
  EXPECT_LT(e.id_derivatives, kFloatRel) << where << " inverse-dynamics derivatives";
  EXPECT_LT(e.fd_derivatives, kFloatDerivativesRel) << where << " forward-dynamics derivatives";
  std::printf("%-28s cond(H) %8.2e  H %8.1e  C %8.1e  ID %8.1e  FD %8.1e  FID %8.1e  Hinv %8.1e  dID %8.1e  dFD %8.1e\n",
              where.c_str(), e.cond, e.inertia, e.convective, e.inverse, e.forward, e.floating, e.inverse_inertia,
              e.id_derivatives, e.fd_derivatives);
}

TEST(FloatDynamics, KukaIiwaAgreesWithDouble) {
  const ReferenceFile f = load_reference("kuka_iiwa");
  const auto fixed = resize_model<7, 7>(f.robot.model);
  ASSERT_TRUE(fixed.ok());
  int k = 0;
  for (const auto& st : f.json["states"]) check(fixed.value, state_from_inputs(st["inputs"]), "kuka_iiwa " + std::to_string(++k));
}

TEST(FloatDynamics, SpacecraftArmAgreesWithDouble) {
  std::mt19937 rng(77);
  const auto fixed = resize_model<7, 7>(random_tree({0, 1, 2, 3, 4, 5, 6}, rng, JointMix::revolute));
  ASSERT_TRUE(fixed.ok());
  for (int k = 0; k < 5; ++k) check(fixed.value, random_state(rng, 7, 7), "spacecraft arm " + std::to_string(k + 1));
}

}  // namespace
}  // namespace spart::test
