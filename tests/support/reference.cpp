#include "reference.hpp"

#include "paths.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace spart::test {

std::string reference_dir() { return data_dir() + "/spart_reference"; }

std::string shared_dir() {
  const std::filesystem::path p = std::filesystem::path(source_dir()) / ".." / "shared";
  return std::filesystem::is_directory(p) ? p.string() : std::string();
}

const std::vector<std::string>& reference_names() {
  static const std::vector<std::string> names = {"SC_3DoF", "kuka_iiwa", "ManiSat_2Arm_2_2", "DH_planar_4R"};
  return names;
}

ReferenceFile load_reference(const std::string& name) {
  ReferenceFile f;
  f.name = name;
  const std::string path = reference_dir() + "/" + name + ".json";
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  f.json = nlohmann::json::parse(buf.str());
  auto loaded = io::robot_from_json_text(buf.str());
  if (!loaded.ok()) ADD_FAILURE() << path << ": " << loaded.error;
  f.robot = loaded.value;
  return f;
}

Eigen::MatrixXd matrix(const nlohmann::json& v) {
  if (v.is_number()) return Eigen::MatrixXd::Constant(1, 1, v.get<double>());
  const auto rows = static_cast<Eigen::Index>(v.size());
  const auto cols = rows ? static_cast<Eigen::Index>(v[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c)
      m(r, c) = v[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)].get<double>();
  return m;
}

std::vector<Eigen::MatrixXd> stack(const nlohmann::json& v) {
  std::vector<Eigen::MatrixXd> out;
  for (const auto& m : v) out.push_back(matrix(m));
  return out;
}

State state_from_inputs(const nlohmann::json& in) {
  State s;
  s.R0 = matrix(in["R0"]);
  s.r0 = matrix(in["r0"]);
  s.qm = matrix(in["qm"]);
  s.um = matrix(in["um"]);
  s.umdot = matrix(in["umdot"]);
  s.u0 = matrix(in["u0"]);
  s.u0dot = matrix(in["u0dot"]);
  s.wF0 = matrix(in["wF0"]);
  s.wFm = matrix(in["wFm"]);
  s.tau0 = matrix(in["tau0"]);
  s.taum = matrix(in["taum"]);
  return s;
}

::testing::AssertionResult near_relative(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& expected, double rel) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols())
    return ::testing::AssertionFailure() << "shape " << actual.rows() << "x" << actual.cols() << " vs expected "
                                         << expected.rows() << "x" << expected.cols();
  const double scale = expected.size() ? expected.cwiseAbs().maxCoeff() : 0.0;
  const double err = actual.size() ? (actual - expected).cwiseAbs().maxCoeff() : 0.0;
  if (!(err <= rel * scale + 1e-300))
    return ::testing::AssertionFailure() << "max abs error " << err << " > " << rel << " * max|expected| (" << scale
                                         << ")\nactual:\n" << actual << "\nexpected:\n" << expected;
  return ::testing::AssertionSuccess();
}

}  // namespace spart::test
