// The `spart` command line as a user runs it: `spart eval` on every SPART reference file's model
// and inputs against the file's outputs (SPART's own values), `spart info`, and the exit status
// and message of bad input and bad usage.
#include "../support/reference.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace spart::test::cli {  // named: the file shares a unity build with others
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
  const auto dir = std::filesystem::temp_directory_path() / ("spart_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string command = std::string("'") + SPART_CLI + "' " + args + " > '" + (dir / "out").string() + "' 2> '" +
                              (dir / "err").string() + "'";
  const int raw = std::system(command.c_str());
  ProgramRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(dir / "out");
  r.err = read_file(dir / "err");
  return r;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("spart_cli_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string reference_file(const std::string& name) { return reference_dir() + "/" + name + ".json"; }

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
  const ProgramRun urdf = spart("info '" + write_temp("arm.urdf", "<robot/>") + "'");
  EXPECT_EQ(urdf.status, 1);
  EXPECT_NE(urdf.err.find("URDF"), std::string::npos);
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

}  // namespace
}  // namespace spart::test::cli
