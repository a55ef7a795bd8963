// The `spart` command line as a user runs it: `spart eval` on every SPART reference file's model
// and inputs against the file's outputs (SPART's own values), `spart info`, and the exit status
// and message of bad input and bad usage.
#include "../support/paths.hpp"
#include "../support/reference.hpp"
#include "../support/scratch.hpp"
#include "spart/version.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>

namespace spart::test::cli {  // named: the file shares a unity build with others

std::string program_path();  // program_path.cpp

namespace {

struct ProgramRun {
  int status = -1;
  std::string out, err;
};

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `spart ARGS` with stdout and stderr to files.
ProgramRun spart(const std::string& args) {
  const auto& dir = scratch_dir();
  const std::string command = "'" + program_path() + "' " + args + " > '" + (dir / "out").string() + "' 2> '" +
                              (dir / "err").string() + "'";
  const int raw = std::system(command.c_str());
  ProgramRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(dir / "out");
  r.err = read_file(dir / "err");
  return r;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = scratch_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string reference_file(const std::string& name) { return reference_dir() + "/" + name + ".json"; }
std::string urdf_file(const std::string& name) { return data_dir() + "/models/" + name + ".urdf"; }

TEST(SpartEval, EveryReferenceStateMatchesSpart) {
  const std::vector<std::string> keys = {"RJ",  "RL",   "rJ",       "rL",       "e",    "g",    "t0",       "tL",
                                         "t0dot", "tLdot", "I0",     "Im",       "M0_tilde", "Mm_tilde", "H0", "H0m",
                                         "Hm",  "C0",   "C0m",      "Cm0",      "Cm",   "N",    "Ndot",     "r_com",
                                         "J0",  "Jm",   "J0dot",    "Jmdot",    "tau0_ID", "taum_ID", "taum_FID",
                                         "u0dot_FID", "u0dot_FD", "umdot_FD"};
  int compared = 0;
  for (const std::string& name : reference_names()) {
    const ReferenceFile f = load_reference(name);
    int k = 0;
    for (const auto& st : f.json["states"]) {
      const std::string state = write_temp(name + std::to_string(k++) + ".json", st["inputs"].dump());
      const ProgramRun r = spart("eval '" + reference_file(name) + "' --state '" + state + "'");
      ASSERT_EQ(r.status, 0) << name << ": " << r.err;
      const nlohmann::json out = nlohmann::json::parse(r.out);
      for (const std::string& key : keys) {
        ASSERT_TRUE(out.contains(key)) << key;
        const auto& expected = st["outputs"][key];
        const bool is_stack = key == "RJ" || key == "RL" || key == "Im" || key == "Mm_tilde";
        if (is_stack) {
          const auto a = stack(out[key]), b = stack(expected);
          ASSERT_EQ(a.size(), b.size()) << name << " " << key;
          for (std::size_t i = 0; i < a.size(); ++i) SPART_EXPECT_NEAR_REL(a[i], b[i], 1e-9, name + " " + key);
        } else {
          SPART_EXPECT_NEAR_REL(matrix(out[key]), matrix(expected), 1e-9, name + " " + key);
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(SpartEval, WhatSelectsAndMissingInputsAreZero) {
  const std::string state = write_temp("partial.json", R"({"qm": [0.1, 0.2, 0.3]})");
  const ProgramRun r = spart("eval '" + reference_file("SC_3DoF") + "' --state '" + state + "' --what t0,H0");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(matrix(out["t0"]), Eigen::MatrixXd::Zero(6, 1));  // u0 missing: the base at rest
  EXPECT_EQ(matrix(out["H0"]).rows(), 6);
}

TEST(SpartEval, HinvInvertsH) {
  // Hinv is not in SPART's files: checked against the H that spart eval prints beside it (the
  // printed digits round-trip the doubles). Hinv H - 1 is round-off, cond(H) eps, far below
  // 1e-11 on this arm (the library's tests measure it: tests/dynamics/inverse_inertia_test.cpp);
  // a wrong key or layout is off by O(1).
  const std::string state = write_temp("hinv.json", R"({"qm": [0.1, -0.4, 0.3], "u0": [0.1, 0, 0, 0, 0, 0]})");
  const ProgramRun r = spart("eval '" + reference_file("SC_3DoF") + "' --state '" + state + "' --what Hinv,H0,H0m,Hm");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  const Eigen::MatrixXd Hinv = matrix(out["Hinv"]);
  ASSERT_EQ(Hinv.rows(), 9);
  ASSERT_EQ(Hinv.cols(), 9);
  Eigen::MatrixXd H(9, 9);
  H << matrix(out["H0"]), matrix(out["H0m"]), matrix(out["H0m"]).transpose(), matrix(out["Hm"]);
  EXPECT_LT((Hinv * H - Eigen::MatrixXd::Identity(9, 9)).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(SpartEval, DerivativesKeys) {
  // The derivative keys, against what spart eval prints beside them: dtau_dudot is H,
  // dudot_dtau its inverse, and dudot_dq = -H^-1 dtau_dq when the state's accelerations are
  // forward dynamics' (fed back in a second run). Round-off only, as in HinvInvertsH; a wrong
  // key, layout or evaluation point is off by O(1).
  const std::string model = reference_file("SC_3DoF");
  const char* base_state = R"("qm": [0.1, -0.4, 0.3], "u0": [0.1, 0, 0.2, 0, 0.1, 0], "um": [0.2, -0.1, 0.3], "taum": [0.5, -0.2, 0.1])";
  const std::string state = write_temp("deriv.json", std::string("{") + base_state + "}");
  const ProgramRun r = spart("eval '" + model + "' --state '" + state +
                             "' --what dtau_dq,dtau_du,dtau_dudot,dudot_dq,dudot_du,dudot_dtau,H0,H0m,Hm,u0dot_FD,umdot_FD,"
                             "ok_FD,ok_FID,ok_Hinv,ok_dudot");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  for (const char* flag : {"ok_FD", "ok_FID", "ok_Hinv", "ok_dudot"}) {  // the calls' success, as booleans
    ASSERT_TRUE(out[flag].is_boolean()) << flag << ": " << out[flag].dump();
    EXPECT_TRUE(out[flag].get<bool>()) << flag;
  }
  for (const char* key : {"dtau_dq", "dtau_du", "dtau_dudot", "dudot_dq", "dudot_du", "dudot_dtau"}) {
    ASSERT_EQ(matrix(out[key]).rows(), 9) << key;
    ASSERT_EQ(matrix(out[key]).cols(), 9) << key;
  }
  Eigen::MatrixXd H(9, 9);
  H << matrix(out["H0"]), matrix(out["H0m"]), matrix(out["H0m"]).transpose(), matrix(out["Hm"]);
  EXPECT_LT((matrix(out["dtau_dudot"]) - H).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  EXPECT_LT((matrix(out["dudot_dtau"]) * H - Eigen::MatrixXd::Identity(9, 9)).cwiseAbs().maxCoeff(), 1e-11);
  const auto list = [](const Eigen::MatrixXd& v) {
    std::string s;
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + nlohmann::json(v(i)).dump();
    return "[" + s + "]";
  };
  const std::string at_fd = write_temp("deriv_fd.json", std::string("{") + base_state + ", \"u0dot\": " +
                                                            list(matrix(out["u0dot_FD"])) + ", \"umdot\": " +
                                                            list(matrix(out["umdot_FD"])) + "}");
  const ProgramRun r2 = spart("eval '" + model + "' --state '" + at_fd + "' --what dtau_dq,dtau_du");
  ASSERT_EQ(r2.status, 0) << r2.err;
  const nlohmann::json out2 = nlohmann::json::parse(r2.out);
  const Eigen::MatrixXd Hinv = matrix(out["dudot_dtau"]);
  const Eigen::MatrixXd dq = -Hinv * matrix(out2["dtau_dq"]), du = -Hinv * matrix(out2["dtau_du"]);
  EXPECT_LT((matrix(out["dudot_dq"]) - dq).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, dq.cwiseAbs().maxCoeff()));
  EXPECT_LT((matrix(out["dudot_du"]) - du).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, du.cwiseAbs().maxCoeff()));
}

TEST(SpartLinearize, OneStepAndItsLinearization) {
  // x_next in the state file's layout (it reads back as a state), A (12 + 2n square) and B
  // (12 + 2n x 6 + n). For semi-implicit Euler the velocities after the step are u + h FD(x),
  // with FD from spart eval on the same state: an independent check of the evaluation point and
  // of the forces held (round-off only; a wrong force or step is off by O(h)).
  const std::string model = reference_file("SC_3DoF");
  const std::string state = write_temp("lin.json", R"({"qm": [0.1, -0.4, 0.3], "u0": [0.1, 0, 0.2, 0, 0.1, 0],
      "um": [0.2, -0.1, 0.3], "taum": [0.5, -0.2, 0.1], "tau0": [0, 0, 0.1, 0.2, 0, 0], "u0dot": [1, 2, 3, 4, 5, 6]})");
  const ProgramRun e = spart("eval '" + model + "' --state '" + state + "' --what u0dot_FD,umdot_FD");
  ASSERT_EQ(e.status, 0) << e.err;
  const nlohmann::json fd = nlohmann::json::parse(e.out);
  for (const char* integrator : {"rk4", "euler"}) {
    const ProgramRun r = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05 --integrator " + integrator);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json out = nlohmann::json::parse(r.out);
    EXPECT_EQ(matrix(out["A"]).rows(), 18);
    EXPECT_EQ(matrix(out["A"]).cols(), 18);
    EXPECT_EQ(matrix(out["B"]).rows(), 18);
    EXPECT_EQ(matrix(out["B"]).cols(), 9);
    const std::string next = write_temp(std::string("next_") + integrator + ".json", out["x_next"].dump());
    EXPECT_EQ(spart("eval '" + model + "' --state '" + next + "' --what r_com").status, 0) << integrator;
    if (std::string(integrator) == "euler") {
      const Eigen::VectorXd u0 = matrix(out["x_next"]["u0"]), um = matrix(out["x_next"]["um"]);
      Eigen::VectorXd u0_expected(6), um_expected(3);
      u0_expected << 0.1, 0, 0.2, 0, 0.1, 0;
      um_expected << 0.2, -0.1, 0.3;
      u0_expected += 0.05 * matrix(fd["u0dot_FD"]);
      um_expected += 0.05 * matrix(fd["umdot_FD"]);
      EXPECT_LT((u0 - u0_expected).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT((um - um_expected).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
  // the default integrator is the plant's RK4
  const ProgramRun d = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05");
  const ProgramRun k = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05 --integrator rk4");
  EXPECT_EQ(d.out, k.out);
  // semi-implicit-euler is the name, euler the same step
  const ProgramRun named = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05 --integrator semi-implicit-euler");
  const ProgramRun alias = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05 --integrator euler");
  ASSERT_EQ(named.status, 0) << named.err;
  EXPECT_EQ(named.out, alias.out);
  // a free-floating base: B keeps the joint-torque columns, the last n of the flying base's
  const ProgramRun floating = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05 --floating-base");
  ASSERT_EQ(floating.status, 0) << floating.err;
  const Eigen::MatrixXd B_floating = matrix(nlohmann::json::parse(floating.out)["B"]);
  const Eigen::MatrixXd B = matrix(nlohmann::json::parse(d.out)["B"]);
  ASSERT_EQ(B_floating.rows(), 18);
  ASSERT_EQ(B_floating.cols(), 3);
  EXPECT_EQ(B_floating, B.rightCols(3));
  EXPECT_EQ(nlohmann::json::parse(floating.out)["A"], nlohmann::json::parse(d.out)["A"]);
}

TEST(SpartLinearize, ThrustAndWrenchesFixedInTheirBodies) {
  // The base turned 90 deg about z: a thrust of 0.2 N along the base's x is 0.2 N along inertial
  // y, and the base wrench likewise. Semi-implicit Euler evaluates the forces once, at the
  // start, so the body frames on the first state step exactly as the inertial forces on the
  // second, and B's thrust columns are the inertial ones times R0 (round-off only). RK4
  // evaluates them along the step, where the body-fixed thrust turns with the spinning base.
  const std::string model = reference_file("SC_3DoF");
  const std::string turned = R"("R0": [[0, -1, 0], [1, 0, 0], [0, 0, 1]], "qm": [0.1, -0.4, 0.3], "um": [0.2, -0.1, 0.3],
      "u0": [0.1, 0, 0.2, 0, 0.1, 0], "taum": [0.5, -0.2, 0.1], )";
  const std::string body =
      write_temp("lin_body.json", "{" + turned + R"("tau0": [0, 0, 0.1, 0.2, 0, 0], "wF0": [0, 0.05, 0, 0.3, 0, 0]})");
  const std::string inertial =
      write_temp("lin_inertial.json", "{" + turned + R"("tau0": [0, 0, 0.1, 0, 0.2, 0], "wF0": [-0.05, 0, 0, 0, 0.3, 0]})");
  const auto run = [&](const std::string& state, const std::string& options) {
    const ProgramRun r = spart("linearize '" + model + "' --state '" + state + "' --dt 0.05 " + options);
    EXPECT_EQ(r.status, 0) << options << "\n" << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  };
  const nlohmann::json jb = run(body, "--integrator euler --thrust-frame body --wrench-frame body");
  const nlohmann::json ji = run(inertial, "--integrator euler --thrust-frame inertial");
  ASSERT_TRUE(jb.contains("B") && ji.contains("B"));
  for (const char* key : {"u0", "um", "r0", "qm"})
    EXPECT_LT((matrix(jb["x_next"][key]) - matrix(ji["x_next"][key])).cwiseAbs().maxCoeff(), 1e-14) << key;
  Eigen::Matrix3d R0;
  R0 << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::MatrixXd Bb = matrix(jb["B"]).middleCols(3, 3), Bi = matrix(ji["B"]).middleCols(3, 3);
  EXPECT_LT((Bb - Bi * R0).cwiseAbs().maxCoeff(), 1e-14 * Bi.cwiseAbs().maxCoeff());
  EXPECT_GT((Bb - Bi).cwiseAbs().maxCoeff(), 0.1 * Bi.cwiseAbs().maxCoeff());  // the frame matters
  const nlohmann::json thrust_only = run(body, "--integrator euler --thrust-frame body");  // wF0 read as inertial
  ASSERT_TRUE(thrust_only.contains("x_next"));
  EXPECT_GT((matrix(thrust_only["x_next"]["u0"]) - matrix(ji["x_next"]["u0"])).cwiseAbs().maxCoeff(), 1e-6);
  const nlohmann::json rk4_body = run(body, "--thrust-frame body"), rk4_inertial = run(inertial, "");
  ASSERT_TRUE(rk4_body.contains("x_next") && rk4_inertial.contains("x_next"));
  EXPECT_GT((matrix(rk4_body["x_next"]["u0"]) - matrix(rk4_inertial["x_next"]["u0"])).cwiseAbs().maxCoeff(), 1e-9);
  // the default is inertial; a frame that is neither is refused
  EXPECT_EQ(run(inertial, "--thrust-frame inertial --wrench-frame inertial"), rk4_inertial);
  EXPECT_EQ(spart("linearize '" + model + "' --state '" + body + "' --dt 0.05 --thrust-frame base").status, 2);
  EXPECT_EQ(spart("linearize '" + model + "' --state '" + body + "' --dt 0.05 --wrench-frame link").status, 2);
}

TEST(SpartLinearize, BadInputAndUsage) {
  const std::string model = reference_file("SC_3DoF");
  const std::string good = write_temp("lin_good.json", R"({"qm": [0.1, 0.2, 0.3]})");
  const std::string bad = write_temp("lin_bad.json", R"({"qm": [0.1, 0.2]})");
  const ProgramRun r = spart("linearize '" + model + "' --state '" + bad + "' --dt 0.1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("'qm' has 2 rows"), std::string::npos) << r.err;
  EXPECT_EQ(spart("linearize '" + model + "' --state '" + good + "'").status, 2);  // no --dt
  EXPECT_EQ(spart("linearize '" + model + "' --state '" + good + "' --dt -0.1").status, 2);
  EXPECT_EQ(spart("linearize '" + model + "' --state '" + good + "' --dt 0.1 --integrator rk2").status, 2);
  EXPECT_EQ(spart("linearize '" + model + "' --state /nonexistent.json --dt 0.1").status, 1);
}

TEST(SpartEval, BadStatesAreRefusedNamingTheInput) {
  const std::string model = reference_file("SC_3DoF");  // 3 coordinates, 5 links
  const std::pair<const char*, const char*> cases[] = {
      {R"({"qm": [0.1, 0.2]})", "'qm' has 2 rows"},
      {R"({"qm": [0.1, "x", 0.3]})", "'qm' has a non-number"},
      {R"({"u0": [0, 0, 0, 0, 0, 1e999]})", "1e999"},  // JSON has no infinity: a parse error
      {R"({"wFm": [[0, 0, 0, 0, 0]]})", "'wFm' has 1 rows"},
      {R"({"R0": [[1, 0], [0, 1]]})", "'R0' has 2 rows"},
      {R"({"qdot": [0, 0, 0]})", "unknown input 'qdot'"},
      {R"({"qm": [0.1, 0.2, )", "not valid JSON"},
      {R"([1, 2, 3])", "not a JSON object"},
  };
  for (const auto& [text, message] : cases) {
    const std::string state = write_temp("bad.json", text);
    const ProgramRun r = spart("eval '" + model + "' --state '" + state + "'");
    EXPECT_EQ(r.status, 1) << text;
    EXPECT_NE(r.err.find(message), std::string::npos) << text << " -> " << r.err;
    EXPECT_TRUE(r.out.empty()) << text;
  }
}

TEST(SpartCli, InfoListsBodiesJointsAndCoordinates) {
  const ProgramRun r = spart("info '" + reference_file("kuka_iiwa") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("7 joint coordinates"), std::string::npos) << r.out;
  const ProgramRun j = spart("info --json '" + reference_file("kuka_iiwa") + "'");
  ASSERT_EQ(j.status, 0) << j.err;
  const nlohmann::json d = nlohmann::json::parse(j.out);
  const ReferenceFile f = load_reference("kuka_iiwa");
  EXPECT_EQ(d["degrees_of_freedom"]["joints"], 7);
  ASSERT_EQ(d["bodies"].size(), static_cast<std::size_t>(f.robot.model.num_bodies()));
  for (int b = 1; b < f.robot.model.num_bodies(); ++b) {
    const auto& body = d["bodies"][static_cast<std::size_t>(b)];
    EXPECT_EQ(body["parent"], f.robot.model.body(b).parent);
    EXPECT_EQ(body["name"], f.robot.body_names[static_cast<std::size_t>(b)]);
    EXPECT_DOUBLE_EQ(body["mass"].get<double>(), f.robot.model.body(b).mass);
  }
  EXPECT_EQ(d["coordinates"].size(), 7u);
}

TEST(SpartCli, ExitStatusOfBadInputAndBadUsage) {
  EXPECT_EQ(spart("info /no/such/file.json").status, 1);
  EXPECT_EQ(spart("info '" + write_temp("garbage.json", "{robot") + "'").status, 1);
  const std::string empty_robot = write_temp("arm.urdf", "<robot name=\"r\"/>");
  const ProgramRun urdf = spart("info '" + empty_robot + "'");
  EXPECT_EQ(urdf.status, 1);
  EXPECT_NE(urdf.err.find(empty_robot + ": "), std::string::npos) << urdf.err;
  EXPECT_EQ(spart("info '" + write_temp("arm.txt", "") + "'").status, 1);  // unknown format
  EXPECT_EQ(spart("").status, 2);
  EXPECT_EQ(spart("frobnicate").status, 2);
  EXPECT_EQ(spart("eval '" + reference_file("SC_3DoF") + "'").status, 2);  // --state is required
  const std::string state = write_temp("empty.json", "{}");
  const ProgramRun what = spart("eval '" + reference_file("SC_3DoF") + "' --state '" + state + "' --what H0,Hx");
  EXPECT_EQ(what.status, 2);
  EXPECT_NE(what.err.find("unknown output 'Hx'"), std::string::npos) << what.err;
  // a usage error even when the state is bad too
  const std::string bad = write_temp("bad_and_what.json", R"({"qm": [1]})");
  EXPECT_EQ(spart("eval '" + reference_file("SC_3DoF") + "' --state '" + bad + "' --what Hx").status, 2);
  // the model's file is named once
  const std::string garbage = write_temp("garbage2.json", "{robot");
  const ProgramRun g = spart("info '" + garbage + "'");
  EXPECT_EQ(g.err.find(garbage), g.err.rfind(garbage)) << g.err;
  EXPECT_EQ(spart("info --help").status, 0);
}

/// `spart --version` prints spart/version.hpp's version (also the CMake package's) and exits 0.
TEST(SpartCli, VersionPrintsTheLibraryVersion) {
  const ProgramRun r = spart("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string("spart ") + spart::version + "\n");
  EXPECT_EQ(std::string(spart::version), std::to_string(SPART_VERSION_MAJOR) + "." +
                                             std::to_string(SPART_VERSION_MINOR) + "." +
                                             std::to_string(SPART_VERSION_PATCH));
  EXPECT_EQ(std::string(spart::version), SPART_PACKAGE_VERSION);
}

/// The URDF route from the command line: SPART's URDF models give SPART's numbers.
TEST(SpartEval, UrdfModelsMatchSpart) {
  for (const std::string name : {"SC_3DoF", "kuka_iiwa", "ManiSat_2Arm_2_2"}) {
    const ReferenceFile f = load_reference(name);
    const auto& st = f.json["states"][0];
    const std::string state = write_temp(name + "_urdf.json", st["inputs"].dump());
    const ProgramRun r = spart("eval --quiet '" + urdf_file(name) + "' --state '" + state + "' --what H0,Hm,N,umdot_FD");
    ASSERT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
    const nlohmann::json out = nlohmann::json::parse(r.out);
    for (const char* key : {"H0", "Hm", "N", "umdot_FD"})
      SPART_EXPECT_NEAR_REL(matrix(out[key]), matrix(st["outputs"][key]), 1e-9, name + " " + key);
  }
  // --strict-inertia refuses SPART's planar model, naming the body; --spart-inertia (the
  // default, kept so that old command lines work) and no flag load it with the same warning.
  const ProgramRun strict = spart("info --strict-inertia '" + urdf_file("ManiSat_2Arm_2_2") + "'");
  EXPECT_EQ(strict.status, 1);
  EXPECT_NE(strict.err.find("base link 'Base-Spacecraft' (body 0): inertia"), std::string::npos) << strict.err;
  EXPECT_NE(strict.err.find("refused by the strict mass-property check"), std::string::npos) << strict.err;
  const ProgramRun plain = spart("info '" + urdf_file("ManiSat_2Arm_2_2") + "'");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_NE(plain.err.find("spart: warning: " + urdf_file("ManiSat_2Arm_2_2") +
                           ": base link 'Base-Spacecraft' (body 0): inertia: inertia matrix is not positive definite"),
            std::string::npos) << plain.err;
  const ProgramRun alias = spart("info --spart-inertia '" + urdf_file("ManiSat_2Arm_2_2") + "'");
  EXPECT_EQ(alias.status, 0);
  EXPECT_EQ(alias.out, plain.out);
  EXPECT_EQ(alias.err, plain.err);
  // The same words for the SPART robot struct of the same model.
  const ProgramRun json = spart("info '" + reference_file("ManiSat_2Arm_2_2") + "'");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_NE(json.err.find("base link 'Base-Spacecraft' (body 0): inertia: inertia matrix is not positive definite (a "
                          "principal moment is zero): loaded as given (the strict mass-property check refuses it)"),
            std::string::npos) << json.err;
  EXPECT_EQ(spart("info --strict-inertia '" + reference_file("ManiSat_2Arm_2_2") + "'").status, 1);
  EXPECT_TRUE(spart("info --quiet '" + reference_file("ManiSat_2Arm_2_2") + "'").err.empty());
}

TEST(SpartCli, StatesWithAnR0ThatIsNotARotationAreRefused) {
  // The same rule in eval and linearize: R0^T R0 = 1 within sqrt(epsilon) and det +1.
  const std::string model = reference_file("SC_3DoF");
  for (const auto& [name, R0] : std::vector<std::pair<std::string, std::string>>{
           {"scaled", "[[1,0,0],[0,2,0],[0,0,1]]"},
           {"zero", "[[0,0,0],[0,0,0],[0,0,0]]"},
           {"reflection", "[[1,0,0],[0,1,0],[0,0,-1]]"},
           {"typed with 4 digits", "[[0.7071,-0.7071,0],[0.7071,0.7071,0],[0,0,1]]"}}) {
    const std::string state = write_temp("r0.json", "{\"R0\": " + R0 + "}");
    for (const std::string command : {"eval", "linearize"}) {
      const ProgramRun r = spart(command + " '" + model + "' --state '" + state + "'" + (command == "linearize" ? " --dt 0.01" : ""));
      EXPECT_EQ(r.status, 1) << command << " " << name;
      EXPECT_NE(r.err.find("'R0' is not a rotation matrix"), std::string::npos) << command << " " << name << ": " << r.err;
    }
  }
  // a rotation to round-off (the reference files' R0 come from angles) is taken
  const std::string rotation = write_temp("r0.json", "{\"R0\": [[0.6,-0.8,0],[0.8,0.6,0],[0,0,1]]}");
  EXPECT_EQ(spart("eval '" + model + "' --state '" + rotation + "' --what r_com").status, 0);
  EXPECT_EQ(spart("linearize '" + model + "' --state '" + rotation + "' --dt 0.01").status, 0);
}

TEST(SpartCli, UsageMessagesSayWhatIsExpected) {
  const std::string model = reference_file("SC_3DoF"), state = write_temp("s.json", "{}");
  for (const char* dt : {"0", "-1", "abc", "1e999", "inf"}) {
    const ProgramRun r = spart("linearize '" + model + "' --state '" + state + "' --dt " + dt);
    EXPECT_EQ(r.status, 2) << dt;
    EXPECT_NE(r.err.find("must be a positive number of seconds"), std::string::npos) << dt << ": " << r.err;
    EXPECT_LT(r.err.size(), 400u) << r.err;  // not CLI11's 300-digit range
  }
  // --what: spaces around the names are fine; an unknown name lists the valid ones
  const ProgramRun spaced = spart("eval '" + model + "' --state '" + state + "' --what 't0, r_com'");
  ASSERT_EQ(spaced.status, 0) << spaced.err;
  const nlohmann::json out = nlohmann::json::parse(spaced.out);
  EXPECT_TRUE(out.contains("t0") && out.contains("r_com") && out.size() == 2u) << spaced.out;
  const ProgramRun unknown = spart("eval '" + model + "' --state '" + state + "' --what t0,rcom");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown output 'rcom' (the outputs: RJ,RL,"), std::string::npos) << unknown.err;
  EXPECT_NE(spart("eval --help").out.find("RJ,RL,rJ"), std::string::npos);
  // a joint vector for a model without joints: the count in words
  const std::string qm = write_temp("qm.json", "{\"qm\": [0.1, 0.2, 0.3]}");
  const ProgramRun none = spart("eval --quiet '" + urdf_file("Simple_Spacecraft") + "' --state '" + qm + "'");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("'qm' has 3 rows, expected 0 x 1 (the model has no joint coordinates)"), std::string::npos) << none.err;
  const ProgramRun three = spart("eval '" + model + "' --state '" + write_temp("qm2.json", "{\"qm\": [0.1]}") + "'");
  EXPECT_NE(three.err.find("(the model has 3 joint coordinates)"), std::string::npos) << three.err;
}

TEST(SpartCli, InfoColumnsStayInLineWithLongNames) {
  const std::string long_name = "a_joint_with_a_name_much_longer_than_the_column_was";
  const std::string urdf = write_temp("long.urdf",
      "<robot name='r'><link name='base'><inertial><mass value='10'/><inertia ixx='1' iyy='1' izz='1' ixy='0' ixz='0' "
      "iyz='0'/></inertial></link><link name='l1'><inertial><mass value='1'/><inertia ixx='0.1' iyy='0.1' izz='0.1' "
      "ixy='0' ixz='0' iyz='0'/></inertial></link><joint name='" + long_name + "' type='revolute'><parent link='base'/>"
      "<child link='l1'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' velocity='2' effort='30'/></joint></robot>");
  const ProgramRun r = spart("info '" + urdf + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string title, header, base, link;
  std::getline(lines, title);
  std::getline(lines, header);
  std::getline(lines, base);
  std::getline(lines, link);
  const auto type_column = header.find("type");
  ASSERT_NE(type_column, std::string::npos) << r.out;
  EXPECT_EQ(link.find("revolute"), type_column) << r.out;  // the type starts under its heading
  EXPECT_EQ(link.find(long_name), header.find("joint")) << r.out;
  EXPECT_NE(header.find("[rad|m]"), std::string::npos) << r.out;  // the limits' units
  EXPECT_NE(r.out.find("coordinates (qm order, from 0): 0:" + long_name), std::string::npos) << r.out;
}

TEST(SpartCli, InfoOfAUrdf) {
  const ProgramRun r = spart("info '" + urdf_file("SC_3DoF") + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Chaser: 5 links, 3 joint coordinates"), std::string::npos) << r.out;
  // numbered from 0, as in --json and C++
  EXPECT_NE(r.out.find("coordinates (qm order, from 0): 0:Joint_1 1:Joint_2 2:Joint_3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" -inf inf inf inf"), std::string::npos) << r.out;  // SPART's joints have no <limit>
  EXPECT_NE(r.err.find("warning: "), std::string::npos);  // ... and say so
  const ProgramRun kuka = spart("info --json '" + urdf_file("kuka_iiwa") + "'");
  ASSERT_EQ(kuka.status, 0) << kuka.err;
  const nlohmann::json d = nlohmann::json::parse(kuka.out);
  EXPECT_DOUBLE_EQ(d["bodies"][1]["joint"]["limits"]["upper"].get<double>(), 2.96705972839);  // the URDF text
  EXPECT_DOUBLE_EQ(d["bodies"][1]["joint"]["limits"]["effort"].get<double>(), 300);
}

TEST(SpartCodegen, WritesAHeaderAndRefusesBadNames) {
  const std::string out = write_temp("chaser_model.hpp", "");
  const ProgramRun r = spart("codegen '" + urdf_file("SC_3DoF") + "' --name chaser -o '" + out + "' --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string header = read_file(out);
  EXPECT_NE(header.find("namespace chaser {"), std::string::npos);
  EXPECT_NE(header.find("using Model = spart::Model<Scalar, num_coordinates, num_links>;"), std::string::npos);
  EXPECT_NE(header.find("inline constexpr int num_coordinates = 3;"), std::string::npos);
  const ProgramRun to_stdout = spart("codegen '" + urdf_file("SC_3DoF") + "' --name chaser -o - --quiet");
  EXPECT_EQ(to_stdout.out, header);
  // each refusal says why: not an identifier, a keyword, a namespace the header uses, reserved
  for (const auto& [bad, why] : std::vector<std::pair<std::string, std::string>>{
           {"2fast", "not a C++ identifier"}, {"a-b", "not a C++ identifier"}, {"class", "is a C++ keyword"},
           {"namespace", "is a C++ keyword"}, {"spart", "a namespace the generated header uses"},
           {"a__b", "reserved"}}) {
    const ProgramRun b = spart("codegen '" + urdf_file("SC_3DoF") + "' --name '" + bad + "' -o -");
    EXPECT_EQ(b.status, 2) << bad;
    EXPECT_NE(b.err.find(why), std::string::npos) << b.err;
  }
  EXPECT_EQ(spart("codegen '" + urdf_file("SC_3DoF") + "' -o -").status, 2);  // --name is required
  EXPECT_EQ(spart("codegen /no/such.urdf --name x -o -").status, 1);
  EXPECT_EQ(spart("codegen '" + urdf_file("SC_3DoF") + "' --name x -o /no/such/dir/x.hpp --quiet").status, 1);
  EXPECT_EQ(spart("codegen --help").status, 0);
  EXPECT_EQ(spart("codegen '" + urdf_file("SC_3DoF") + "' --name a__b -o -").status, 2);  // reserved
  EXPECT_NE(header.find("#ifdef chaser\n#error"), std::string::npos);  // a macro of that name is refused
  const ProgramRun none = spart("codegen --quiet '" + urdf_file("Simple_Spacecraft") + "' --name s -o -");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("the model has no moving joint"), std::string::npos) << none.err;
  // A full disk on standard output is an error, not a silent success.
  const int full = std::system(("'" + program_path() + "' codegen --quiet '" + urdf_file("SC_3DoF") +
                                "' --name chaser -o - > /dev/full 2> /dev/null").c_str());
  EXPECT_TRUE(WIFEXITED(full) && WEXITSTATUS(full) == 1) << full;
}

/// Names are bytes from the file: a Latin-1 name (not UTF-8) is replaced in JSON, not a crash.
/// Without its encoding declaration the file is not XML (XML is UTF-8 unless it says otherwise).
TEST(SpartCli, InfoJsonOfANameThatIsNotUtf8) {
  const std::string undeclared = write_temp("undeclared.urdf", "<robot name=\"caf\xe9\"/>");
  const ProgramRun refused = spart("info --json '" + undeclared + "'");
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.err.find("not well-formed (invalid token) at '\\xE9\"/>'"), std::string::npos) << refused.err;
  const std::string model = write_temp(
      "latin1.urdf", "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?><robot name=\"r\"><link name=\"caf\xe9\"><inertial><mass value=\"5\"/><inertia ixx=\"1\" ixy=\"0\" "
                     "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link></robot>");
  const ProgramRun r = spart("info --json '" + model + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json d = nlohmann::json::parse(r.out);
  EXPECT_EQ(d["bodies"][0]["name"], "caf\xef\xbf\xbd");  // U+FFFD
}

#ifdef SPART_HAVE_BENCH
/// `spart bench` as CI's smoke run: one JSON object in the layout of docs/performance.md, every
/// algorithm for the compiled chain and for a URDF on the runtime-sized path, sane statistics.
TEST(SpartBench, JsonSmokeRun) {
  // (the filter and --no-pinocchio keep the count independent of the compiled set)
  const ProgramRun r = spart("bench --no-pinocchio --filter '^chain1/[^/]+/double/|^kuka_iiwa/.*/dynamic/' "
                             "--model '" + urdf_file("kuka_iiwa") + "' --min-time 0.002 --rounds 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json d = nlohmann::json::parse(r.out);
  ASSERT_TRUE(d.contains("machine") && d.contains("results") && d.contains("fits")) << r.out;
  EXPECT_FALSE(d["machine"]["cpu"].get<std::string>().empty());
  const std::vector<std::string> algos = {"kinematics", "velocities", "jacobian", "H", "C", "id", "id_floating", "fd",
                                          "inverse_inertia", "fd_hsolve", "id_derivatives", "fd_derivatives",
                                          "linearize_rk4"};
  std::map<std::string, int> seen;  // model/path/scalar/algo
  for (const auto& x : d["results"]) {
    const std::string algo = x["algo"];
    EXPECT_NE(std::find(algos.begin(), algos.end(), algo), algos.end()) << algo;
    const double median = x["median_ns"], lo = x["min_ns"], hi = x["max_ns"];
    EXPECT_GT(lo, 0.0) << x.dump();
    EXPECT_LE(lo, median) << x.dump();
    EXPECT_LE(median, hi) << x.dump();
    EXPECT_GE(x["calls"].get<long long>(), 3) << x.dump();
    ++seen[x["model"].get<std::string>() + "/" + x["path"].get<std::string>() + "/" + x["scalar"].get<std::string>() +
           "/" + algo];
    EXPECT_EQ(x["n"].get<int>(), x["model"] == "chain1" ? 1 : 7) << x.dump();
  }
  for (const std::string& algo : algos) {
    EXPECT_EQ(seen["chain1/fixed/double/" + algo], 1) << algo;
    EXPECT_EQ(seen["kuka_iiwa/dynamic/double/" + algo], 1) << algo;
    EXPECT_EQ(seen["kuka_iiwa/dynamic/float/" + algo], 1) << algo;
  }
  EXPECT_EQ(d["results"].size(), 39u);
  EXPECT_TRUE(d["fits"].empty());  // one chain size: no slope
  // stderr is a file here, not a terminal: the progress count comes in whole lines
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("spart bench: 25 timed\nspart bench: 50 timed\n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("spart bench: 117 timed\n"), std::string::npos) << r.err;  // 39 cases, 3 rounds
  EXPECT_EQ(r.err.find("timedspart"), std::string::npos) << r.err;
}

TEST(SpartBench, QuietDropsTheProgressCount) {
  const ProgramRun r = spart("bench -q --filter '^chain1/fd/double' --min-time 0.001 --rounds 1 --csv");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("timed"), std::string::npos) << r.err;
}

TEST(SpartBench, CsvAndErrors) {
  const ProgramRun csv = spart("bench --filter '^chain1/fd/double' --min-time 0.001 --rounds 1 --csv");
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("model,n,algo,scalar,path,library,median_ns,min_ns,max_ns,calls\nchain1,1,fd,double,fixed,spart,", 0), 0u)
      << csv.out;
  const ProgramRun none = spart("bench --filter '^nothing' --rounds 1");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no case matches"), std::string::npos) << none.err;
  EXPECT_EQ(spart("bench --filter '(' --rounds 1").status, 2);
  EXPECT_EQ(spart("bench --json --csv").status, 2);
  EXPECT_EQ(spart("bench --rounds 0").status, 2);
  // a model file with a compiled model's name: refused, not pooled with it
  const ProgramRun twice = spart("bench --model '" + urdf_file("kuka_iiwa") + "' --model '" +
                                 urdf_file("kuka_iiwa") + "' --no-sweep --rounds 1");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("two cases named kuka_iiwa/"), std::string::npos) << twice.err;
  const ProgramRun doubles = spart("bench --no-float --filter '^chain1/fd/' --min-time 0.001 --rounds 1 --csv");
  ASSERT_EQ(doubles.status, 0) << doubles.err;
  EXPECT_EQ(doubles.out.find(",float,"), std::string::npos) << doubles.out;
  const ProgramRun missing = spart("bench --model /no/such.urdf --no-sweep");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/no/such.urdf"), std::string::npos) << missing.err;
#ifdef SPART_BENCH_HAS_FIXED_CHAIN7
  // the release build times chain7 at both sizes in one run (docs/performance.md), in both scalars
  const ProgramRun both = spart("bench --no-pinocchio -q --filter '^chain7/fd_derivatives/' --min-time 0.001 --rounds 1 --csv");
  ASSERT_EQ(both.status, 0) << both.err;
  for (const char* row : {"\nchain7,7,fd_derivatives,double,fixed,spart,", "\nchain7,7,fd_derivatives,double,dynamic,spart,",
                          "\nchain7,7,fd_derivatives,float,fixed,spart,", "\nchain7,7,fd_derivatives,float,dynamic,spart,"})
    EXPECT_NE(both.out.find(row), std::string::npos) << row << " in\n" << both.out;
#endif
}
#endif

}  // namespace
}  // namespace spart::test::cli
