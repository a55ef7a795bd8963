// The fixed-vehicle workspace of a planar 2R arm with joint limits against its closed form:
// the end-effector at distance r(q2) = sqrt(l1^2 + l2^2 + 2 l1 l2 cos q2) from joint 1, at polar
// angle q1 + atan2(l2 sin q2, l1 + l2 cos q2). Every swept point is the forward kinematics of
// joint values within the limits; the occupancy grid covers the analytic set and nothing else,
// within the sampling resolution.
#include "../support/random_models.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace spart::test {
namespace {

constexpr double kL = 0.5;                                   // link length (Table 2)
constexpr double kPi = 3.14159265358979323846;
const double kLimit1 = 90 * kPi / 180, kLimit2 = 115 * kPi / 180;

/// Is (x, y) (relative to joint 1) reachable by the 2R arm within its limits? Analytic.
bool reachable(double x, double y) {
  const double r = std::hypot(x, y);
  const double c2 = (r * r - 2 * kL * kL) / (2 * kL * kL);
  if (c2 > 1 || c2 < std::cos(kLimit2)) return false;
  const double q2 = std::acos(c2);
  for (double s : {q2, -q2}) {  // elbow up and down
    const double q1 = std::atan2(y, x) - std::atan2(kL * std::sin(s), kL + kL * std::cos(s));
    const double w = std::remainder(q1, 2 * kPi);
    if (std::abs(w) <= kLimit1) return true;
  }
  return false;
}

TEST(Workspace, Planar2RMatchesTheAnnulusSectors) {
  const auto arm = planar_arm<double, 2>();
  KinematicsData<double, 2> kin(arm.model);
  const JointSpaceGrid<double, 2> grid(arm.model, 361);  // 0.5 and 0.64 deg steps
  ASSERT_EQ(grid.size(), 361LL * 361LL);
  const double h = 0.02;  // m, cell side
  OccupancyGrid<double> cells(-1.1, -1.1, h, 110, 110);
  Eigen::Vector2d q;
  const Eigen::Vector3d joint1(0.375, 0, 0);  // the base is held at the origin
  long long outside_limits = 0, fk_mismatch = 0;
  const long long visited = sweep_workspace(
      arm.model, kin, grid, q, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 2, arm.end_effector.p,
      [&](const Eigen::Vector2d& qs, const KinematicsData<double, 2>&, const Eigen::Vector3d& p) {
        if (std::abs(qs(0)) > kLimit1 + 1e-12 || std::abs(qs(1)) > kLimit2 + 1e-12) ++outside_limits;
        const Eigen::Vector3d closed(kL * std::cos(qs(0)) + kL * std::cos(qs(0) + qs(1)),
                                     kL * std::sin(qs(0)) + kL * std::sin(qs(0) + qs(1)), 0.0);
        if ((p - joint1 - closed).norm() > 1e-14) ++fk_mismatch;
        cells.mark(p.x() - joint1.x(), p.y() - joint1.y());
      });
  EXPECT_EQ(visited, grid.size());
  EXPECT_EQ(outside_limits, 0);
  EXPECT_EQ(fk_mismatch, 0);
  // Sampling at 0.64 deg moves the tip by at most 1.0 m x 0.011 rad = 11 mm < h / sqrt(2), so
  // every cell whose whole square is reachable gets a sample; a cell marked must touch the
  // analytic set (a reachable point within one cell of its centre).
  long long missed = 0, spurious = 0, interior = 0;
  for (int i = 0; i < cells.nx(); ++i)
    for (int j = 0; j < cells.ny(); ++j) {
      const double x = cells.x(i), y = cells.y(j), d = h / 2;
      const bool corners = reachable(x - d, y - d) && reachable(x + d, y - d) && reachable(x - d, y + d) &&
                           reachable(x + d, y + d) && reachable(x, y);
      bool near = false;  // any reachable point within one cell of the centre (steps of h / 4)
      for (int a = -4; a <= 4 && !near; ++a)
        for (int b = -4; b <= 4 && !near; ++b) near = reachable(x + a * d / 2, y + b * d / 2);
      if (corners) ++interior;
      if (corners && !cells.occupied(i, j)) ++missed;
      if (cells.occupied(i, j) && !near) ++spurious;
    }
  std::printf("2R workspace: %lld cells marked, %lld fully reachable, missed %lld, spurious %lld\n", cells.count(),
              interior, missed, spurious);
  EXPECT_GT(interior, 1000);  // the set is not trivially small
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(spurious, 0);
}

TEST(Workspace, GridIsDeterministicAndBounded) {
  const auto arm = nps_arm();
  const JointSpaceGrid<double, 4> grid(arm.model, 5);
  EXPECT_EQ(grid.size(), 625);
  Eigen::Vector4d first, last;
  grid.sample(0, first);
  grid.sample(grid.size() - 1, last);
  for (int j = 0; j < 4; ++j) {
    EXPECT_DOUBLE_EQ(first(j), arm.model.body(j + 1).limits.lower);
    EXPECT_NEAR(last(j), arm.model.body(j + 1).limits.upper, 1e-15);
  }
  OccupancyGrid<double> cells(0, 0, 1, 3, 3);
  EXPECT_FALSE(cells.mark(-0.1, 0.5));
  EXPECT_FALSE(cells.mark(std::nan(""), 0.5));
  EXPECT_TRUE(cells.mark(1.5, 1.5));
  EXPECT_TRUE(cells.boundary(1, 1));  // alone: all its neighbours are empty
  EXPECT_EQ(cells.count(), 1);
}

TEST(Workspace, OccupancyGridCellOfCentresAndOutside) {
  OccupancyGrid<double> g(-1.0, 2.0, 0.25, 8, 4);
  int i = -1, j = -1;
  for (int ci = 0; ci < g.nx(); ++ci)
    for (int cj = 0; cj < g.ny(); ++cj) {
      ASSERT_TRUE(g.cell_of(g.x(ci), g.y(cj), i, j));
      EXPECT_EQ(i, ci);
      EXPECT_EQ(j, cj);
    }
  EXPECT_FALSE(g.cell_of(-1.01, 2.1, i, j));  // left of x0
  EXPECT_FALSE(g.cell_of(0.0, 3.0, i, j));    // y0 + ny h is outside
  EXPECT_FALSE(g.cell_of(std::nan(""), 2.1, i, j));
  EXPECT_EQ(g.count(), 0);  // cell_of marks nothing
}

}  // namespace
}  // namespace spart::test
