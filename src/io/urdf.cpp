// URDF -> spart::io::NamedModel with urdfdom (docs/urdf.md).
//
// Steps: guard the input (regular file, size, nesting depth) before any parser sees it;
// read the document with TinyXML (urdfdom's own parser) for what urdfdom drops: the
// document order of joints (urdf2robot numbers children in that order) and the <axis> of
// fixed joints (SPART reports it in `e`); check on it that the joints form a tree; give
// revolute/prismatic joints without <limit> (SPART's models) a placeholder one; parse with
// urdfdom while capturing its log (it logs and goes on after some errors); then number the
// bodies and check the physics ourselves.
#include "spart/io/urdf.hpp"

#include "spart/model/validate.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace spart::io {
namespace {

struct UrdfError {
  std::string message;
};

/// Deepest element nesting of an XML text, stopping as soon as it exceeds `limit`. Only a
/// guard for the recursive parser that follows: comments, CDATA, processing instructions
/// and declarations are skipped, quoted attribute values may hold '>'.
int nesting_depth(const std::string& s, int limit) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  const std::size_t n = s.size();
  auto skip_past = [&](const char* end) {
    const std::size_t at = s.find(end, i);
    i = at == std::string::npos ? n : at + std::char_traits<char>::length(end);
  };
  while (i < n) {
    if (s[i] != '<') { ++i; continue; }
    if (s.compare(i, 4, "<!--") == 0) { i += 4; skip_past("-->"); continue; }
    if (s.compare(i, 9, "<![CDATA[") == 0) { i += 9; skip_past("]]>"); continue; }
    if (s.compare(i, 2, "<?") == 0) { i += 2; skip_past("?>"); continue; }
    if (s.compare(i, 2, "<!") == 0) { i += 2; skip_past(">"); continue; }
    const bool closing = i + 1 < n && s[i + 1] == '/';
    char quote = 0;
    std::size_t j = i + 1;
    for (; j < n; ++j) {
      if (quote) { if (s[j] == quote) quote = 0; }
      else if (s[j] == '"' || s[j] == '\'') quote = s[j];
      else if (s[j] == '>') break;
    }
    const bool self_closing = j < n && j > i + 1 && s[j - 1] == '/';
    if (closing) {
      depth = std::max(depth - 1, 0);
    } else {
      deepest = std::max(deepest, depth + 1);  // an empty element is a level too
      if (deepest > limit) return deepest;
      if (!self_closing) ++depth;
    }
    i = j + 1;
  }
  return deepest;
}

/// Collects what urdfdom logs while it parses (console_bridge is global: one at a time).
class LogCapture : public console_bridge::OutputHandler {
 public:
  LogCapture() : lock_(mutex()), level_(console_bridge::getLogLevel()) {
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
    console_bridge::useOutputHandler(this);
  }
  ~LogCapture() override {
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(level_);
  }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
    else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) warnings.push_back(text);
  }

  std::vector<std::string> errors, warnings;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  console_bridge::LogLevel level_;
};

std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

/// What the document itself says that urdfdom's model does not keep.
struct DocumentFacts {
  std::map<std::string, int> joint_order;            ///< joint name -> position in the document
  std::map<std::string, urdf::Vector3> fixed_axis;  ///< <axis> given on fixed joints
  std::set<std::string> unlimited;                   ///< revolute/prismatic given no <limit>
};

/// Each link has at most one parent joint and the parent relation has no loop. Checked on the
/// document before urdfdom sees it: urdfdom keeps the last parent silently, and a loop makes
/// its links own each other (shared pointers) so that they are never freed.
void check_tree(const TiXmlElement& robot) {
  std::map<std::string, std::string> parent_of, joint_of;  // child link -> parent link, joint
  for (const TiXmlElement* j = robot.FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    const char* name = j->Attribute("name");
    if (!name || !p || !c || !p->Attribute("link") || !c->Attribute("link")) continue;  // urdfdom reports these
    const std::string parent = p->Attribute("link"), child = c->Attribute("link");
    if (parent == child) throw UrdfError{"joint " + in_quotes(name) + " connects link " + in_quotes(child) + " to itself"};
    auto [it, inserted] = joint_of.emplace(child, name);
    if (!inserted)
      throw UrdfError{"link " + in_quotes(child) + " has two parent joints: " + in_quotes(it->second) + " and " +
                      in_quotes(name) + " (a URDF is a tree)"};
    parent_of.emplace(child, parent);
  }
  // Walk up from every link; a walk that meets its own path has found a loop. O(links).
  std::map<std::string, int> state;  // 1: on the current walk, 2: leads to a root
  for (const auto& start : parent_of) {
    std::vector<const std::string*> path;
    const std::string* link = &start.first;
    for (;;) {
      int& s = state[*link];
      if (s == 2) break;
      if (s == 1) throw UrdfError{"the joints form a loop through link " + in_quotes(*link) + " (joint " +
                                  in_quotes(joint_of.at(*link)) + ")"};
      s = 1;
      path.push_back(link);
      auto up = parent_of.find(*link);
      if (up == parent_of.end()) break;
      link = &up->second;
    }
    for (const std::string* l : path) state[*l] = 2;
  }
}

/// Parse with TinyXML, note the facts above, add the missing <limit> elements and print the
/// document again for urdfdom.
std::string prepare(const std::string& xml, DocumentFacts& facts) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw UrdfError{"malformed XML at line " + std::to_string(doc.ErrorRow()) + ", column " +
                    std::to_string(doc.ErrorCol()) + ": " + doc.ErrorDesc()};
  TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw UrdfError{"no <robot> element at the top of the document"};
  if (robot->NextSiblingElement("robot")) throw UrdfError{"more than one <robot> element"};
  int order = 0;
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    if (!name || !type) continue;  // urdfdom reports these
    facts.joint_order.emplace(name, order++);
    const std::string t = type;
    if (t == "fixed") {
      if (const TiXmlElement* axis = j->FirstChildElement("axis"); axis && axis->Attribute("xyz")) {
        urdf::Vector3 v;
        try {
          v.init(axis->Attribute("xyz"));
        } catch (const std::exception& e) {
          throw UrdfError{"joint " + in_quotes(name) + ": axis: " + e.what()};
        }
        facts.fixed_axis[name] = v;
      }
    } else if ((t == "revolute" || t == "prismatic") && !j->FirstChildElement("limit")) {
      TiXmlElement limit("limit");
      limit.SetAttribute("lower", "0");
      limit.SetAttribute("upper", "0");
      limit.SetAttribute("effort", "0");
      limit.SetAttribute("velocity", "0");
      j->InsertEndChild(limit);
      facts.unlimited.insert(name);
    }
  }
  check_tree(*robot);
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

void set_pose(const urdf::Pose& pose, Matrix3<double>& R, Vector3<double>& p) {
  const urdf::Rotation& q = pose.rotation;
  R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
  p = Vector3<double>(pose.position.x, pose.position.y, pose.position.z);
}

bool massless(const urdf::Link& link) {
  const urdf::InertialSharedPtr& i = link.inertial;
  return !i || (i->mass == 0.0 && i->ixx == 0.0 && i->ixy == 0.0 && i->ixz == 0.0 && i->iyy == 0.0 && i->iyz == 0.0 &&
                i->izz == 0.0);
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

/// Breaks urdfdom's parent -> child shared pointers so that freeing a long chain does not
/// recurse once per link.
struct ModelRelease {
  urdf::ModelInterfaceSharedPtr& model;
  ~ModelRelease() {
    if (!model) return;
    for (auto& entry : model->links_) {
      if (!entry.second) continue;
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
  }
};

NamedModel build(const urdf::ModelInterface& urdf, const DocumentFacts& facts, std::vector<std::string>& warnings) {
  urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) throw UrdfError{"no root link"};

  // Children of every link in document order of their joints (urdf2robot's order).
  std::map<std::string, std::vector<const urdf::Joint*>> children;
  for (const auto& [name, joint] : urdf.joints_) children[joint->parent_link_name].push_back(joint.get());
  auto doc_index = [&](const urdf::Joint* j) {
    auto it = facts.joint_order.find(j->name);
    return it == facts.joint_order.end() ? -1 : it->second;
  };
  for (auto& entry : children)
    std::sort(entry.second.begin(), entry.second.end(),
              [&](const urdf::Joint* a, const urdf::Joint* b) { return doc_index(a) < doc_index(b); });
  auto children_of = [&](const std::string& link) -> const std::vector<const urdf::Joint*>& {
    static const std::vector<const urdf::Joint*> none;
    auto it = children.find(link);
    return it == children.end() ? none : it->second;
  };

  // A massless root tied to one body by a fixed or floating joint is not a body of its own
  // (a `world` frame, a footprint): that body is the base.
  const urdf::Link* base = root.get();
  std::set<std::string> merged, merged_links;  // joints and links above the base
  for (;;) {
    const auto& kids = children_of(base->name);
    if (!massless(*base) || kids.size() != 1 ||
        (kids[0]->type != urdf::Joint::FIXED && kids[0]->type != urdf::Joint::FLOATING))
      break;
    merged.insert(kids[0]->name);
    merged_links.insert(base->name);
    const urdf::LinkConstSharedPtr next = urdf.getLink(kids[0]->child_link_name);
    if (!next) throw UrdfError{"joint " + in_quotes(kids[0]->name) + ": child link " + in_quotes(kids[0]->child_link_name) + " not found"};
    base = next.get();
  }
  for (const auto& [name, joint] : urdf.joints_) {
    if (merged.count(name)) continue;
    if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR)
      throw UrdfError{"joint " + in_quotes(name) + ": a " + type_name(joint->type) +
                      " joint inside the tree is not supported (only a massless root tied to one body by a floating "
                      "joint is: that body becomes the base)"};
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS &&
        joint->type != urdf::Joint::PRISMATIC && joint->type != urdf::Joint::FIXED)
      throw UrdfError{"joint " + in_quotes(name) + ": unsupported joint type"};
  }

  // Depth-first pre-order from the base with an explicit stack (no recursion: long chains).
  std::vector<const urdf::Joint*> order;  // joint of body 1, 2, ...
  std::map<std::string, int> index{{base->name, 0}};
  std::vector<const urdf::Joint*> stack;
  const auto& base_kids = children_of(base->name);
  stack.assign(base_kids.rbegin(), base_kids.rend());
  while (!stack.empty()) {
    const urdf::Joint* j = stack.back();
    stack.pop_back();
    if (!urdf.getLink(j->child_link_name))
      throw UrdfError{"joint " + in_quotes(j->name) + ": child link " + in_quotes(j->child_link_name) + " not found"};
    if (!index.emplace(j->child_link_name, static_cast<int>(order.size()) + 1).second)  // check_tree rules it out
      throw UrdfError{"link " + in_quotes(j->child_link_name) + " is reached twice"};
    order.push_back(j);
    const auto& kids = children_of(j->child_link_name);
    stack.insert(stack.end(), kids.rbegin(), kids.rend());
  }
  for (const auto& [name, link] : urdf.links_)
    if (!index.count(name) && !merged_links.count(name))
      throw UrdfError{"link " + in_quotes(name) + " is not connected to the base " + in_quotes(base->name)};

  const int nb = static_cast<int>(order.size());
  int nq = 0;
  for (const urdf::Joint* j : order) nq += j->type != urdf::Joint::FIXED ? 1 : 0;
  NamedModel out;
  out.model = ModelXd(nb, nq);
  out.name = urdf.name_;
  out.body_names.assign(static_cast<std::size_t>(nb + 1), std::string());
  out.joint_names.assign(static_cast<std::size_t>(nb + 1), std::string());
  out.body_names[0] = base->name;

  auto set_mass = [](const urdf::Link& link, Body<double>& b) {
    if (!link.inertial) return;  // massless, CoM frame at the link frame
    const urdf::Inertial& in = *link.inertial;
    set_pose(in.origin, b.R_com, b.p_com);
    b.mass = in.mass;
    b.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  };
  // The base frame is its CoM frame: SPART's R0, r0.
  {
    Body<double>& b0 = out.model.base();
    set_mass(*base, b0);
    b0.R_com.setIdentity();
    b0.p_com.setZero();
  }
  std::vector<const urdf::Link*> link_of(static_cast<std::size_t>(nb + 1), base);
  int coordinate = 0;
  for (int i = 1; i <= nb; ++i) {
    const urdf::Joint& j = *order[static_cast<std::size_t>(i - 1)];
    const urdf::Link& link = *urdf.getLink(j.child_link_name);
    const urdf::Link& parent = *link_of[static_cast<std::size_t>(index.at(j.parent_link_name))];
    link_of[static_cast<std::size_t>(i)] = &link;
    out.body_names[static_cast<std::size_t>(i)] = link.name;
    out.joint_names[static_cast<std::size_t>(i)] = j.name;
    Body<double>& b = out.model.body(i);
    b.parent = index.at(j.parent_link_name);
    set_mass(link, b);

    // Joint frame in the parent's CoM frame: parent_inertial_T \ joint_origin_T.
    Matrix3<double> R_pi = Matrix3<double>::Identity(), R_pj;
    Vector3<double> p_pi = Vector3<double>::Zero(), p_pj;
    if (parent.inertial) set_pose(parent.inertial->origin, R_pi, p_pi);
    set_pose(j.parent_to_joint_origin_transform, R_pj, p_pj);
    b.R_joint = R_pi.transpose() * R_pj;
    b.p_joint = R_pi.transpose() * (p_pj - p_pi);

    const Vector3<double> axis(j.axis.x, j.axis.y, j.axis.z);
    if (j.type == urdf::Joint::FIXED) {
      b.joint = JointType::fixed;
      b.coordinate = -1;
      auto it = facts.fixed_axis.find(j.name);
      b.axis = it == facts.fixed_axis.end() ? Vector3<double>::Zero()
                                            : Vector3<double>(it->second.x, it->second.y, it->second.z);
      continue;
    }
    b.joint = j.type == urdf::Joint::PRISMATIC ? JointType::prismatic : JointType::revolute;
    b.coordinate = coordinate++;
    const double norm = axis.norm();
    if (!std::isfinite(norm)) throw UrdfError{"joint " + in_quotes(j.name) + ": axis: number is NaN or infinite"};
    if (!(norm > 1e-9)) throw UrdfError{"joint " + in_quotes(j.name) + ": axis: a moving joint needs a non-zero axis"};
    if (std::abs(norm - 1.0) > 1e-6)
      warnings.push_back("joint " + in_quotes(j.name) + ": axis of length " + std::to_string(norm) + " normalized");
    b.axis = axis / norm;

    if (facts.unlimited.count(j.name)) {
      warnings.push_back("joint " + in_quotes(j.name) + ": " + type_name(j.type) +
                         " without <limit> (the URDF spec requires one): loaded without limits");
    } else if (j.limits) {
      const urdf::JointLimits& l = *j.limits;
      if (j.type != urdf::Joint::CONTINUOUS) {
        b.limits.lower = l.lower;
        b.limits.upper = l.upper;
      }
      // URDF requires velocity and effort; 0 is the usual placeholder for "not given".
      if (l.velocity != 0.0) b.limits.velocity = l.velocity;
      if (l.effort != 0.0) b.limits.effort = l.effort;
    }
    if (j.mimic && !urdf.getJoint(j.mimic->joint_name))
      throw UrdfError{"joint " + in_quotes(j.name) + " mimics " + in_quotes(j.mimic->joint_name) + ", which does not exist"};
    if (j.mimic)
      warnings.push_back("joint " + in_quotes(j.name) + " mimics " + in_quotes(j.mimic->joint_name) +
                         ": spart gives it a coordinate of its own (the mimic relation is not imported)");
  }
  return out;
}

Loaded<NamedModel> load(const std::string& xml, const UrdfOptions& limits) {
  Loaded<NamedModel> out;
  urdf::ModelInterfaceSharedPtr urdf;
  ModelRelease release{urdf};
  try {
    if (xml.size() > limits.max_bytes)
      throw UrdfError{"the document is " + std::to_string(xml.size()) + " bytes; the limit is " +
                      std::to_string(limits.max_bytes)};
    if (xml.find('\0') != std::string::npos) throw UrdfError{"the document contains a NUL byte (not XML text)"};
    if (nesting_depth(xml, limits.max_depth) > limits.max_depth)
      throw UrdfError{"XML elements nested deeper than " + std::to_string(limits.max_depth) + " levels"};
    DocumentFacts facts;
    const std::string prepared = prepare(xml, facts);
    {
      LogCapture log;
      urdf = urdf::parseURDF(prepared);
      if (!log.errors.empty() || !urdf) {
        std::string message = log.errors.empty() ? "urdfdom could not read the document" : log.errors.front();
        for (std::size_t k = 1; k < log.errors.size(); ++k) message += "; " + log.errors[k];
        throw UrdfError{message};
      }
      for (const std::string& w : log.warnings) out.warnings.push_back(w);
    }
    out.value = build(*urdf, facts, out.warnings);
    if (const std::string big = check_magnitudes(out.value); !big.empty()) throw UrdfError{big};
    const bool strict = !limits.spart_mass_properties;
    if (const Error e = validate(out.value.model, ValidationOptions{strict})) {
      std::string message = format_error(e, out.value);
      if (strict && (e.field == Field::inertia))
        message += " (to load it as SPART does: --spart-inertia, or UrdfOptions::spart_mass_properties)";
      throw UrdfError{message};
    }
    if (!strict)
      for (int i = 0; i < out.value.model.num_bodies(); ++i)
        if (const Error e = validate_mass_properties(out.value.model.body(i), i))
          out.warnings.push_back(format_error(e, out.value) + " (accepted as SPART does)");
  } catch (const UrdfError& e) {
    out.error = e.message;
  } catch (const std::exception& e) {
    out.error = std::string("could not read the URDF: ") + e.what();
  }
  if (!out.ok()) out.value = NamedModel{};
  return out;
}

}  // namespace

Loaded<NamedModel> model_from_urdf_string(const std::string& xml, const UrdfOptions& limits) {
  return load(xml, limits);
}

Loaded<NamedModel> model_from_urdf_file(const std::string& path, const UrdfOptions& limits) {
  Loaded<NamedModel> out;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) out.error = "no such file";
  else if (fs::is_directory(st)) out.error = "is a directory, not a URDF file";
  else if (!fs::is_regular_file(st)) out.error = "is not a regular file (a pipe, device or socket is not read)";
  if (out.ok()) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) out.error = "cannot read the file size";
    else if (size > limits.max_bytes)
      out.error = "is " + std::to_string(size) + " bytes; the limit is " + std::to_string(limits.max_bytes);
  }
  if (out.ok()) {
    std::ifstream in(path, std::ios::binary);
    std::string text;
    if (in) text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.is_open() || in.bad()) out.error = "cannot read the file";
    else out = load(text, limits);
  }
  if (!out.ok()) out.error = path + ": " + out.error;
  return out;
}

}  // namespace spart::io
