// Attitude helpers: SPART's own numbers (Angles -> R0 in every reference state), round trips,
// and the link to Eigen's quaternions.
#include "support/reference.hpp"

#include "spart/attitude.hpp"
#include "spart/spatial.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace spart {
namespace {

TEST(Attitude, Angles321MatchesSpartOnEveryReferenceState) {
  for (const auto& name : test::reference_names()) {
    const auto f = test::load_reference(name);
    for (const auto& st : f.json["states"]) {
      const Eigen::Vector3d angles = test::matrix(st["inputs"]["Angles"]);
      SPART_EXPECT_NEAR_REL(dcm_from_angles321(angles), test::matrix(st["inputs"]["R0"]), 1e-15, name);
    }
  }
}

Eigen::Matrix3d C1(double a) { return axis_angle_rotation(Eigen::Vector3d::UnitX().eval(), a).transpose(); }
Eigen::Matrix3d C2(double a) { return axis_angle_rotation(Eigen::Vector3d::UnitY().eval(), a).transpose(); }
Eigen::Matrix3d C3(double a) { return axis_angle_rotation(Eigen::Vector3d::UnitZ().eval(), a).transpose(); }

TEST(Attitude, SequencesAreProductsOfElementaryDcms) {
  const Eigen::Vector3d a(0.3, -0.7, 1.9);
  SPART_EXPECT_NEAR_REL(dcm_from_angles321(a), C1(a(0)) * C2(a(1)) * C3(a(2)), 1e-15, "321");
  SPART_EXPECT_NEAR_REL(dcm_from_angles123(a), C3(a(2)) * C2(a(1)) * C1(a(0)), 1e-15, "123");
}

TEST(Attitude, RoundTrips) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3.1, 3.1), half(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d a(u(rng), half(rng), u(rng));
    SPART_EXPECT_NEAR_REL(angles321_from_dcm(dcm_from_angles321(a)), a, 1e-12, "321");
    SPART_EXPECT_NEAR_REL(angles123_from_dcm(dcm_from_angles123(a)), a, 1e-12, "123");
    const Eigen::Matrix3d C = dcm_from_angles321(a);
    const Quaternion4<double> q = quaternion_from_dcm(C);
    EXPECT_NEAR(q.norm(), 1.0, 1e-14);
    SPART_EXPECT_NEAR_REL(dcm_from_quaternion(q), C, 1e-14, "quaternion");
    Eigen::Vector3d axis;
    double angle = 0;
    euler_axis_from_dcm(C, axis, angle);
    SPART_EXPECT_NEAR_REL(dcm_from_euler_axis(axis, angle), C, 1e-13, "Euler axis");
    // SPART's DCM is the transpose of the active rotation that Eigen's quaternion represents.
    SPART_EXPECT_NEAR_REL(to_eigen(q).toRotationMatrix(), C.transpose(), 1e-14, "to_eigen");
    SPART_EXPECT_NEAR_REL(from_eigen(to_eigen(q)), q, 0.0, "from_eigen");
  }
}

TEST(Spatial, AxisRotationOfAFrameMatchesTheRotationMatrixProduct) {
  // forward_kinematics turns the joint frame A as multiply_by_axis_rotation does: for the six signed
  // coordinate axes two columns turn (no rotation matrix), for any other axis Rodrigues'
  // formula; both equal A * axis_angle_rotation(axis, q). Every entry on either side is a sum of
  // three products of numbers of size <= 1 after the rotation's own roundings: at most about six
  // roundings of 1.1e-16 apart, so 1e-15; a wrong column or sign is off by O(1).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d A = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> axes;
  for (int a = 0; a < 3; ++a) {
    axes.push_back(Eigen::Vector3d::Unit(a));
    axes.push_back(-Eigen::Vector3d::Unit(a));
  }
  axes.push_back(Eigen::Vector3d(1, -2, 0.5).normalized());
  axes.push_back(Eigen::Vector3d(0, 1, 1).normalized());  // two nonzero entries: not a coordinate axis
  for (const Eigen::Vector3d& e : axes) {
    const int which = detail::coordinate_axis(e);
    const bool coordinate = (e.array() == 0.0).count() == 2;
    EXPECT_EQ(which >= 0, coordinate) << e.transpose();
    if (coordinate) {
      EXPECT_EQ(e(which % 3), which < 3 ? 1.0 : -1.0) << e.transpose();
    }
    for (int trial = 0; trial < 5; ++trial) {
      const double q = 4.0 * u(rng);
      Eigen::Matrix3d out;
      multiply_by_axis_rotation(A, e, which, std::cos(q), std::sin(q), out);
      const Eigen::Matrix3d expected = A * axis_angle_rotation(e, q);
      EXPECT_LE((out - expected).cwiseAbs().maxCoeff(), 1e-15) << e.transpose() << " q " << q;
    }
  }
  EXPECT_EQ(detail::coordinate_axis(Eigen::Vector3d(0, 0, 0.5)), -1);  // not unit: general path
}

TEST(Attitude, EulerAxisIsThePassiveAxisAngle) {
  const Eigen::Vector3d e = Eigen::Vector3d(1, -2, 0.5).normalized();
  SPART_EXPECT_NEAR_REL(dcm_from_euler_axis(e, 0.8), Eigen::AngleAxisd(0.8, e).toRotationMatrix().transpose(), 1e-15,
                        "Euler_DCM");
  SPART_EXPECT_NEAR_REL(axis_angle_rotation(e, 0.8), Eigen::AngleAxisd(0.8, e).toRotationMatrix(), 1e-15, "active");
  // Scalar-last: the quaternion of a rotation by a about e is [e sin(a/2); cos(a/2)].
  const Quaternion4<double> q = quaternion_from_dcm(dcm_from_euler_axis(e, 0.8));
  SPART_EXPECT_NEAR_REL(q.head<3>(), e * std::sin(0.4), 1e-15, "vector part");
  EXPECT_NEAR(q(3), std::cos(0.4), 1e-15);
}

}  // namespace
}  // namespace spart
