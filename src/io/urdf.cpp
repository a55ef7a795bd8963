// URDF -> spart::io::NamedModel with urdfdom (docs/urdf.md).
//
// Steps: guard the input (regular file, size, NUL bytes); check with expat that it is
// well-formed XML within the nesting and element limits; read the document with TinyXML
// (urdfdom's own parser) for what urdfdom drops: the document order of joints (urdf2robot
// numbers children in that order) and the <axis> of fixed joints (SPART reports it in `e`);
// check on it that the joints form a tree; give revolute/prismatic joints without <limit>
// (SPART's models) a placeholder one; parse with urdfdom while capturing its log (it logs and
// goes on after some errors); then number the bodies and check the model (check_model).
#include "spart/io/urdf.hpp"

#include "spart/io/mass_properties.hpp"

#include <console_bridge/console.h>
#include <expat.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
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

/// The document read by expat, a conforming XML parser, before TinyXML (urdfdom's parser)
/// sees it: TinyXML is lenient (it reads an unquoted attribute value, passes an undefined
/// entity through into a name, reads past other constructs that are not XML), recurses once per
/// nesting level and keeps every element in memory. expat streams (no recursion) and refuses
/// anything that is not well-formed; its handlers add the guards TinyXML needs (nesting depth,
/// element count) and refuse what a URDF does not use: a document type declaration (entities)
/// and processing instructions (expat reads the leading <?xml ...?> declaration itself).
/// "" when fine.
class XmlCheck {
 public:
  explicit XmlCheck(const UrdfOptions& options) : options_(options), parser_(XML_ParserCreate(nullptr)) {}
  ~XmlCheck() {
    if (parser_) XML_ParserFree(parser_);
  }
  XmlCheck(const XmlCheck&) = delete;
  XmlCheck& operator=(const XmlCheck&) = delete;

  std::string operator()(const std::string& text) {
    if (!parser_) return "could not create the XML parser (out of memory)";
    XML_SetUserData(parser_, this);
    XML_SetElementHandler(parser_, start_element, end_element);
    XML_SetStartDoctypeDeclHandler(parser_, doctype);
    XML_SetProcessingInstructionHandler(parser_, instruction);
    // In pieces: XML_Parse takes an int length, UrdfOptions::max_bytes need not fit one.
    constexpr std::size_t piece = std::size_t(1) << 20;
    std::size_t at = 0;
    do {
      const std::size_t length = std::min(piece, text.size() - at);
      const bool last = at + length == text.size();
      if (XML_Parse(parser_, text.data() + at, static_cast<int>(length), last) != XML_STATUS_OK) {
        if (!problem_.empty()) return problem_;
        return "malformed XML at line " + std::to_string(XML_GetCurrentLineNumber(parser_)) + ", column " +
               std::to_string(XML_GetCurrentColumnNumber(parser_) + 1) + ": " +
               XML_ErrorString(XML_GetErrorCode(parser_)) + excerpt(text, XML_GetCurrentByteIndex(parser_));
      }
      at += length;
    } while (at < text.size());
    return {};
  }

 private:
  /// " at '...'": up to 24 bytes of the input from where expat stopped, to the end of the line,
  /// bytes outside printable ASCII as \xHH.
  static std::string excerpt(const std::string& text, XML_Index at) {
    if (at < 0 || static_cast<std::size_t>(at) >= text.size()) return {};
    std::string shown;
    for (std::size_t k = static_cast<std::size_t>(at); k < text.size() && k < static_cast<std::size_t>(at) + 24; ++k) {
      const unsigned char c = static_cast<unsigned char>(text[k]);
      if (c == '\n' || c == '\r') break;
      if (c >= 0x20 && c < 0x7F) {
        shown += static_cast<char>(c);
      } else {
        static const char hex[] = "0123456789ABCDEF";
        shown += std::string("\\x") + hex[c >> 4] + hex[c & 15];
      }
    }
    return shown.empty() ? std::string() : " at '" + shown + "'";
  }
  static XmlCheck& self(void* data) { return *static_cast<XmlCheck*>(data); }
  void stop(const std::string& what) {
    problem_ = "malformed XML: " + what + " (line " + std::to_string(XML_GetCurrentLineNumber(parser_)) + ")";
    XML_StopParser(parser_, XML_FALSE);
  }
  static void start_element(void* data, const XML_Char*, const XML_Char**) {
    XmlCheck& c = self(data);
    if (++c.elements_ > c.options_.max_elements)
      return c.stop("more than " + std::to_string(c.options_.max_elements) + " XML elements");
    if (++c.depth_ > c.options_.max_depth)
      c.stop("XML elements nested deeper than " + std::to_string(c.options_.max_depth) + " levels");
  }
  static void end_element(void* data, const XML_Char*) { --self(data).depth_; }
  static void doctype(void* data, const XML_Char*, const XML_Char*, const XML_Char*, int) {
    self(data).stop("<!DOCTYPE ...> (entity declarations) is not supported in a URDF");
  }
  static void instruction(void* data, const XML_Char* target, const XML_Char*) {
    self(data).stop(std::string("processing instruction <?") + target +
                    " ...?>: a URDF has only the <?xml ...?> declaration, first");
  }

  const UrdfOptions& options_;
  XML_Parser parser_;
  int depth_ = 0;
  long elements_ = 0;
  std::string problem_;
};

/// Collects what urdfdom logs while it parses. console_bridge's handler is process-wide: the
/// capture takes a lock (one load at a time captures), passes messages from anywhere but
/// urdfdom's parser on to the handler that was installed, and restores both of console_bridge's
/// handler slots (current and previous) when it ends.
class LogCapture : public console_bridge::OutputHandler {
 public:
  LogCapture() : lock_(mutex()), level_(console_bridge::getLogLevel()) {
    current_ = console_bridge::getOutputHandler();
    console_bridge::restorePreviousOutputHandler();  // swaps the slots: read the previous one
    previous_ = console_bridge::getOutputHandler();
    console_bridge::restorePreviousOutputHandler();  // back: current_, previous_
    if (level_ > console_bridge::CONSOLE_BRIDGE_LOG_WARN) console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
    console_bridge::useOutputHandler(this);
  }
  ~LogCapture() override {
    console_bridge::useOutputHandler(previous_);
    console_bridge::useOutputHandler(current_);  // slots: current_, previous_ as before
    console_bridge::setLogLevel(level_);
  }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* filename, int line) override {
    if (!filename || !std::strstr(filename, "urdf_parser")) {  // another thread's, or the host's
      if (current_ && level >= level_) current_->log(text, level, filename, line);
      return;
    }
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
  console_bridge::OutputHandler* current_ = nullptr;
  console_bridge::OutputHandler* previous_ = nullptr;
};

std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

/// What the document itself says that urdfdom's model does not keep.
struct DocumentFacts {
  std::map<std::string, int> joint_order;            ///< joint name -> position in the document
  std::map<std::string, urdf::Vector3> fixed_axis;  ///< <axis> given on fixed joints
  std::set<std::string> unlimited;                   ///< revolute/prismatic given no <limit>
};

/// The joints form one tree over the declared links: each joint names declared parent and
/// child links, each link has at most one parent joint, one link has none (the root), and the
/// parent relation has no loop. Checked on the document before urdfdom sees it: urdfdom keeps
/// the last parent silently, a loop makes its links own each other (shared pointers, never
/// freed), and a tree error found after it has linked a long chain frees that chain recursively.
void check_tree(const TiXmlElement& robot) {
  std::set<std::string> links;
  for (const TiXmlElement* l = robot.FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    if (const char* name = l->Attribute("name")) links.insert(name);
  std::map<std::string, std::string> parent_of, joint_of;  // child link -> parent link, joint
  for (const TiXmlElement* j = robot.FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (!name) continue;  // urdfdom reports it before linking anything
    const TiXmlElement* p = j->FirstChildElement("parent");
    const TiXmlElement* c = j->FirstChildElement("child");
    if (!p || !c || !p->Attribute("link") || !c->Attribute("link"))
      throw UrdfError{"joint " + in_quotes(name) + ": needs <parent link=\"...\"/> and <child link=\"...\"/>"};
    const std::string parent = p->Attribute("link"), child = c->Attribute("link");
    for (const std::string* l : {&parent, &child})
      if (!links.count(*l)) throw UrdfError{"joint " + in_quotes(name) + ": link " + in_quotes(*l) + " is not declared"};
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
  const std::string* root = nullptr;
  for (const std::string& l : links) {
    if (parent_of.count(l)) continue;
    if (root) throw UrdfError{"two root links (links without a parent joint): " + in_quotes(*root) + " and " + in_quotes(l)};
    root = &l;
  }
  if (!root && !links.empty()) throw UrdfError{"no root link (every link has a parent joint)"};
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
  std::set<std::string> merged;  // joints above the base
  for (;;) {
    const auto& kids = children_of(base->name);
    if (!massless(*base) || kids.size() != 1 ||
        (kids[0]->type != urdf::Joint::FIXED && kids[0]->type != urdf::Joint::FLOATING))
      break;
    merged.insert(kids[0]->name);
    base = urdf.getLink(kids[0]->child_link_name).get();  // declared: check_tree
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
    index.emplace(j->child_link_name, static_cast<int>(order.size()) + 1);  // a tree: each link once (check_tree)
    order.push_back(j);
    const auto& kids = children_of(j->child_link_name);
    stack.insert(stack.end(), kids.rbegin(), kids.rend());
  }

  // A base with neither mass nor inertia (with its fixed-joint descendants) that carries a
  // single moving joint: the base's motion and that joint are redundant, H is singular.
  {
    std::vector<const urdf::Joint*> cluster_joints(children_of(base->name).begin(), children_of(base->name).end());
    bool base_massless = massless(*base);
    std::vector<const urdf::Joint*> moving;
    while (!cluster_joints.empty()) {
      const urdf::Joint* j = cluster_joints.back();
      cluster_joints.pop_back();
      if (j->type != urdf::Joint::FIXED) {
        moving.push_back(j);
        continue;
      }
      const urdf::LinkConstSharedPtr child = urdf.getLink(j->child_link_name);
      base_massless = base_massless && child && massless(*child);
      const auto& kids = children_of(j->child_link_name);
      cluster_joints.insert(cluster_joints.end(), kids.begin(), kids.end());
    }
    if (base_massless && moving.size() == 1)
      throw UrdfError{"base link " + in_quotes(base->name) + " has no mass or inertia and carries one moving joint, " +
                      in_quotes(moving[0]->name) +
                      ": the base's motion and the joint's are redundant (H is singular). Give the base its mass, "
                      "or tie a massless root to the first massive body by a fixed or floating joint"};
  }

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
    Body<double>& b0 = out.model.edit_body(0);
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
    Body<double>& b = out.model.edit_body(i);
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
  out.model.record_shapes();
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
    if (const std::string bad = XmlCheck(limits)(xml); !bad.empty()) throw UrdfError{bad};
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
    MassPropertyReport checked = check_model(out.value, limits.strict_mass_properties);
    if (!checked.error.empty()) throw UrdfError{checked.error};
    for (std::string& w : checked.warnings) out.warnings.push_back(std::move(w));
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
    // Read at most max_bytes + 1 bytes: a file can grow after the size check, and /proc files
    // report size 0.
    std::string text;
    try {
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        out.error = "cannot open the file";
      } else {
        char buffer[1 << 16];
        while (in && text.size() <= limits.max_bytes) {
          in.read(buffer, sizeof buffer);
          text.append(buffer, static_cast<std::size_t>(in.gcount()));
        }
        if (in.bad()) out.error = "cannot read the file";
      }
    } catch (const std::exception& e) {
      out.error = std::string("cannot read the file: ") + e.what();
    }
    if (out.ok()) out = load(text, limits);
  }
  if (!out.ok()) out.error = path + ": " + out.error;
  return out;
}

}  // namespace spart::io
