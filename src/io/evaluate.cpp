#include "spart/io/evaluate.hpp"

#include "spart/model/validate.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace spart::io {
namespace {

/// A rows x cols matrix from a list of rows; a vector (cols == 1) may also be a flat list, and
/// a 1 x 1 a number. "" when fine, else what is wrong.
std::string read_matrix(const nlohmann::json& v, Eigen::Index rows, Eigen::Index cols, Eigen::MatrixXd& out) {
  out.resize(rows, cols);
  const auto number = [](const nlohmann::json& x, double& d) -> std::string {
    if (!x.is_number()) return "has a non-number " + x.dump();
    d = x.get<double>();
    if (!std::isfinite(d)) return "has a non-finite number";
    return "";
  };
  const auto shape = [&] { return std::to_string(rows) + " x " + std::to_string(cols); };
  if (v.is_number()) {
    if (rows != 1 || cols != 1) return "is a number, expected " + shape();
    return number(v, out(0, 0));
  }
  if (!v.is_array()) return "is not a list (expected " + shape() + ")";
  if (static_cast<Eigen::Index>(v.size()) != rows)
    return "has " + std::to_string(v.size()) + " rows, expected " + shape();
  for (Eigen::Index r = 0; r < rows; ++r) {
    const nlohmann::json& row = v[static_cast<std::size_t>(r)];
    if (cols == 1 && !row.is_array()) {  // a flat list
      if (std::string e = number(row, out(r, 0)); !e.empty()) return e;
      continue;
    }
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
      return "row " + std::to_string(r + 1) + " has " + (row.is_array() ? std::to_string(row.size()) : "no") +
             " entries, expected " + shape();
    for (Eigen::Index c = 0; c < cols; ++c)
      if (std::string e = number(row[static_cast<std::size_t>(c)], out(r, c)); !e.empty()) return e;
  }
  return "";
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

Loaded<Inputs> inputs_from_json(const nlohmann::json& j, const ModelXd& model) {
  Loaded<Inputs> result;
  if (!j.is_object()) {
    result.error = "the state is not a JSON object";
    return result;
  }
  const Eigen::Index nq = model.num_coordinates(), nl = model.num_links();
  Inputs& s = result.value;
  s.R0.setIdentity();
  s.r0.setZero();
  s.qm.setZero(nq);
  s.um.setZero(nq);
  s.umdot.setZero(nq);
  s.taum.setZero(nq);
  s.u0.setZero();
  s.u0dot.setZero();
  s.wF0.setZero();
  s.tau0.setZero();
  s.wFm.setZero(6, nl);
  // A size that comes from the model, said in words in a size error.
  const auto count = [](Eigen::Index k, const char* one, const char* many) {
    return k == 0 ? std::string("no ") + many : std::to_string(k) + " " + (k == 1 ? one : many);
  };
  const std::string per_coordinate = " (the model has " + count(nq, "joint coordinate", "joint coordinates") + ")";
  const std::string per_link = " (the model has " + count(nl, "link", "links") + ": one wrench column each)";
  const std::string fixed_size;
  struct Field {
    const char* key;
    Eigen::Index rows, cols;
    const std::string& size_note;
    std::function<void(const Eigen::MatrixXd&)> store;
  };
  const Field fields[] = {
      {"R0", 3, 3, fixed_size, [&](const Eigen::MatrixXd& m) { s.R0 = m; }},
      {"r0", 3, 1, fixed_size, [&](const Eigen::MatrixXd& m) { s.r0 = m; }},
      {"qm", nq, 1, per_coordinate, [&](const Eigen::MatrixXd& m) { s.qm = m; }},
      {"um", nq, 1, per_coordinate, [&](const Eigen::MatrixXd& m) { s.um = m; }},
      {"umdot", nq, 1, per_coordinate, [&](const Eigen::MatrixXd& m) { s.umdot = m; }},
      {"taum", nq, 1, per_coordinate, [&](const Eigen::MatrixXd& m) { s.taum = m; }},
      {"u0", 6, 1, fixed_size, [&](const Eigen::MatrixXd& m) { s.u0 = m; }},
      {"u0dot", 6, 1, fixed_size, [&](const Eigen::MatrixXd& m) { s.u0dot = m; }},
      {"wF0", 6, 1, fixed_size, [&](const Eigen::MatrixXd& m) { s.wF0 = m; }},
      {"tau0", 6, 1, fixed_size, [&](const Eigen::MatrixXd& m) { s.tau0 = m; }},
      {"wFm", 6, nl, per_link, [&](const Eigen::MatrixXd& m) { s.wFm = m; }},
  };
  for (const auto& [key, value] : j.items()) {
    if (key == "Angles") continue;  // SPART's reference files carry the angles R0 came from
    const Field* field = nullptr;
    for (const Field& f : fields)
      if (key == f.key) field = &f;
    if (!field) {
      result.error = "state: unknown input '" + key + "' (expected R0, r0, qm, um, umdot, u0, u0dot, wF0, wFm, tau0, taum)";
      return result;
    }
    Eigen::MatrixXd m;
    if (std::string e = read_matrix(value, field->rows, field->cols, m); !e.empty()) {
      result.error = "state: '" + key + "' " + e + field->size_note;
      return result;
    }
    field->store(m);
  }
  // The same rule as a model's fixed rotations (spart/model/validate.hpp): R0^T R0 = 1 within
  // sqrt(epsilon), det +1 (read_matrix has refused non-finite numbers).
  if (spart::detail::check_rotation(s.R0) != ErrorCode::none) {
    char detail[160];
    std::snprintf(detail, sizeof detail, "max |R0^T R0 - 1| = %.3g (at most %.1e), det R0 = %.6g (must be +1)",
                  (s.R0.transpose() * s.R0 - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                  spart::detail::input_tolerance<double>(), s.R0.determinant());
    result.error = "state: 'R0' is not a rotation matrix: " + std::string(detail);
  }
  return result;
}

template Outputs evaluate_kinematics<ModelXd>(const ModelXd&, const Inputs&);
template Outputs evaluate_dynamics<ModelXd>(const ModelXd&, const Inputs&);

Outputs evaluate(const ModelXd& model, const Inputs& inputs) {
  Outputs out = evaluate_kinematics(model, inputs);
  Outputs dyn = evaluate_dynamics(model, inputs);
  out.mat.merge(dyn.mat);
  out.stacks.merge(dyn.stacks);
  return out;
}

const std::vector<std::string>& output_keys() {
  static const std::vector<std::string> keys = {
      "RJ",    "RL",    "rJ",    "rL",    "e",     "g",      "t0",      "tL",      "t0dot",     "tLdot",
      "I0",    "Im",    "M0_tilde", "Mm_tilde", "H0", "H0m",  "Hm",      "C0",      "C0m",       "Cm0",
      "Cm",    "N",     "Ndot",  "r_com", "J0",    "Jm",     "J0dot",   "Jmdot",   "tau0_ID",   "taum_ID",
      "taum_FID", "u0dot_FID", "u0dot_FD", "umdot_FD", "Hinv",
      "dtau_dq", "dtau_du", "dtau_dudot", "dudot_dq", "dudot_du", "dudot_dtau",
      "ok_FD", "ok_FID", "ok_Hinv", "ok_dudot"};
  return keys;
}

Loaded<nlohmann::json> outputs_to_json(const Outputs& outputs, const std::vector<std::string>& keys) {
  Loaded<nlohmann::json> result;
  result.value = nlohmann::json::object();
  for (const std::string& key : keys.empty() ? output_keys() : keys) {
    if (std::find(output_keys().begin(), output_keys().end(), key) == output_keys().end()) {
      result.error = "unknown output '" + key + "' (known:";
      for (const std::string& k : output_keys()) result.error += " " + k;
      result.error += ")";
      return result;
    }
    if (const auto s = outputs.stacks.find(key); s != outputs.stacks.end()) {
      nlohmann::json list = nlohmann::json::array();
      for (const Eigen::MatrixXd& m : s->second) list.push_back(matrix_json(m));
      result.value[key] = std::move(list);
    } else if (const auto m = outputs.mat.find(key); m != outputs.mat.end()) {
      if (key.rfind("ok_", 0) == 0)  // a call's success flag: true or false
        result.value[key] = m->second.size() == 1 && m->second(0, 0) != 0.0;
      else
        result.value[key] = matrix_json(m->second);
    } else {
      result.value[key] = nlohmann::json::array();  // a stack of no links
    }
  }
  return result;
}

Loaded<nlohmann::json> linearize_to_json(const ModelXd& model, const Inputs& s, double h, StepIntegrator integrator,
                                         ForceFrames frames) {
  const int n = model.num_coordinates();
  FloatingBaseState<double, Dynamic> x(n), x_next(n);
  x.base_attitude = Eigen::Quaterniond(s.R0);
  x.base_position = s.r0;
  x.joint_positions = s.qm;
  x.base_velocity = s.u0;
  x.joint_rates = s.um;
  GeneralizedForces<double, Dynamic, Dynamic> forces(model);
  forces.base = s.tau0;
  forces.joints = s.taum;
  forces.base_wrench = s.wF0;
  forces.link_wrenches = s.wFm;
  forces.frames = frames;
  StepLinearizationData<double, Dynamic, Dynamic> work(model);
  Eigen::MatrixXd A, B;
  Loaded<nlohmann::json> result;
  if (!linearize_step(model, work, x, h, forces, integrator, x_next, A, B)) {
    result.error = "forward dynamics failed during the step (a joint that moves no inertia, or a non-finite result)";
    return result;
  }
  nlohmann::json next = nlohmann::json::object();
  next["R0"] = matrix_json(x_next.base_rotation());
  next["r0"] = matrix_json(x_next.base_position);
  next["qm"] = matrix_json(x_next.joint_positions);
  next["u0"] = matrix_json(x_next.base_velocity);
  next["um"] = matrix_json(x_next.joint_rates);
  result.value = nlohmann::json::object();
  result.value["x_next"] = std::move(next);
  result.value["A"] = matrix_json(A);
  result.value["B"] = matrix_json(B);
  return result;
}

}  // namespace spart::io
