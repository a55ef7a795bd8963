// Body shapes (spart/model/body_shape.hpp): what record_shapes reads off the numbers, when a
// model keeps or forgets it, and that forward kinematics and link inertias with the shortcuts
// it allows equal an independent route (4x4 transforms built from the frame conventions).
#include "../support/random_models.hpp"
#include "../support/reference.hpp"

#include <gtest/gtest.h>

namespace spart::test {
namespace {

// Poses are products of at most 8 rotations here (depth of the trees), each entry a sum of three
// products of numbers of size <= 1: the two routes round differently by a few ulp per product
// (<= 8 x 4 x 1.1e-16 = 3.5e-15 in all), a wrong column or sign is off by O(1).
constexpr double kRouteRel = 1e-14;

TEST(BodyShape, RecordsWhatTheNumbersState) {
  using detail::rotation_shape;
  std::mt19937 rng(5);
  EXPECT_EQ(rotation_shape(Eigen::Matrix3d::Identity().eval()), BodyShape::identity);
  for (int a = 0; a < 3; ++a) {
    const Eigen::Matrix3d R = random_turn_about(a, rng);
    EXPECT_EQ(rotation_shape(R), a);
    // Eigen's own rotation about a coordinate axis has the same exact structure for this angle (not
    // for every angle: (1 - c) + c is not always exactly 1)
    EXPECT_EQ(rotation_shape(Eigen::AngleAxisd(0.3, Eigen::Vector3d::Unit(a)).toRotationMatrix().eval()), a);
    Eigen::Matrix3d off = R;
    off(a, (a + 1) % 3) = 1e-300;  // one entry not exactly zero: no shortcut
    EXPECT_EQ(rotation_shape(off), BodyShape::general) << a;
    off = R;
    off((a + 1) % 3, (a + 1) % 3) = std::nextafter(R((a + 1) % 3, (a + 1) % 3), 2.0);  // c != c
    EXPECT_EQ(rotation_shape(off), BodyShape::general) << a;
    off = R;
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    off(j, i) = std::nextafter(R(j, i), 2.0);  // s != s
    EXPECT_EQ(rotation_shape(off), BodyShape::general) << a;
  }
  EXPECT_EQ(rotation_shape(random_rotation(rng)), BodyShape::general);

  Body<double> b;
  b.R_joint = random_turn_about(1, rng);
  b.axis = -Eigen::Vector3d::UnitX();
  b.R_com = random_rotation(rng);
  b.inertia = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const BodyShape s = detail::shape_of(b.R_joint, b.axis, b.R_com, b.inertia);
  EXPECT_TRUE(s.recorded);
  EXPECT_EQ(s.joint_frame, 1);
  EXPECT_EQ(s.axis, 3);
  EXPECT_FALSE(s.com_frame_parallel);
  EXPECT_TRUE(s.inertia_diagonal);
  b.inertia(2, 0) = b.inertia(0, 2) = 0.1;
  b.R_com.setIdentity();
  const BodyShape t = detail::shape_of(b.R_joint, b.axis, b.R_com, b.inertia);
  EXPECT_TRUE(t.com_frame_parallel);
  EXPECT_FALSE(t.inertia_diagonal);
}

TEST(BodyShape, EditingForgetsAndSettingRecords) {
  std::mt19937 rng(6);
  ModelXd m = random_tree({0, 1, 2, 3, 4, 5, 6}, rng, JointMix::mixed, {}, Frames::shaped);
  std::vector<BodyShape> recorded;
  for (int i = 0; i < m.num_bodies(); ++i) {
    EXPECT_TRUE(m.shape(i).recorded) << i;
    recorded.push_back(m.shape(i));
  }
  EXPECT_EQ(recorded[1].joint_frame, BodyShape::identity);  // the mix random_tree promises
  EXPECT_EQ(recorded[2].joint_frame, 2);
  EXPECT_EQ(recorded[3].joint_frame, 0);
  EXPECT_EQ(recorded[4].joint_frame, BodyShape::general);
  EXPECT_EQ(recorded[1].axis, 1);
  EXPECT_EQ(recorded[3].axis, BodyShape::general);
  EXPECT_TRUE(recorded[1].com_frame_parallel);
  EXPECT_FALSE(recorded[2].com_frame_parallel);
  EXPECT_TRUE(recorded[2].inertia_diagonal);
  EXPECT_FALSE(recorded[3].inertia_diagonal);

  const ModelXd& read_only = m;
  EXPECT_GT(read_only.body(3).mass, 0.0);
  EXPECT_GT(m.body(3).mass, 0.0);  // reading a non-const model keeps the record
  EXPECT_TRUE(m.shape(3).recorded);
  m.edit_body(3).mass += 1.0;
  EXPECT_FALSE(m.shape(3).recorded);
  EXPECT_TRUE(m.shape(2).recorded && m.shape(4).recorded);
  m.record_shapes();
  EXPECT_EQ(m.shape(3), recorded[3]);

  Body<double> b = m.body(5);
  b.R_com.setIdentity();
  m.set_body(5, b);
  EXPECT_TRUE(m.shape(5).recorded);
  EXPECT_TRUE(m.shape(5).com_frame_parallel);

  // record_shape(i) records one body
  m.edit_body(4).inertia(0, 0) += 0.01;
  EXPECT_FALSE(m.shape(4).recorded);
  m.record_shape(4);
  EXPECT_EQ(m.shape(4), recorded[4]);

  // every conversion records what it builds (float keeps the zeros and ones: the same shapes)
  const auto single = m.cast<float>();
  const auto fixed = resize_model<7, 7>(m);
  ASSERT_TRUE(fixed.ok());
  for (int i = 0; i < m.num_bodies(); ++i) {
    EXPECT_EQ(fixed.value.shape(i), m.shape(i)) << i;
    EXPECT_EQ(single.shape(i), m.shape(i)) << i;
  }
}

TEST(BodyShape, ValidateReportsABodyWrittenBehindItsRecord) {
  std::mt19937 rng(9);
  ModelXd m = random_tree({0, 1, 2, 3}, rng, JointMix::revolute, {}, Frames::shaped);
  ASSERT_TRUE(validate(m, ValidationOptions{true}).ok());  // strict mass properties
  Body<double>& kept = m.edit_body(1);
  m.record_shapes();
  ASSERT_TRUE(m.shape(1).com_frame_parallel);
  kept.R_com = random_rotation(rng);  // behind the record: body 1's CoM frame was parallel
  const Error e = validate(m);
  EXPECT_EQ(e.code, ErrorCode::stale_shape);
  EXPECT_EQ(e.body, 1);
  m.record_shapes();
  EXPECT_TRUE(validate(m).ok());
}

/// Body poses by 4x4 transforms, straight from the frame conventions of model.hpp:
/// parent CoM frame -(R_joint, p_joint)-> joint frame -(motion)-> -(R_com, p_com)-> CoM frame.
struct Poses {
  std::vector<Eigen::Matrix4d> com, joint;
};
Poses poses_by_transforms(const ModelXd& model, const State& s) {
  const auto transform = [](const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = R;
    T.topRightCorner<3, 1>() = p;
    return T;
  };
  Poses out;
  out.com.push_back(transform(s.R0, s.r0));
  out.joint.push_back(Eigen::Matrix4d::Identity());
  for (int i = 1; i < model.num_bodies(); ++i) {
    const Body<double>& b = model.body(i);
    const Eigen::Matrix4d joint = out.com[static_cast<std::size_t>(b.parent)] * transform(b.R_joint, b.p_joint);
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    if (b.joint == JointType::revolute)
      motion = transform(Eigen::AngleAxisd(s.qm(b.coordinate), b.axis).toRotationMatrix(), Eigen::Vector3d::Zero());
    if (b.joint == JointType::prismatic) motion = transform(Eigen::Matrix3d::Identity(), b.axis * s.qm(b.coordinate));
    out.joint.push_back(joint);
    out.com.push_back(joint * motion * transform(b.R_com, b.p_com));
  }
  return out;
}

void expect_kinematics_match_transforms(const ModelXd& model, const State& s, const std::string& label) {
  KinematicsData<double, Dynamic, Dynamic> d(model);
  forward_kinematics(model, d, s.R0, s.r0, s.qm);
  link_inertias(model, d);
  const Poses T = poses_by_transforms(model, s);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::string at = label + " body " + std::to_string(i);
    const Eigen::Matrix3d R = T.com[k].topLeftCorner<3, 3>(), R_joint = T.joint[k].topLeftCorner<3, 3>();
    const Eigen::Vector3d r = T.com[k].topRightCorner<3, 1>(), r_joint = T.joint[k].topRightCorner<3, 1>();
    const Eigen::Matrix3d inertia = R * model.body(i).inertia * R.transpose();
    SPART_EXPECT_NEAR_REL(d.R[k], R, kRouteRel, at + " R");
    SPART_EXPECT_NEAR_REL(d.r[k], r, kRouteRel, at + " r");
    SPART_EXPECT_NEAR_REL(d.inertia[k], inertia, kRouteRel, at + " inertia");
    if (i == 0) continue;
    const Eigen::Vector3d axis = R_joint * model.body(i).axis;
    SPART_EXPECT_NEAR_REL(d.R_joint[k], R_joint, kRouteRel, at + " R_joint");
    SPART_EXPECT_NEAR_REL(d.r_joint[k], r_joint, kRouteRel, at + " r_joint");
    SPART_EXPECT_NEAR_REL(d.axis[k], axis, kRouteRel, at + " axis");
  }
}

TEST(BodyShape, KinematicsWithAndWithoutRecordedShapesMatchTransforms) {
  std::mt19937 rng(7);
  for (const auto& t : topologies()) {
    ModelXd model = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
    ASSERT_TRUE(validate(model, ValidationOptions{true}).ok()) << t.name;  // physical masses and inertias, unit axes, rotations
    const State s = random_state(rng, model.num_coordinates());
    expect_kinematics_match_transforms(model, s, std::string(t.name) + " recorded");
    for (int i = 0; i < model.num_bodies(); ++i) model.edit_body(i);  // forget every shape
    expect_kinematics_match_transforms(model, s, std::string(t.name) + " not recorded");
  }
}

TEST(BodyShape, FixedSizeAndFloatKinematicsEqualTheRuntimeSizedOnShapedFrames) {
  // The same recorded shortcuts at compile-time sizes and in float. Fixed vs runtime-sized: the
  // same operations, to rounding order (1e-14 as above; measured: bit-identical). Float: a few
  // float ulps per product, 8 deep: <= 8 x 4 x 6e-8 = 2e-6 (measured 2.5e-7).
  std::mt19937 rng(10);
  const ModelXd model = random_tree({0, 1, 2, 3, 4, 5, 6}, rng, JointMix::mixed, {}, Frames::shaped);
  const State s = random_state(rng, model.num_coordinates());
  KinematicsData<double, Dynamic, Dynamic> d(model);
  forward_kinematics(model, d, s.R0, s.r0, s.qm);
  link_inertias(model, d);
  const auto fixed = resize_model<7, 7>(model);
  ASSERT_TRUE(fixed.ok());
  KinematicsData<double, 7, 7> df;
  forward_kinematics(fixed.value, df, s.R0, s.r0, VectorN<double, 7>(s.qm));
  link_inertias(fixed.value, df);
  const auto single = fixed.value.cast<float>();
  KinematicsData<float, 7, 7> ds;
  forward_kinematics(single, ds, Eigen::Matrix3f(s.R0.cast<float>()), Eigen::Vector3f(s.r0.cast<float>()),
                     VectorN<float, 7>(s.qm.cast<float>()));
  link_inertias(single, ds);
  for (int i = 0; i < model.num_bodies(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::string at = "body " + std::to_string(i);
    SPART_EXPECT_NEAR_REL(df.R[k], d.R[k], kRouteRel, at + " fixed R");
    SPART_EXPECT_NEAR_REL(df.r[k], d.r[k], kRouteRel, at + " fixed r");
    SPART_EXPECT_NEAR_REL(df.inertia[k], d.inertia[k], kRouteRel, at + " fixed inertia");
    const Eigen::Matrix3d R = ds.R[k].cast<double>(), inertia = ds.inertia[k].cast<double>();
    const Eigen::Vector3d r = ds.r[k].cast<double>();
    SPART_EXPECT_NEAR_REL(R, d.R[k], 2e-6, at + " float R");
    SPART_EXPECT_NEAR_REL(r, d.r[k], 2e-6, at + " float r");
    SPART_EXPECT_NEAR_REL(inertia, d.inertia[k], 2e-6, at + " float inertia");
  }
}

TEST(BodyShapeDeathTest, WritingBehindTheRecordIsCaughtInDebugBuilds) {
#ifdef NDEBUG
  GTEST_SKIP() << "eigen_assert is compiled out of this build";
#else
  std::mt19937 rng(8);
  ModelXd model = random_tree({0, 1, 2}, rng, JointMix::revolute, {}, Frames::shaped);
  Body<double>& kept = model.edit_body(2);
  model.record_shapes();
  kept.axis = Eigen::Vector3d(0.6, 0.0, 0.8);  // through a reference kept across record_shapes()
  KinematicsData<double, Dynamic, Dynamic> d(model);
  const State s = random_state(rng, model.num_coordinates());
  EXPECT_DEATH(forward_kinematics(model, d, s.R0, s.r0, s.qm), "");
#endif
}

}  // namespace
}  // namespace spart::test
