// SPART robot struct (JSON) -> spart::ModelXd.
#include "spart/io/robot_json.hpp"

#include "spart/io/mass_properties.hpp"
#include "spart/model/validate.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <initializer_list>
#include <fstream>
#include <sstream>

namespace spart::io {
namespace {

using nlohmann::json;

/// Failure while reading: carries the path of the offending element.
struct ReadError {
  std::string message;
};

const json& member(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object()) throw ReadError{where + ": expected an object"};
  auto it = obj.find(key);
  if (it == obj.end()) throw ReadError{where + ": missing field '" + key + "'"};
  return *it;
}

double number(const json& v, const std::string& where) {
  if (!v.is_number()) throw ReadError{where + ": expected a number"};
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw ReadError{where + ": number is not finite"};
  return x;
}

int integer(const json& v, const std::string& where) {
  const double x = number(v, where);
  if (x != std::floor(x) || std::abs(x) > 1e9) throw ReadError{where + ": expected an integer"};
  return static_cast<int>(x);
}

/// A MATLAB rows x cols matrix stored as a list of rows (a column vector may also be flat).
Eigen::MatrixXd matrix(const json& v, int rows, int cols, const std::string& where) {
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
  if (!v.is_array()) throw ReadError{where + ": expected a " + shape + " matrix (list of rows)"};
  Eigen::MatrixXd m(rows, cols);
  if (cols == 1 && static_cast<int>(v.size()) == rows && rows > 0 && v[0].is_number()) {
    for (int r = 0; r < rows; ++r) m(r, 0) = number(v[static_cast<std::size_t>(r)], where);
    return m;
  }
  if (static_cast<int>(v.size()) != rows) throw ReadError{where + ": expected a " + shape + " matrix"};
  for (int r = 0; r < rows; ++r) {
    const json& row = v[static_cast<std::size_t>(r)];
    if (!row.is_array() || static_cast<int>(row.size()) != cols)
      throw ReadError{where + ": expected a " + shape + " matrix (row " + std::to_string(r + 1) + ")"};
    for (int c = 0; c < cols; ++c) m(r, c) = number(row[static_cast<std::size_t>(c)], where);
  }
  return m;
}

/// SPART's struct arrays are lists; a struct array of one element may be stored as an object.
std::vector<const json*> struct_array(const json& v, const std::string& where) {
  std::vector<const json*> out;
  if (v.is_object()) out.push_back(&v);
  else if (v.is_array()) for (const json& e : v) out.push_back(&e);
  else throw ReadError{where + ": expected a list of structs"};
  return out;
}

void set_transform(const Eigen::MatrixXd& T, Matrix3<double>& R, Vector3<double>& p, const std::string& where) {
  if (T.block(3, 0, 1, 3).cwiseAbs().maxCoeff() > 1e-12 || std::abs(T(3, 3) - 1.0) > 1e-12)
    throw ReadError{where + ": last row of a homogeneous transform must be [0 0 0 1]"};
  R = T.topLeftCorner<3, 3>();
  p = T.topRightCorner<3, 1>();
}

/// Refuses a field of obj that SPART's struct does not have (a misspelled "nq" is an error, as
/// in a state file, not a field silently ignored). where: the object's path ("" for the file).
void only_known_fields(const json& obj, std::initializer_list<const char*> known, const std::string& where) {
  if (!obj.is_object()) return;  // the caller's member() says what it expected
  for (const auto& [key, value] : obj.items()) {
    bool found = false;
    for (const char* k : known) found = found || key == k;
    if (!found) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw ReadError{(where.empty() ? "" : where + ".") + key + ": unknown field (" + (where.empty() ? "the file has " : "SPART's struct has ") + list + ")"};
    }
  }
}

std::string string_or(const json& obj, const char* key, const std::string& fallback) {
  if (obj.is_object()) {
    auto it = obj.find(key);
    if (it != obj.end() && it->is_string()) return it->get<std::string>();
  }
  return fallback;
}

NamedModel read_robot(const json& top) {
  const bool wrapped = top.is_object() && top.contains("robot");
  const json& robot = wrapped ? top["robot"] : top;
  const json* meta = (wrapped && top.contains("meta") && top["meta"].is_object()) ? &top["meta"] : nullptr;
  // a file with the robot beside its metadata and reference states (SPART's reference files)
  if (wrapped) only_known_fields(top, {"robot", "meta", "states"}, "");
  only_known_fields(robot, {"name", "n_q", "n_links_joints", "links", "joints", "base_link", "con", "origin"}, "robot");

  const auto links = struct_array(member(robot, "links", "robot"), "robot.links");
  const auto joints = struct_array(member(robot, "joints", "robot"), "robot.joints");
  const int n = static_cast<int>(links.size());
  if (robot.contains("n_links_joints") && integer(robot["n_links_joints"], "robot.n_links_joints") != n)
    throw ReadError{"robot.n_links_joints: does not match the number of links (" + std::to_string(n) + ")"};
  if (static_cast<int>(joints.size()) != n)
    throw ReadError{"robot.joints: SPART has one joint per link; found " + std::to_string(joints.size()) +
                    " joints for " + std::to_string(n) + " links"};
  int nq = 0;
  for (int k = 0; k < n; ++k) {
    const std::string where = "robot.joints[" + std::to_string(k + 1) + "]";
    const int type = integer(member(*joints[static_cast<std::size_t>(k)], "type", where), where + ".type");
    if (type < 0 || type > 2) throw ReadError{where + ".type: must be 0 (fixed), 1 (revolute) or 2 (prismatic)"};
    nq += type != 0 ? 1 : 0;
  }
  if (robot.contains("n_q") && integer(robot["n_q"], "robot.n_q") != nq)
    throw ReadError{"robot.n_q: does not match the number of moving joints (" + std::to_string(nq) + ")"};

  NamedModel out;
  out.model = ModelXd(n, nq);
  out.name = string_or(robot, "name", "robot");
  out.body_names.assign(static_cast<std::size_t>(n + 1), std::string());
  out.joint_names.assign(static_cast<std::size_t>(n + 1), std::string());

  const json& base = member(robot, "base_link", "robot");
  only_known_fields(base, {"mass", "inertia", "T", "name"}, "robot.base_link");
  if (robot.contains("con")) only_known_fields(robot["con"], {"branch", "child", "child_base"}, "robot.con");
  for (std::size_t i = 0; i < links.size(); ++i)
    only_known_fields(*links[i], {"id", "parent_joint", "T", "mass", "inertia", "name"},
                      "robot.links[" + std::to_string(i + 1) + "]");
  for (std::size_t k = 0; k < joints.size(); ++k)
    only_known_fields(*joints[k], {"id", "type", "q_id", "parent_link", "child_link", "axis", "T", "name"},
                      "robot.joints[" + std::to_string(k + 1) + "]");
  out.model.edit_body(0).mass = number(member(base, "mass", "robot.base_link"), "robot.base_link.mass");
  out.model.edit_body(0).inertia = matrix(member(base, "inertia", "robot.base_link"), 3, 3, "robot.base_link.inertia");
  out.body_names[0] = string_or(base, "name", meta ? string_or(*meta, "base_link_name", "base") : "base");

  // Link k (SPART id) becomes body k; its joint is the SPART joint whose child is k.
  std::vector<int> joint_of_link(static_cast<std::size_t>(n + 1), -1);
  for (int k = 0; k < n; ++k) {
    const std::string where = "robot.joints[" + std::to_string(k + 1) + "]";
    const json& j = *joints[static_cast<std::size_t>(k)];
    const int id = integer(member(j, "id", where), where + ".id");
    if (id != k + 1) throw ReadError{where + ".id: expected " + std::to_string(k + 1)};
    const int child = integer(member(j, "child_link", where), where + ".child_link");
    if (child < 1 || child > n) throw ReadError{where + ".child_link: no link " + std::to_string(child)};
    if (joint_of_link[static_cast<std::size_t>(child)] != -1)
      throw ReadError{where + ".child_link: link " + std::to_string(child) + " has two parent joints"};
    joint_of_link[static_cast<std::size_t>(child)] = k;
  }
  std::vector<std::string> meta_links, meta_joints;
  if (meta) {
    if (meta->contains("link_names") && (*meta)["link_names"].is_array())
      for (const json& s : (*meta)["link_names"]) meta_links.push_back(s.is_string() ? s.get<std::string>() : "");
    if (meta->contains("joint_names") && (*meta)["joint_names"].is_array())
      for (const json& s : (*meta)["joint_names"]) meta_joints.push_back(s.is_string() ? s.get<std::string>() : "");
  }
  for (int i = 1; i <= n; ++i) {
    const std::string lw = "robot.links[" + std::to_string(i) + "]";
    const json& l = *links[static_cast<std::size_t>(i - 1)];
    if (integer(member(l, "id", lw), lw + ".id") != i) throw ReadError{lw + ".id: expected " + std::to_string(i)};
    const int k = joint_of_link[static_cast<std::size_t>(i)];
    if (k < 0) throw ReadError{lw + ": no joint has this link as its child"};
    const int pj = integer(member(l, "parent_joint", lw), lw + ".parent_joint");
    if (pj != k + 1) throw ReadError{lw + ".parent_joint: is " + std::to_string(pj) + " but joint " +
                                     std::to_string(k + 1) + " has this link as its child"};
    const std::string jw = "robot.joints[" + std::to_string(k + 1) + "]";
    const json& j = *joints[static_cast<std::size_t>(k)];
    Body<double>& b = out.model.edit_body(i);
    b.parent = integer(member(j, "parent_link", jw), jw + ".parent_link");
    if (b.parent < 0 || b.parent >= i)
      throw ReadError{jw + ".parent_link: " + std::to_string(b.parent) + " is not a link before its child " +
                      std::to_string(i) + " (spart needs regular numbering: parent index < child index)"};
    const int type = integer(member(j, "type", jw), jw + ".type");
    b.joint = static_cast<JointType>(type);
    const int q_id = integer(member(j, "q_id", jw), jw + ".q_id");
    if (type == 0) {
      if (q_id != -1) throw ReadError{jw + ".q_id: a fixed joint has q_id -1"};
      b.coordinate = -1;
    } else {
      if (q_id < 1 || q_id > nq) throw ReadError{jw + ".q_id: must be between 1 and n_q = " + std::to_string(nq)};
      b.coordinate = q_id - 1;
    }
    Eigen::MatrixXd axis = matrix(member(j, "axis", jw), 3, 1, jw + ".axis");
    b.axis = axis;
    if (type != 0) {
      const double norm = b.axis.norm();
      if (norm == 0.0) throw ReadError{jw + ".axis: a moving joint needs a non-zero axis"};
      b.axis /= norm;
    }
    set_transform(matrix(member(j, "T", jw), 4, 4, jw + ".T"), b.R_joint, b.p_joint, jw + ".T");
    set_transform(matrix(member(l, "T", lw), 4, 4, lw + ".T"), b.R_com, b.p_com, lw + ".T");
    b.mass = number(member(l, "mass", lw), lw + ".mass");
    b.inertia = matrix(member(l, "inertia", lw), 3, 3, lw + ".inertia");
    out.body_names[static_cast<std::size_t>(i)] =
        string_or(l, "name", i - 1 < static_cast<int>(meta_links.size()) ? meta_links[static_cast<std::size_t>(i - 1)]
                                                                         : "link " + std::to_string(i));
    out.joint_names[static_cast<std::size_t>(i)] =
        string_or(j, "name", k < static_cast<int>(meta_joints.size()) ? meta_joints[static_cast<std::size_t>(k)]
                                                                      : "joint " + std::to_string(k + 1));
  }
  out.model.record_shapes();
  return out;
}

}  // namespace

std::string format_error(const Error& error, const NamedModel& named) {
  std::ostringstream s;
  if (error.body < 0) {
    s << "model";
  } else if (error.body == 0) {
    s << "base link '" << (named.body_names.empty() ? std::string("base") : named.body_names[0]) << "' (body 0)";
  } else {
    const auto k = static_cast<std::size_t>(error.body);
    const bool about_joint = error.field == Field::joint || error.field == Field::axis ||
                             error.field == Field::joint_transform || error.field == Field::limits;
    if (about_joint && k < named.joint_names.size())
      s << "joint '" << named.joint_names[k] << "' (of body " << error.body << ")";
    else if (k < named.body_names.size())
      s << "link '" << named.body_names[k] << "' (body " << error.body << ")";
    else
      s << "body " << error.body;
  }
  if (error.field != Field::none) s << ": " << describe(error.field);
  s << ": " << describe(error.code);
  return s.str();
}

std::string check_magnitudes(const NamedModel& named) {
  const ModelXd& m = named.model;
  // Finite numbers only: NaN and infinity are validate()'s (non_finite).
  auto huge = [](double x) { return std::isfinite(x) && std::abs(x) > max_model_magnitude; };
  auto big = [&](const auto& x) { return x.unaryExpr(huge).any(); };
  for (int i = 0; i < m.num_bodies(); ++i) {
    const Body<double>& b = m.body(i);
    Field f = Field::none;
    if (i > 0 && big(b.p_joint)) f = Field::joint_transform;
    else if (i > 0 && big(b.p_com)) f = Field::body_transform;
    else if (huge(b.mass)) f = Field::mass;
    else if (big(b.inertia)) f = Field::inertia;
    if (f != Field::none)
      return format_error({ErrorCode::bad_value, i, f}, named) + " (a number beyond 1e15 in magnitude)";
  }
  return {};
}

Loaded<NamedModel> robot_from_json_text(const std::string& text, const RobotJsonOptions& options) {
  Loaded<NamedModel> out;
  try {
    const json top = json::parse(text);
    out.value = read_robot(top);
    MassPropertyReport checked = check_model(out.value, options.strict_mass_properties);
    if (!checked.error.empty()) throw ReadError{checked.error};
    out.warnings = std::move(checked.warnings);
  } catch (const ReadError& e) {
    out.error = e.message;
  } catch (const json::exception& e) {
    out.error = std::string("malformed JSON: ") + e.what();
  }
  return out;
}

Loaded<NamedModel> robot_from_json_file(const std::string& path, const RobotJsonOptions& options) {
  Loaded<NamedModel> out;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  if (!in || !(buf << in.rdbuf()) || in.bad()) {
    out.error = "cannot read '" + path + "'";
    return out;
  }
  out = robot_from_json_text(buf.str(), options);
  if (!out.ok()) out.error = path + ": " + out.error;
  return out;
}

}  // namespace spart::io
