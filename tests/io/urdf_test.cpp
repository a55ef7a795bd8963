// URDF import: SPART's own URDF models give SPART's robot structs (as urdf2robot built them
// for the reference files) and SPART's numbers at every reference state; real-world forms
// load; bad input gets a message naming the element, never a crash or a hang.
#include "../support/paths.hpp"
#include "../support/reference.hpp"
#include "../support/scratch.hpp"
#include "spart/io/evaluate.hpp"
#include "spart/io/load.hpp"
#include "spart/io/urdf.hpp"
#include "spart/model/validate.hpp"

#include <console_bridge/console.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace spart::test::urdf {  // named: the file shares a unity build with others
namespace {

std::string model_path(const std::string& name) { return data_dir() + "/models/" + name + ".urdf"; }

io::Loaded<io::NamedModel> load_spart_model(const std::string& name) { return io::model_from_urdf_file(model_path(name)); }

// --- SPART's models against SPART's own structs and numbers --------------------------------

/// urdf2robot's struct (the reference file) and ours from the same URDF, body by body. The
/// rotations come from urdfdom's quaternions, SPART's from rpy directly: round-off apart.
TEST(Urdf, SpartModelsGiveUrdf2robotStructs) {
  for (const std::string name : {"SC_3DoF", "kuka_iiwa", "ManiSat_2Arm_2_2"}) {
    const ReferenceFile f = load_reference(name);
    const auto loaded = load_spart_model(name);
    ASSERT_TRUE(loaded.ok()) << loaded.error;
    const ModelXd& a = loaded.value.model;
    const ModelXd& b = f.robot.model;
    ASSERT_EQ(a.num_links(), b.num_links()) << name;
    ASSERT_EQ(a.num_coordinates(), b.num_coordinates()) << name;
    EXPECT_EQ(loaded.value.body_names[0], f.json["meta"]["base_link_name"].get<std::string>()) << name;
    for (int i = 0; i < a.num_bodies(); ++i) {
      const Body<double>&x = a.body(i), &y = b.body(i);
      const std::string where = name + " body " + std::to_string(i);
      if (i > 0) {
        EXPECT_EQ(loaded.value.body_names[static_cast<std::size_t>(i)],
                  f.json["meta"]["link_names"][static_cast<std::size_t>(i - 1)].get<std::string>()) << where;
        EXPECT_EQ(loaded.value.joint_names[static_cast<std::size_t>(i)],
                  f.json["meta"]["joint_names"][static_cast<std::size_t>(i - 1)].get<std::string>()) << where;
        EXPECT_EQ(x.parent, y.parent) << where;
        EXPECT_EQ(x.joint, y.joint) << where;
        EXPECT_EQ(x.coordinate, y.coordinate) << where;
        EXPECT_LE((x.axis - y.axis).cwiseAbs().maxCoeff(), 0.0) << where;  // same decimal text
        EXPECT_LE((x.R_joint - y.R_joint).cwiseAbs().maxCoeff(), 4e-16) << where;
        EXPECT_LE((x.p_joint - y.p_joint).cwiseAbs().maxCoeff(), 4e-16) << where;
        EXPECT_LE((x.R_com - y.R_com).cwiseAbs().maxCoeff(), 4e-16) << where;
        EXPECT_LE((x.p_com - y.p_com).cwiseAbs().maxCoeff(), 4e-16) << where;
      }
      EXPECT_EQ(x.mass, y.mass) << where;
      EXPECT_LE((x.inertia - y.inertia).cwiseAbs().maxCoeff(), 0.0) << where;
    }
  }
}

/// Every quantity of every reference state, computed on the URDF-loaded model, against the
/// values SPART computed (1e-9 relative, as for the JSON route).
TEST(Urdf, SpartModelsReproduceSpartNumbers) {
  int compared = 0;
  for (const std::string name : {"SC_3DoF", "kuka_iiwa", "ManiSat_2Arm_2_2"}) {
    const ReferenceFile f = load_reference(name);
    const auto loaded = load_spart_model(name);
    ASSERT_TRUE(loaded.ok()) << loaded.error;
    for (const auto& st : f.json["states"]) {
      const auto inputs = io::inputs_from_json(st["inputs"], loaded.value.model);
      ASSERT_TRUE(inputs.ok()) << inputs.error;
      const auto out = io::outputs_to_json(io::evaluate(loaded.value.model, inputs.value), io::output_keys());
      ASSERT_TRUE(out.ok()) << out.error;
      for (const std::string& key : io::output_keys()) {
        if (!st["outputs"].contains(key)) continue;
        const bool is_stack = key == "RJ" || key == "RL" || key == "Im" || key == "Mm_tilde";
        if (is_stack) {
          const auto a = stack(out.value[key]), b = stack(st["outputs"][key]);
          ASSERT_EQ(a.size(), b.size()) << name << " " << key;
          for (std::size_t i = 0; i < a.size(); ++i) SPART_EXPECT_NEAR_REL(a[i], b[i], 1e-9, name + " " + key);
        } else {
          SPART_EXPECT_NEAR_REL(matrix(out.value[key]), matrix(st["outputs"][key]), 1e-9, name + " " + key);
        }
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 3 * 3 * 34);
}

TEST(Urdf, EveryShippedModelLoads) {
  for (const std::string name : {"SC_3DoF", "Simple_Spacecraft", "kuka_iiwa", "kuka_lwr", "ManiSat_2Arm_2_2",
                                 "ManiSat_2Arm_2_2_Fixed", "2_iiwa_base"}) {
    const auto loaded = load_spart_model(name);
    EXPECT_TRUE(loaded.ok()) << name << ": " << loaded.error;
  }
  const auto two = load_spart_model("2_iiwa_base");
  EXPECT_EQ(two.value.model.num_links(), 16);
  EXPECT_EQ(two.value.model.num_coordinates(), 14);
  EXPECT_EQ(two.value.model.body(9).parent, 0);  // the second arm starts after the first, in pre-order
  EXPECT_EQ(two.value.body_names[9], "lbr_iiwa_link_0_2");
}

TEST(Urdf, FixedSizeModelOrAMessageWithBothCounts) {
  const auto loaded = load_spart_model("SC_3DoF");  // 3 moving joints, 5 links
  const auto fixed = io::as_fixed_size<float, 3, 5>(loaded.value);
  ASSERT_TRUE(fixed.ok()) << fixed.error;
  EXPECT_EQ(fixed.value.body(3).mass, 10.0f);
  EXPECT_EQ(fixed.value.body(5).joint, JointType::fixed);
  const auto wrong = io::as_fixed_size<double, 3, 3>(loaded.value);
  EXPECT_EQ(wrong.error, "model 'Chaser' has 3 moving joints and 5 links; the model type has 3 and 3");
  EXPECT_FALSE((io::as_fixed_size<double, 4, 5>(loaded.value).ok()));
  // load_model_file picks the reader by extension.
  EXPECT_TRUE(io::load_model_file(model_path("SC_3DoF")).ok());
  EXPECT_TRUE(io::load_model_file(reference_dir() + "/SC_3DoF.json").ok());
  EXPECT_NE(io::load_model_file("robot.sdf").error.find("unknown model format"), std::string::npos);
}

TEST(Urdf, SpartModelsLoadByDefaultAndBreakTheStrictCheck) {
  io::UrdfOptions strict_options;
  strict_options.strict_mass_properties = true;
  const auto strict = io::model_from_urdf_file(model_path("ManiSat_2Arm_2_2"), strict_options);
  EXPECT_NE(strict.error.find("base link 'Base-Spacecraft' (body 0): inertia: inertia matrix is not positive definite"),
            std::string::npos) << strict.error;
  EXPECT_NE(strict.error.find("refused by the strict mass-property check"), std::string::npos) << strict.error;
  const auto loose = load_spart_model("ManiSat_2Arm_2_2");
  ASSERT_TRUE(loose.ok());
  int warned = 0;
  for (const auto& w : loose.warnings) warned += w.find("link 'LA' (body 1): inertia") != std::string::npos;
  EXPECT_EQ(warned, 1);
  // SPART's kuka_iiwa: a massless base link with inertia, kept as SPART keeps it.
  const auto kuka = load_spart_model("kuka_iiwa");
  ASSERT_TRUE(kuka.ok()) << kuka.error;
  ASSERT_FALSE(kuka.warnings.empty());
  EXPECT_NE(kuka.warnings[0].find("base link 'lbr_iiwa_link_0' (body 0): inertia: body has rotational inertia but zero "
                                  "mass: kept, as SPART keeps it (the strict mass-property check refuses it)"),
            std::string::npos) << kuka.warnings[0];
  EXPECT_GT(kuka.value.model.body(0).inertia.norm(), 0.0);
  EXPECT_FALSE(io::model_from_urdf_file(model_path("kuka_iiwa"), strict_options).ok());
  EXPECT_TRUE(io::model_from_urdf_file(model_path("SC_3DoF"), strict_options).ok());  // physical already
}

TEST(Urdf, MissingLimitsLoadUnlimitedWithAWarning) {
  const auto loaded = load_spart_model("SC_3DoF");
  ASSERT_TRUE(loaded.ok());
  const auto& l = loaded.value.model.body(2).limits;
  EXPECT_TRUE(std::isinf(l.lower) && std::isinf(l.upper) && std::isinf(l.velocity) && std::isinf(l.effort));
  ASSERT_FALSE(loaded.warnings.empty());
  EXPECT_NE(loaded.warnings[0].find("joint 'Joint_1': revolute without <limit>"), std::string::npos) << loaded.warnings[0];
}

// --- URDF forms ------------------------------------------------------------------------------

const char* kInertia = R"(<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>)";

std::string link(const std::string& name, const std::string& mass = "1", const std::string& inertia = kInertia,
                 const std::string& origin = "") {
  return "<link name=\"" + name + "\"><inertial>" + origin + "<mass value=\"" + mass + "\"/>" + inertia +
         "</inertial></link>\n";
}
std::string frame(const std::string& name) { return "<link name=\"" + name + "\"/>\n"; }
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& inner = R"(<axis xyz="0 0 1"/><limit lower="-1" upper="2" effort="30" velocity="4"/>)") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/>" + inner + "</joint>\n";
}
std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n"; }
std::string two_links() { return link("base") + link("a") + joint("j", "revolute", "base", "a"); }

io::Loaded<io::NamedModel> parse(const std::string& xml, io::UrdfOptions o = {}) { return io::model_from_urdf_string(xml, o); }
std::string error_of(const std::string& xml) { return parse(xml).error; }

#define EXPECT_ERROR_HAS(xml, text)                                                    \
  do {                                                                                 \
    const std::string e_ = error_of(xml);                                              \
    EXPECT_NE(e_.find(text), std::string::npos) << "error: '" << e_ << "'\nwanted: " << (text); \
  } while (0)

TEST(Urdf, ChildrenAreNumberedInDocumentOrderOfTheirJoints) {
  // Joint names sort z < a the other way round: the order must come from the document.
  const std::string xml = robot(link("base") + link("b1") + link("b2") + link("c1") +
                                joint("z_first", "revolute", "base", "b1") + joint("a_second", "revolute", "base", "b2") +
                                joint("m_child_of_first", "prismatic", "b1", "c1"));
  const auto loaded = parse(xml);
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  EXPECT_EQ(loaded.value.body_names, (std::vector<std::string>{"base", "b1", "c1", "b2"}));  // pre-order
  EXPECT_EQ(loaded.value.model.body(2).parent, 1);
  EXPECT_EQ(loaded.value.model.body(3).parent, 0);
  EXPECT_EQ(loaded.value.model.body(2).joint, JointType::prismatic);
  EXPECT_EQ(loaded.value.model.body(2).coordinate, 1);
  EXPECT_EQ(loaded.value.model.body(3).coordinate, 2);
}

TEST(Urdf, FramesFollowSpartConventions) {
  // Parent CoM offset 0.1 along x: the joint frame sits at origin - CoM in the parent CoM frame;
  // the child CoM frame is its inertial origin (rotated 90 degrees about z).
  const std::string xml = robot(
      link("base", "2", kInertia, R"(<origin xyz="0.1 0 0"/>)") +
      link("a", "1", kInertia, R"(<origin xyz="0 0.2 0" rpy="0 0 1.5707963267948966"/>)") +
      joint("j", "revolute", "base", "a"));
  const auto loaded = parse(xml);
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const Body<double>& b = loaded.value.model.body(1);
  EXPECT_LE((b.p_joint - Vector3<double>(-0.1, 0, 0.5)).norm(), 1e-15);
  EXPECT_LE((b.p_com - Vector3<double>(0, 0.2, 0)).norm(), 1e-15);
  EXPECT_LE((b.R_com * Vector3<double>::UnitX() - Vector3<double>::UnitY()).norm(), 1e-15);
  EXPECT_EQ(b.limits.lower, -1);
  EXPECT_EQ(b.limits.upper, 2);
  EXPECT_EQ(b.limits.effort, 30);
  EXPECT_EQ(b.limits.velocity, 4);
}

TEST(Urdf, LinkWithoutInertialIsAMasslessFrameAtItsOrigin) {
  const auto loaded = parse(robot(two_links() + frame("tool") + joint("flange", "fixed", "a", "tool", "")));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const Body<double>& tool = loaded.value.model.body(2);
  EXPECT_EQ(tool.mass, 0.0);
  EXPECT_EQ(tool.p_com, Vector3<double>::Zero());
  EXPECT_EQ(tool.joint, JointType::fixed);
  EXPECT_EQ(tool.axis, Vector3<double>::Zero());  // no <axis>: SPART's [0;0;0]
}

TEST(Urdf, ContinuousJointIsRevoluteWithoutPositionLimits) {
  const auto loaded =
      parse(robot(link("base") + link("a") + joint("j", "continuous", "base", "a", R"(<axis xyz="0 1 0"/><limit effort="5" velocity="2"/>)")));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const Body<double>& b = loaded.value.model.body(1);
  EXPECT_EQ(b.joint, JointType::revolute);
  EXPECT_EQ(b.axis, Vector3<double>::UnitY());
  EXPECT_TRUE(std::isinf(b.limits.lower) && std::isinf(b.limits.upper));
  EXPECT_EQ(b.limits.effort, 5);
  EXPECT_EQ(b.limits.velocity, 2);
  EXPECT_EQ(loaded.value.model.num_coordinates(), 1);  // one coordinate, not cos/sin
}

TEST(Urdf, ZeroVelocityAndEffortAreUnlimited) {
  const auto loaded = parse(robot(link("base") + link("a") +
                                  joint("j", "revolute", "base", "a", R"(<limit lower="-1" upper="1" effort="0" velocity="0"/>)")));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  EXPECT_TRUE(std::isinf(loaded.value.model.body(1).limits.velocity));
  EXPECT_TRUE(std::isinf(loaded.value.model.body(1).limits.effort));
  EXPECT_EQ(loaded.value.model.body(1).axis, Vector3<double>::UnitX());  // URDF's default axis
}

TEST(Urdf, MasslessRootMergesWithTheBodyItCarries) {
  for (const std::string type : {"fixed", "floating"}) {
    const auto loaded = parse(robot(frame("world") + joint("world_joint", type, "world", "base", "") + two_links()));
    ASSERT_TRUE(loaded.ok()) << type << ": " << loaded.error;
    EXPECT_EQ(loaded.value.body_names, (std::vector<std::string>{"base", "a"})) << type;
    EXPECT_EQ(loaded.value.model.num_coordinates(), 1);
  }
  // Two massless frames above the base merge too; a massive root does not.
  const auto two = parse(robot(frame("world") + frame("footprint") + joint("w", "fixed", "world", "footprint", "") +
                               joint("f", "fixed", "footprint", "base", "") + two_links()));
  ASSERT_TRUE(two.ok()) << two.error;
  EXPECT_EQ(two.value.body_names[0], "base");
  const auto massive = parse(robot(link("root") + joint("w", "fixed", "root", "base", "") + two_links()));
  ASSERT_TRUE(massive.ok()) << massive.error;
  EXPECT_EQ(massive.value.body_names[0], "root");
  EXPECT_EQ(massive.value.model.num_links(), 2);
}

TEST(Urdf, MimicJointGetsItsOwnCoordinateWithAWarning) {
  const auto loaded = parse(robot(two_links() + link("b") +
                                  joint("k", "revolute", "a", "b",
                                        R"(<limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j" multiplier="2"/>)")));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  EXPECT_EQ(loaded.value.model.num_coordinates(), 2);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("joint 'k' mimics 'j'"), std::string::npos) << loaded.warnings[0];
}

TEST(UrdfErrors, MimicOfAMissingJoint) {
  EXPECT_ERROR_HAS(robot(two_links() + link("b") +
                         joint("k", "revolute", "a", "b", R"(<limit effort="1" velocity="1"/><mimic joint="ghost"/>)")),
                   "joint 'k' mimics 'ghost', which does not exist");
}

TEST(Urdf, ANonUnitAxisIsNormalizedWithAWarning) {
  const auto loaded = parse(robot(link("base") + link("a") + joint("j", "prismatic", "base", "a",
                                                                    R"(<axis xyz="0 0 2"/><limit lower="0" upper="1" effort="1" velocity="1"/>)")));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  EXPECT_EQ(loaded.value.model.body(1).axis, Vector3<double>::UnitZ());
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("joint 'j': axis of length 2"), std::string::npos);
}

/// Counts what it is given (a host program's own console_bridge handler).
struct CountingHandler : console_bridge::OutputHandler {
  int messages = 0;
  void log(const std::string&, console_bridge::LogLevel, const char*, int) override { ++messages; }
};

TEST(Urdf, ConsoleBridgeHandlersAreRestored) {
  CountingHandler first, second;
  console_bridge::useOutputHandler(&first);
  console_bridge::useOutputHandler(&second);  // slots: current second, previous first
  (void)parse(robot(link("base") + link("base")));  // urdfdom logs an error: captured, not passed on
  (void)parse(robot(two_links()));
  EXPECT_EQ(console_bridge::getOutputHandler(), &second);
  EXPECT_EQ(second.messages, 0);
  console_bridge::restorePreviousOutputHandler();  // both slots as the host left them
  EXPECT_EQ(console_bridge::getOutputHandler(), &first);
  console_bridge::useOutputHandler(nullptr);
}

// --- bad input ---------------------------------------------------------------------------------

TEST(UrdfErrors, MalformedXml) {
  EXPECT_ERROR_HAS("<robot name=\"r\"><link name=\"a\"></robot>", "malformed XML at line 1, column 34: mismatched tag");
  EXPECT_ERROR_HAS("<robot name=\"r\"><link name=\"a\"></joint></robot>", "mismatched tag");
  EXPECT_ERROR_HAS("", "malformed XML at line 1, column 1: no element found");
  EXPECT_ERROR_HAS("<notarobot/>", "no <robot> element");
  EXPECT_ERROR_HAS(std::string("<robot>\0</robot>", 16), "NUL byte");
}

/// What TinyXML (urdfdom's parser) would read, changing what the file says: expat refuses
/// it, with the line, the column and where.
TEST(UrdfErrors, TextThatIsNotXmlIsRefused) {
  const std::string body = link("base") + link("a") + joint("j", "revolute", "base", "a", R"(<axis xyz="0 0 1"/>)");
  // An unquoted attribute value (TinyXML reads it as mass 5).
  EXPECT_ERROR_HAS(robot(link("base") + "<link name=\"a\"><inertial><mass value=5/></inertial></link>" +
                         joint("j", "revolute", "base", "a")),
                   "malformed XML at line 4, column 38: not well-formed (invalid token) at '5/></inertial></link><jo'");
  // An undefined entity (TinyXML passes it through: a link named "Link_1foo;").
  EXPECT_ERROR_HAS(robot("<link name=\"Link_1&foo;\"/>" + body), "line 3, column 1: undefined entity at '<link name=\"Link_1&foo;\"'");
  EXPECT_ERROR_HAS(robot(link("base") + "<link name=\"a\" name=\"b\"/>" + body), "duplicate attribute");
  EXPECT_ERROR_HAS(robot(link("base") + "<link name=\"a\">&#0;</link>"), "reference to invalid character number");
  EXPECT_ERROR_HAS("<robot name=\"r\"><link name=\"\xC3\x28\"/></robot>", "not well-formed (invalid token) at '\\xC3(\"/></robot>'");
  EXPECT_ERROR_HAS("<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/></Robot>", "mismatched tag");
  // Predefined entities and character references are XML: they load, decoded.
  const auto ok = parse(robot(link("base") + link("a&amp;b&#x41;") + joint("j", "revolute", "base", "a&amp;b&#x41;", R"(<axis xyz="0 0 1"/>)")));
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.value.body_names[1], "a&bA");
}

/// Constructs a URDF does not use, and what expat refuses before TinyXML reads it (TinyXML
/// would read past them, or end them elsewhere and let deep nesting through).
TEST(UrdfErrors, ConstructsAUrdfDoesNotUse) {
  std::string deep;
  for (int k = 0; k < 200000; ++k) deep += "<a>";
  EXPECT_ERROR_HAS("<?x y?>" + robot(two_links()), "processing instruction <?x ...?>: a URDF has only the <?xml ...?> declaration, first (line 1)");
  EXPECT_ERROR_HAS("<?x>" + deep, "malformed XML at line 1");
  EXPECT_ERROR_HAS("<?xml version=\"1.0\">" + deep, "unclosed token");  // TinyXML ends it at '>'
  EXPECT_ERROR_HAS("<robot name=\"r\"><1 x=\">" + deep + "\"/></robot>", "line 1, column 18: not well-formed (invalid token) at '1 x=");
  EXPECT_ERROR_HAS("<!DOCTYPE robot [<!ENTITY a \"b\">]>" + robot(two_links()), "<!DOCTYPE ...> (entity declarations) is not supported");
  EXPECT_ERROR_HAS(robot(two_links()) + " garbage " + robot(two_links()), "line 7, column 2: junk after document element at 'garbage");
  EXPECT_ERROR_HAS(robot(two_links()) + "<robot name=\"s\"/>", "junk after document element");
  EXPECT_ERROR_HAS("text " + robot(two_links()), "line 1, column 1: syntax error");
  EXPECT_ERROR_HAS(robot(two_links()) + "<?xml version=\"1.0\"?>", "malformed XML at line 7");
  EXPECT_ERROR_HAS("<robot name=\"r\"><!-- never closed", "unclosed token");
  EXPECT_ERROR_HAS("<robot name=\"r\"><link name=\"a\"", "unclosed token");
  EXPECT_ERROR_HAS("</robot>", "not well-formed (invalid token)");
  // What URDFs do contain stays readable: a declaration, comments, CDATA, '>' in attributes.
  const auto ok = parse("\xEF\xBB\xBF<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- a > b -->\n<robot name=\"r\">" +
                        std::string("<![CDATA[ <a><b> ]]>") + link("base") + link("a") +
                        joint("j>k", "revolute", "base", "a", R"(<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>)") +
                        "</robot>\n<!-- end -->\n");
  EXPECT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.value.joint_names[1], "j>k");
}

TEST(UrdfErrors, ElementCountLimit) {
  io::UrdfOptions few;
  few.max_elements = 5;
  EXPECT_NE(parse(robot(two_links()), few).error.find("more than 5 XML elements"), std::string::npos);
  EXPECT_TRUE(parse(robot(two_links())).ok());
}

TEST(UrdfErrors, TreeStructure) {
  EXPECT_ERROR_HAS(robot(link("a") + link("b")), "two root links (links without a parent joint): 'a' and 'b'");
  EXPECT_ERROR_HAS(robot(link("base") + link("a") + link("b") + joint("j1", "revolute", "base", "a") +
                         joint("jb", "revolute", "base", "b") + joint("j2", "revolute", "b", "a")),
                   "link 'a' has two parent joints: 'j1' and 'j2'");
  // A loop below the root: every link of it has one parent, none is reached from the base.
  EXPECT_ERROR_HAS(robot(two_links() + link("p") + link("q") + joint("pq", "revolute", "p", "q") +
                         joint("qp", "revolute", "q", "p")),
                   "the joints form a loop through link 'p'");
  EXPECT_ERROR_HAS(robot(link("a") + link("b") + joint("ab", "revolute", "a", "b") + joint("ba", "revolute", "b", "a")),
                   "the joints form a loop through link 'a'");
  EXPECT_ERROR_HAS(robot(two_links() + joint("self", "revolute", "a", "a")), "joint 'self' connects link 'a' to itself");
  // A longer loop hanging below the base.
  EXPECT_ERROR_HAS(robot(two_links() + link("p") + link("q") + link("r") + joint("pq", "revolute", "p", "q") +
                         joint("qr", "revolute", "q", "r") + joint("rp", "revolute", "r", "p")),
                   "the joints form a loop through link");
  EXPECT_ERROR_HAS(robot(link("base") + joint("j", "revolute", "base", "ghost")), "joint 'j': link 'ghost' is not declared");
  EXPECT_ERROR_HAS(robot(link("base") + joint("j", "revolute", "ghost", "base")), "joint 'j': link 'ghost' is not declared");
  EXPECT_ERROR_HAS(robot(two_links() + R"(<joint name="k" type="fixed"><child link="a"/></joint>)"),
                   "joint 'k': needs <parent link=");
  EXPECT_ERROR_HAS(robot(link("base") + link("base")), "link 'base' is not unique");
  EXPECT_ERROR_HAS(robot(two_links() + link("b") + joint("j", "revolute", "a", "b")), "joint 'j' is not unique");
}

TEST(UrdfErrors, JointTypes) {
  EXPECT_ERROR_HAS(robot(two_links() + link("b") + joint("free", "floating", "a", "b", "")),
                   "joint 'free': a floating joint inside the tree is not supported");
  EXPECT_ERROR_HAS(robot(two_links() + link("b") + joint("slide", "planar", "a", "b", "")),
                   "joint 'slide': a planar joint inside the tree");
  EXPECT_ERROR_HAS(robot(frame("world") + joint("w", "planar", "world", "base", "") + two_links()),
                   "joint 'w': a planar joint");
  // A floating joint from a massless root that carries two bodies: not the one allowed form.
  EXPECT_ERROR_HAS(robot(frame("world") + joint("w", "floating", "world", "base", "") + two_links() + link("c") +
                         joint("wc", "fixed", "world", "c", "")),
                   "joint 'w': a floating joint");
  EXPECT_ERROR_HAS(robot(link("base") + link("a") + joint("j", "spherical", "base", "a")), "spherical");
}

TEST(UrdfErrors, Physics) {
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "-1") + joint("j", "revolute", "base", "a")),
                   "link 'a' (body 1): mass: mass is negative");
  EXPECT_ERROR_HAS(robot(link("base") + frame("a") + joint("j", "revolute", "base", "a")),
                   "link 'a' (body 1): mass: joint moves no mass");
  EXPECT_ERROR_HAS(robot(frame("base") + frame("a") + joint("j", "fixed", "base", "a", "")),
                   "base link 'a' (body 0): mass: joint moves no mass");  // 'base' merged into 'a'
  // A massless base carrying one moving joint: the base's rotation and the joint's are redundant.
  EXPECT_ERROR_HAS(robot(frame("base") + link("a") + joint("j", "continuous", "base", "a", "")),
                   "base link 'base' has no mass or inertia and carries one moving joint, 'j'");
  EXPECT_ERROR_HAS(robot(frame("base") + frame("f") + joint("fix", "fixed", "base", "f", "") + link("a") +
                         joint("j", "continuous", "f", "a", "")),
                   "carries one moving joint, 'j'");
  // With mass on the base's side of the joint it is a model like any other.
  EXPECT_TRUE(parse(robot(frame("base") + link("f") + joint("fix", "fixed", "base", "f", "") + link("a") +
                          joint("j", "continuous", "f", "a", "")))
                  .ok());
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "1", R"(<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1"/>)") +
                         joint("j", "revolute", "base", "a")),
                   "link 'a' (body 1): inertia: inertia matrix has a negative principal moment");
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "0", R"(<inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/>)") +
                         joint("j", "revolute", "base", "a")),
                   "link 'a' (body 1): inertia: inertia matrix has a negative principal moment");  // massless too
  EXPECT_ERROR_HAS(robot(link("base") + link("a") + joint("j", "revolute", "base", "a", R"(<axis xyz="0 0 0"/><limit effort="1" velocity="1"/>)")),
                   "joint 'j': axis: a moving joint needs a non-zero axis");
  EXPECT_ERROR_HAS(robot(link("base") + link("a") + joint("j", "revolute", "base", "a", R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)")),
                   "joint 'j' (of body 1): joint limits: joint limits are inconsistent");
}

/// What real robot files contain loads by default, one warning per link naming it; the strict
/// check refuses each (docs/urdf.md, "Mass properties").
TEST(Urdf, MassPropertiesOfRealRobotFiles) {
  struct Case {
    const char* what;
    std::string inertial;  // link 'a'
    const char* warning;
  };
  const std::string off_axis = R"(<origin xyz="0.2 0 0"/>)";
  const std::vector<Case> cases = {
      {"point mass", R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)",
       "link 'a' (body 1): inertia: a point mass (mass without rotational inertia): loaded as given"},
      {"planar", R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.1"/>)",
       "link 'a' (body 1): inertia: inertia matrix is not positive definite (a principal moment is zero): loaded as given"},
      {"CAD export", R"(<inertia ixx="0.0833" ixy="0" ixz="0" iyy="0.0833" iyz="0" izz="0.1667"/>)",
       "link 'a' (body 1): inertia: principal moments of inertia violate the triangle inequality: loaded as given"},
  };
  io::UrdfOptions strict;
  strict.strict_mass_properties = true;
  for (const Case& c : cases) {
    const std::string xml = robot(link("base") + link("a", "0.5", c.inertial, off_axis) + link("b") +
                                  joint("j", "revolute", "base", "a") + joint("k", "revolute", "a", "b"));
    const auto loaded = parse(xml);
    ASSERT_TRUE(loaded.ok()) << c.what << ": " << loaded.error;
    ASSERT_EQ(loaded.warnings.size(), 1u) << c.what;
    EXPECT_NE(loaded.warnings[0].find(c.warning), std::string::npos) << c.what << ": " << loaded.warnings[0];
    EXPECT_NE(loaded.warnings[0].find("(the strict mass-property check refuses it)"), std::string::npos);
    EXPECT_EQ(loaded.value.model.body(1).mass, 0.5);
    const auto refused = parse(xml, strict);
    EXPECT_NE(refused.error.find(std::string(c.warning).substr(0, std::string(c.warning).find(": loaded"))),
              std::string::npos) << c.what << ": " << refused.error;
    EXPECT_NE(refused.error.find("refused by the strict mass-property check"), std::string::npos) << refused.error;
  }
  // Inertia on a massless link is kept (as SPART keeps it), with a warning.
  const auto massless = parse(robot(link("base") + link("a", "0", kInertia) + link("b") + joint("j", "revolute", "base", "a") +
                                    joint("k", "revolute", "a", "b")));
  ASSERT_TRUE(massless.ok()) << massless.error;
  ASSERT_EQ(massless.warnings.size(), 1u);
  EXPECT_NE(massless.warnings[0].find("link 'a' (body 1): inertia: body has rotational inertia but zero mass: kept"),
            std::string::npos) << massless.warnings[0];
  EXPECT_EQ(massless.value.model.body(1).inertia, Eigen::Matrix3d::Identity());
  // Below the round-off bound (sqrt(epsilon) of the trace) a negative moment is no moment at
  // all: a positive semi-definite inertia; beyond it, an error either way.
  EXPECT_TRUE(parse(robot(link("base") + link("a", "1", R"(<inertia ixx="-1e-10" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>)") +
                          joint("j", "revolute", "base", "a"))).ok());
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "1", R"(<inertia ixx="-1e-6" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>)") +
                         joint("j", "revolute", "base", "a")),
                   "negative principal moment");
}

/// One mass-property policy: what a loader accepts by default passes validate() with its defaults,
/// and the strict option refuses the same link, in the core as in the loader.
TEST(Urdf, APointMassLoadsAndPassesValidateByDefault) {
  EXPECT_EQ(ValidationOptions{}.physical_inertia, io::UrdfOptions{}.strict_mass_properties);
  EXPECT_EQ(ValidationOptions{}.physical_inertia, io::RobotJsonOptions{}.strict_mass_properties);
  const std::string point = R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)";
  const std::string xml = robot(link("base") + link("arm") + link("sensor", "0.2", point, R"(<origin xyz="0.1 0 0"/>)") +
                                joint("j", "revolute", "base", "arm") + joint("k", "revolute", "arm", "sensor"));
  const auto loaded = parse(xml);
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  const ModelXd& model = loaded.value.model;
  ASSERT_EQ(model.num_bodies(), 3);
  EXPECT_EQ(model.body(2).mass, 0.2);
  EXPECT_TRUE(model.body(2).inertia.isZero(0));
  const Error by_default = validate(model);
  EXPECT_TRUE(by_default.ok()) << io::format_error(by_default, loaded.value);
  const Error strict = validate(model, ValidationOptions{true});
  EXPECT_EQ(strict.code, ErrorCode::inertia_point_mass) << describe(strict.code);
  EXPECT_EQ(io::format_error(strict, loaded.value), "link 'sensor' (body 2): inertia: a point mass (mass without rotational inertia)");
  io::UrdfOptions strict_options;
  strict_options.strict_mass_properties = true;
  EXPECT_NE(parse(xml, strict_options).error.find("link 'sensor' (body 2): inertia: a point mass"), std::string::npos);
}

/// A moving joint whose carried mass all lies on its axis moves no inertia: its column of H is
/// zero, H singular. Refused at load time, naming the joint; a joint that moves inertia only
/// away from q = 0 loads.
TEST(UrdfErrors, JointThatMovesNoInertia) {
  const std::string point = R"(<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>)";
  // A point mass on the axis of 'j' (z through the joint origin): H_jj = 0 at every q.
  EXPECT_ERROR_HAS(robot(link("base") + link("sensor", "0.1", point, R"(<origin xyz="0 0 0.3"/>)") +
                         joint("j", "revolute", "base", "sensor")),
                   "joint 'j' (of body 1): joint: it moves no inertia (all the mass it carries lies on its axis)");
  // Behind a massless frame and a fixed joint: the same.
  EXPECT_ERROR_HAS(robot(link("base") + frame("f") + link("sensor", "0.1", point) + joint("j", "revolute", "base", "f") +
                         joint("mount", "fixed", "f", "sensor", "")),
                   "joint 'j' (of body 1): joint: it moves no inertia");
  // Strict or not.
  io::UrdfOptions strict;
  strict.strict_mass_properties = true;
  EXPECT_NE(parse(robot(link("base") + link("sensor", "0.1", point) + joint("j", "revolute", "base", "sensor")), strict)
                .error.find("point mass"),
            std::string::npos);
  // Off the axis it moves inertia (a warning for the point mass only).
  const auto off = parse(robot(link("base") + link("sensor", "0.1", point, R"(<origin xyz="0.05 0 0"/>)") +
                               joint("j", "revolute", "base", "sensor")));
  EXPECT_TRUE(off.ok()) << off.error;
  // On the axis of 'j' at q = 0 only: 'k' (about x, 0.5 above 'j''s origin) swings the mass off
  // the z axis at any other angle, so H is singular at q = 0 alone: a configuration, not a
  // model, and it loads.
  const auto swing = parse(robot(link("base") + frame("f") + link("tip", "0.1", point, R"(<origin xyz="0 0 0.3"/>)") +
                                 joint("j", "revolute", "base", "f") +
                                 joint("k", "revolute", "f", "tip", R"(<axis xyz="1 0 0"/>)")));
  EXPECT_TRUE(swing.ok()) << swing.error;
  // A prismatic joint moves mass wherever it lies.
  EXPECT_TRUE(parse(robot(link("base") + link("slider", "0.1", point) +
                          joint("p", "prismatic", "base", "slider")))
                  .ok());
}

TEST(UrdfErrors, BadNumbers) {
  // urdfdom logs a number it cannot read (and for some fields goes on): the log is the error.
  for (const std::string bad : {"nan", "inf", "1e999", "abc", "1.0.0", ""}) {
    const std::string e = error_of(robot(link("base") + link("a", bad) + joint("j", "revolute", "base", "a")));
    EXPECT_FALSE(e.empty()) << "mass '" << bad << "' accepted";
    const std::string f = error_of(robot(link("base") + link("a", "1", R"(<inertia ixx=")" + bad + R"(" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>)") +
                                         joint("j", "revolute", "base", "a")));
    EXPECT_FALSE(f.empty()) << "inertia '" << bad << "' accepted";
    const std::string g = error_of(robot(link("base") + link("a") +
                                         joint("j", "revolute", "base", "a", "<axis xyz=\"0 0 " + bad + "\"/><limit effort=\"1\" velocity=\"1\"/>")));
    EXPECT_FALSE(g.empty()) << "axis '" << bad << "' accepted";
    std::string origin = two_links();
    origin.replace(origin.find("0 0 0.5"), 7, "0 0 " + bad);
    EXPECT_FALSE(error_of(robot(origin)).empty()) << "origin '" << bad << "' accepted";
    std::string rpy = two_links();
    rpy.replace(rpy.find("rpy=\"0 0 0\""), 11, "rpy=\"0 " + bad + " 0\"");
    EXPECT_FALSE(error_of(robot(rpy)).empty()) << "rpy '" << bad << "' accepted";
    EXPECT_FALSE(error_of(robot(link("base") + link("a") +
                                joint("j", "revolute", "base", "a", "<limit lower=\"" + bad + "\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")))
                     .empty())
        << "limit '" << bad << "' accepted";
  }
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "abc") + joint("j", "revolute", "base", "a")),
                   "mass [abc] is not a float; Could not parse inertial element for Link [a]");
  // urdfdom logs a bad colour and goes on reading: still an error here.
  EXPECT_ERROR_HAS(robot(R"(<material name="m"><color rgba="1 q 1 1"/></material>)" + two_links()),
                   "Material [m] has malformed color rgba values");
}

TEST(UrdfErrors, HugeNumbers) {
  // Finite, but m r^2 would overflow the dynamics: refused, naming the element.
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "1e300") + joint("j", "revolute", "base", "a")),
                   "link 'a' (body 1): mass: parameter out of range (a number beyond 1e15 in magnitude)");
  std::string far = two_links();
  far.replace(far.find("0 0 0.5"), 7, "0 0 1e200");
  EXPECT_ERROR_HAS(robot(far), "joint 'j' (of body 1): joint frame transform: parameter out of range");
  // An off-diagonal 1e308 is refused here as out of range; the NaN principal moments it would
  // give are validate()'s own refusal (Validate.RelaxedInertiaRefusesNanMoments).
  EXPECT_ERROR_HAS(robot(link("base") + link("a", "1", R"(<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.09" iyz="1e308" izz="0.02"/>)") +
                         joint("j", "revolute", "base", "a")),
                   "link 'a' (body 1): inertia: parameter out of range");
  // At the bound: accepted.
  const auto pinned = parse(robot(link("base", "1e15", R"(<inertia ixx="1e15" ixy="0" ixz="0" iyy="1e15" iyz="0" izz="1e15"/>)") +
                                  link("a") + joint("j", "revolute", "base", "a")));
  EXPECT_TRUE(pinned.ok()) << pinned.error;
}

TEST(UrdfErrors, DeepNestingIsRefusedBeforeParsing) {
  std::string deep = "<robot name=\"r\">";
  for (int k = 0; k < 1000000; ++k) deep += "<a>";  // would overflow a recursive parser's stack
  EXPECT_ERROR_HAS(deep, "nested deeper than 64 levels");
  // Comments, CDATA and quoted '>' do not count as elements.
  const auto ok = parse(robot("<!-- <a><b><c> -->" + link("base") + link("a") +
                              joint("j", "revolute", "base", "a", R"(<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>)")) +
                        "<!-- > -->");
  EXPECT_TRUE(ok.ok()) << ok.error;
  io::UrdfOptions shallow;
  shallow.max_depth = 3;  // robot/link/inertial/mass is 4 deep
  EXPECT_NE(parse(robot(two_links()), shallow).error.find("nested deeper than 3"), std::string::npos);
}

TEST(UrdfErrors, SizeLimit) {
  io::UrdfOptions small;
  small.max_bytes = 100;
  EXPECT_NE(parse(robot(two_links()), small).error.find("bytes; the limit is 100"), std::string::npos);
  const auto file = scratch_dir() / "size.urdf";
  std::ofstream(file) << robot(two_links());
  EXPECT_NE(io::model_from_urdf_file(file.string(), small).error.find("bytes; the limit is 100"), std::string::npos);
  EXPECT_TRUE(io::model_from_urdf_file(file.string()).ok());
  // A regular file whose size is not known in advance (/proc reports 0) is read, bounded.
  const auto proc = io::model_from_urdf_file("/proc/self/status");
  EXPECT_NE(proc.error.find("/proc/self/status: malformed XML at line 1, column 1: syntax error"), std::string::npos) << proc.error;
}

TEST(UrdfErrors, OnlyRegularFilesAreRead) {
  const auto dir = scratch_dir() / "regular_files";
  std::filesystem::create_directories(dir);
  auto error_of_file = [](const std::string& p) { return io::model_from_urdf_file(p).error; };
  EXPECT_NE(error_of_file((dir / "missing.urdf").string()).find("missing.urdf: no such file"), std::string::npos);
  EXPECT_NE(error_of_file(dir.string()).find("is a directory"), std::string::npos);
  const std::string fifo = (dir / "pipe.urdf").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);  // opening it would block forever
  EXPECT_NE(error_of_file(fifo).find("is not a regular file"), std::string::npos);
  EXPECT_NE(error_of_file("/dev/zero").find("is not a regular file"), std::string::npos);  // endless
  const std::string empty = (dir / "empty.urdf").string();
  std::ofstream(empty).close();
  EXPECT_NE(error_of_file(empty).find("malformed XML"), std::string::npos);
}

/// A 100,000-link chain loads (its time is not asserted: benchmarks measure speed) and
/// is numbered along the chain; with a tree error it is refused before urdfdom links it (which
/// would free the linked chain recursively).
TEST(Urdf, LongChainLoads) {
  const int n = 100000;
  std::string body;
  body.reserve(static_cast<std::size_t>(n) * 260);
  body += link("l0");
  for (int k = 1; k <= n; ++k) {
    body += link("l" + std::to_string(k));
    body += "<joint name=\"j" + std::to_string(k) + "\" type=\"continuous\"><parent link=\"l" + std::to_string(k - 1) +
            "\"/><child link=\"l" + std::to_string(k) + "\"/><axis xyz=\"0 0 1\"/></joint>\n";
  }
  const auto loaded = parse(robot(body));
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  EXPECT_EQ(loaded.value.model.num_coordinates(), n);
  EXPECT_EQ(loaded.value.model.body(n).parent, n - 1);
  EXPECT_EQ(loaded.value.body_names[static_cast<std::size_t>(n)], "l" + std::to_string(n));
  EXPECT_ERROR_HAS(robot(body + link("stray")), "two root links (links without a parent joint): 'l0' and 'stray'");
}

TEST(UrdfData, CopiesMatchShared) {
  const std::string shared = shared_dir();
  if (shared.empty()) GTEST_SKIP() << "../shared is not beside this checkout; the copies in tests/data are used alone";
  auto read = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(shared + "/models/spart")) {
    if (entry.path().extension() != ".urdf") continue;
    const std::string copy = read(model_path(entry.path().stem().string()));
    EXPECT_EQ(copy, read(entry.path().string())) << entry.path() << ": tests/data/models copy differs or is missing";
    ++files;
  }
  EXPECT_EQ(files, 7);
}

}  // namespace
}  // namespace spart::test::urdf
