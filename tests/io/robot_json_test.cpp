// SPART robot structs from JSON: the reference robots load; bad input gets a message that
// names the element.
#include "../support/reference.hpp"

#include <filesystem>
#include <fstream>

namespace spart::io {
namespace {

nlohmann::json sc3dof() { return test::load_reference("SC_3DoF").json; }

std::string error_of(const nlohmann::json& j) { return robot_from_json_text(j.dump()).error; }

TEST(RobotJson, ReferenceRobotsLoadWithNames) {
  const auto f = test::load_reference("SC_3DoF");
  EXPECT_EQ(f.robot.model.num_links(), 5);
  EXPECT_EQ(f.robot.model.num_coordinates(), 3);
  EXPECT_EQ(f.robot.body_names[0], "Spacecraft");
  EXPECT_EQ(f.robot.body_names[5], "Link_EE");
  EXPECT_EQ(f.robot.joint_names[2], "Joint_1");
  EXPECT_EQ(f.robot.model.body(1).joint, JointType::fixed);
}

TEST(RobotJson, SpartPlanarInertiasLoadWithWarnings) {
  const std::string text = test::load_reference("ManiSat_2Arm_2_2").json.dump();
  const auto loaded = robot_from_json_text(text);
  ASSERT_TRUE(loaded.ok()) << loaded.error;
  ASSERT_FALSE(loaded.warnings.empty());
  // The words of the URDF loader (the same check_model).
  EXPECT_NE(loaded.warnings[0].find("base link 'Base-Spacecraft' (body 0): inertia: inertia matrix is not positive "
                                    "definite (a principal moment is zero): loaded as given (the strict mass-property "
                                    "check refuses it)"),
            std::string::npos) << loaded.warnings[0];
  EXPECT_TRUE(robot_from_json_text(sc3dof().dump()).warnings.empty());
  const auto strict = robot_from_json_text(text, RobotJsonOptions{true});
  EXPECT_NE(strict.error.find("base link 'Base-Spacecraft' (body 0): inertia: inertia matrix is not positive definite"),
            std::string::npos) << strict.error;
  EXPECT_NE(strict.error.find("refused by the strict mass-property check"), std::string::npos) << strict.error;
  EXPECT_TRUE(robot_from_json_text(sc3dof().dump(), RobotJsonOptions{true}).ok());
}

/// What only JSON can say (a URDF has six inertia numbers): a non-symmetric inertia.
TEST(RobotJson, NonSymmetricInertiaIsAnError) {
  auto j = sc3dof();
  j["robot"]["links"][1]["inertia"] = {{1, 0.5, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_EQ(error_of(j), "link 'Link_1' (body 2): inertia: inertia matrix is not symmetric");
}

/// A joint whose carried mass lies on its axis: refused naming the joint, as for URDF.
TEST(RobotJson, JointThatMovesNoInertia) {
  auto j = sc3dof();
  // Joint 4 (body 4) turns about its x axis and carries Link_3 (10 kg) and the massless Link_EE:
  // make Link_3 a point mass at the joint's origin.
  j["robot"]["links"][3]["inertia"] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  j["robot"]["links"][3]["T"][2][3] = 0;
  const std::string e = error_of(j);
  EXPECT_NE(e.find("(of body 4): joint: it moves no inertia"), std::string::npos) << e;
}

TEST(RobotJson, MalformedJson) { EXPECT_NE(robot_from_json_text("{\"robot\": [").error.find("malformed JSON"), std::string::npos); }

TEST(RobotJson, MissingField) {
  auto j = sc3dof();
  j["robot"]["links"][2].erase("mass");
  EXPECT_EQ(error_of(j), "robot.links[3]: missing field 'mass'");
}

TEST(RobotJson, MisspelledFieldsAreRefusedNamingThem) {
  // as a state file's unknown keys are: a typo is an error, not a field silently ignored
  auto j = sc3dof();
  j["robot"]["nq"] = 3;
  EXPECT_NE(error_of(j).find("robot.nq: unknown field"), std::string::npos) << error_of(j);
  j = sc3dof();
  j["robot"]["links"][1]["masss"] = 1.0;
  EXPECT_NE(error_of(j).find("robot.links[2].masss: unknown field"), std::string::npos) << error_of(j);
  j = sc3dof();
  j["robot"]["joints"][0]["axes"] = nlohmann::json::array({0, 0, 1});
  EXPECT_NE(error_of(j).find("robot.joints[1].axes: unknown field"), std::string::npos) << error_of(j);
  j = sc3dof();
  j["robot"]["base_link"]["Inertia"] = j["robot"]["base_link"]["inertia"];
  EXPECT_NE(error_of(j).find("robot.base_link.Inertia: unknown field"), std::string::npos) << error_of(j);
  j = sc3dof();
  j["robots"] = j["robot"];
  EXPECT_NE(error_of(j).find("robots: unknown field"), std::string::npos) << error_of(j);
  EXPECT_TRUE(robot_from_json_text(sc3dof().dump()).ok());  // SPART's own fields all load
}

TEST(RobotJson, WrongShapeAndType) {
  auto j = sc3dof();
  j["robot"]["links"][0]["inertia"] = {{1, 0}, {0, 1}};
  EXPECT_NE(error_of(j).find("robot.links[1].inertia: expected a 3x3 matrix"), std::string::npos) << error_of(j);
  j = sc3dof();
  j["robot"]["joints"][1]["T"][0][3] = "x";
  EXPECT_NE(error_of(j).find("robot.joints[2].T: expected a number"), std::string::npos) << error_of(j);
}

TEST(RobotJson, NonFiniteNumber) {
  std::string text = sc3dof().dump();
  const std::string key = "\"mass\":100";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "\"mass\":1e999");
  EXPECT_FALSE(robot_from_json_text(text).ok());
}

TEST(RobotJson, NumberingAndPhysics) {
  auto j = sc3dof();
  j["robot"]["joints"][1]["parent_link"] = 4;
  EXPECT_NE(error_of(j).find("regular numbering"), std::string::npos) << error_of(j);
  j = sc3dof();
  j["robot"]["links"][1]["mass"] = -5;
  EXPECT_EQ(error_of(j), "link 'Link_1' (body 2): mass: mass is negative");
  j = sc3dof();
  j["robot"]["joints"][2]["axis"] = {{0}, {0}, {0}};
  EXPECT_NE(error_of(j).find("robot.joints[3].axis"), std::string::npos) << error_of(j);
  j = sc3dof();
  for (int k : {3, 4}) j["robot"]["links"][static_cast<std::size_t>(k)]["mass"] = 0;  // joint 3 moves nothing
  for (int k : {3, 4}) j["robot"]["links"][static_cast<std::size_t>(k)]["inertia"] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(error_of(j), "link 'Link_3' (body 4): mass: joint moves no mass (its whole subtree is massless)");
}

TEST(RobotJson, FilesThatCannotBeRead) {
  EXPECT_NE(robot_from_json_file("/nonexistent/robot.json").error.find("cannot read"), std::string::npos);
  const auto dir = robot_from_json_file(std::filesystem::temp_directory_path().string());
  EXPECT_FALSE(dir.ok());
}

}  // namespace
}  // namespace spart::io
