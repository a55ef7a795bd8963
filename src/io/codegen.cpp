// Fixed-size model headers (docs/urdf.md, "Code generation").
#include "spart/io/codegen.hpp"

#include "spart/model/validate.hpp"
#include "spart/version.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <set>
#include <sstream>

namespace spart::io {
namespace {

/// Shortest text that reads back as the same double (17 significant digits at most).
std::string exact(double x) {
  char buf[40];
  if (x == std::floor(x) && std::abs(x) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.1f", x);
    return buf;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  std::string s = buf;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

/// A C++ string literal of the bytes of `s`: quotes, backslashes and '?' (trigraphs) escaped,
/// control characters and bytes beyond ASCII as octal escapes.
std::string literal(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\' || c == '?') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

template <class M>
std::string values(const M& m) {
  std::string s;
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) s += (s.empty() ? "s(" : ", s(") + exact(m(r, c)) + ")";
  return s;
}

/// A name inside a // comment: printable ASCII only, no backslash (a line splice) and no '?'
/// (a trigraph ??/ is one too); anything else becomes '_'.
std::string comment(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f || c == '\\' || c == '?') ? '_' : c;
  }
  return out;
}

const char* type_name(JointType t) {
  switch (t) {
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    case JointType::fixed: return "fixed";
  }
  return "fixed";
}

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + literal(n);
  return s;
}

}  // namespace

std::string why_not_cpp_identifier(const std::string& name) {
  static const std::set<std::string> keywords = {
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
      "char", "char16_t", "char32_t", "char8_t", "class", "compl", "concept", "const", "consteval", "constexpr",
      "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete",
      "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
      "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register", "reinterpret_cast",
      "requires", "return", "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct",
      "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid", "typename",
      "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq"};
  static const std::set<std::string> used = {"spart", "std", "Eigen"};
  const std::string quoted = "'" + name + "'";
  if (name.empty()) return "the name is empty";
  if (name.size() > 200) return quoted.substr(0, 40) + "...' is longer than 200 characters";
  if (keywords.count(name)) return quoted + " is a C++ keyword";
  if (used.count(name)) return quoted + " is a namespace the generated header uses";
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
    return quoted + " is not a C++ identifier: it must start with a letter or '_'";
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return quoted + " is not a C++ identifier: only letters, digits and '_'";
  // Reserved: any "__", or '_' and a capital first. Macros (linux, NULL, EOF) the header
  // itself refuses with #error.
  if (name.find("__") != std::string::npos || (name[0] == '_' && name.size() > 1 && std::isupper(static_cast<unsigned char>(name[1]))))
    return quoted + " is reserved for the implementation ('__', or '_' and a capital letter first)";
  return "";
}

Loaded<std::string> generate_model_header(const NamedModel& named, const std::string& name, const std::string& source) {
  Loaded<std::string> result;
  const ModelXd& m = named.model;
  const int nq = m.num_coordinates(), nb = m.num_links();
  if (const std::string why = why_not_cpp_identifier(name); !why.empty())
    result.error = why + " (it names the generated namespace)";
  else if (nq < 1) result.error = "the model has no moving joint: spart's fixed-size algorithms need at least one (use the runtime-sized model)";
  else if (named.body_names.size() != static_cast<std::size_t>(nb + 1) || named.joint_names.size() != static_cast<std::size_t>(nb + 1))
    result.error = "the names do not match the model's bodies";
  else if (const Error e = validate(m)) result.error = format_error(e, named);  // the loaders' mass-property policy
  if (!result.ok()) return result;
  std::vector<std::string> coordinates(static_cast<std::size_t>(nq));
  for (int i = 1; i <= nb; ++i)
    if (m.body(i).moves()) coordinates[static_cast<std::size_t>(m.body(i).coordinate)] = named.joint_names[static_cast<std::size_t>(i)];

  std::ostringstream h;
  h << "// " << name << " model header: generated by `spart codegen` (spart " << version << ") from "
    << comment(source) << ".\n// Do not edit; regenerate instead. Model '" << comment(named.name) << "': " << nb << " links, " << nq
    << " joint coordinates.\n"
    << "// Builds the fixed-size spart::Model with no parsing and no allocation at run time.\n"
    << "#pragma once\n\n#include \"spart/model/model.hpp\"\n\n"
    << "#ifdef " << name << "\n#error \"" << name << " is a macro here: generate the model with another --name\"\n#endif\n\n"
    << "namespace " << name << " {\n\n"
    << "inline constexpr int num_coordinates = " << nq << ";  ///< moving joints (length of qm)\n"
    << "inline constexpr int num_links = " << nb << ";        ///< links without the base, fixed joints included\n\n"
    << "template <class Scalar = double>\nusing Model = spart::Model<Scalar, num_coordinates, num_links>;\n\n"
    << "/// Body names (index = body; 0 is the base), the joint that carries each body (\"\" for the base),\n"
    << "/// and the joints of the coordinates in qm order.\n"
    << "inline constexpr const char* body_names[" << nb + 1 << "] = {" << name_list(named.body_names) << "};\n"
    << "inline constexpr const char* joint_names[" << nb + 1 << "] = {" << name_list(named.joint_names) << "};\n";
  if (nq > 0) h << "inline constexpr const char* coordinate_names[" << nq << "] = {" << name_list(coordinates) << "};\n";
  h << "\ntemplate <class Scalar = double>\nModel<Scalar> make_model() noexcept {\n"
    << "  auto s = [](double x) { return static_cast<Scalar>(x); };\n"
    << "  Model<Scalar> m;\n";
  for (int i = 0; i <= nb; ++i) {
    const Body<double>& b = m.body(i);
    const std::string v = "  {\n    spart::Body<Scalar>& b = m.edit_body(" + std::to_string(i) + ");  // " +
                          comment(named.body_names[static_cast<std::size_t>(i)]) + "\n";
    h << v;
    if (i > 0) {
      h << "    b.parent = " << b.parent << ";\n    b.joint = spart::JointType::" << type_name(b.joint) << ";  // "
        << comment(named.joint_names[static_cast<std::size_t>(i)]) << "\n    b.coordinate = " << b.coordinate << ";\n"
        << "    b.axis << " << values(b.axis) << ";\n"
        << "    b.R_joint << " << values(b.R_joint) << ";\n"
        << "    b.p_joint << " << values(b.p_joint) << ";\n"
        << "    b.R_com << " << values(b.R_com) << ";\n"
        << "    b.p_com << " << values(b.p_com) << ";\n";
      const JointLimits<double>& l = b.limits;
      if (std::isfinite(l.lower)) h << "    b.limits.lower = s(" << exact(l.lower) << ");\n";
      if (std::isfinite(l.upper)) h << "    b.limits.upper = s(" << exact(l.upper) << ");\n";
      if (std::isfinite(l.velocity)) h << "    b.limits.velocity = s(" << exact(l.velocity) << ");\n";
      if (std::isfinite(l.effort)) h << "    b.limits.effort = s(" << exact(l.effort) << ");\n";
    }
    h << "    b.mass = s(" << exact(b.mass) << ");\n"
      << "    b.inertia << " << values(b.inertia) << ";\n  }\n";
  }
  h << "  m.record_shapes();\n  return m;\n}\n\n}  // namespace " << name << "\n";
  result.value = h.str();
  return result;
}

}  // namespace spart::io
