// spart/analysis/workspace.hpp - the reachable fixed-vehicle workspace of a point on the arm:
// a bounded, deterministic sweep of the joint space within the limits (SPART paper Sec. 4.2,
// Fig. 5), and a planar occupancy grid whose boundary cells outline it.
#pragma once

#include "spart/kinematics/forward_kinematics.hpp"
#include "spart/kinematics/jacobian.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace spart {

/// The joint-space grid: `samples` evenly spaced values per joint from its lower to its upper
/// limit, both included (a joint without limits sweeps [-pi, pi)). Sample k is read as a
/// number in base `samples`, joint 1 the fastest digit, so the order is fixed.
template <class Scalar, int N, int NB = N>
class JointSpaceGrid {
 public:
  JointSpaceGrid(const Model<Scalar, N, NB>& model, int samples) : samples_(samples < 2 ? 2 : samples) {
    const int nq = model.num_coordinates();
    lower_.setZero(nq);
    step_.setZero(nq);
    const Scalar pi = Scalar(3.14159265358979323846);
    for (int b = 1; b < model.num_bodies(); ++b) {
      const Body<Scalar>& body = model.body(b);
      if (body.coordinate < 0) continue;
      const int j = body.coordinate;
      const bool limited = (Eigen::numext::isfinite)(body.limits.lower) && (Eigen::numext::isfinite)(body.limits.upper);
      lower_(j) = limited ? body.limits.lower : -pi;
      const Scalar span = limited ? body.limits.upper - body.limits.lower : Scalar(2) * pi;
      step_(j) = span / Scalar(limited ? samples_ - 1 : samples_);
    }
    count_ = 1;  // saturates rather than overflows: a grid that large is not swept anyway
    for (int j = 0; j < nq; ++j)
      count_ = count_ > std::numeric_limits<long long>::max() / samples_ ? std::numeric_limits<long long>::max()
                                                                        : count_ * samples_;
  }

  /// Number of samples, samples^n (saturated at the largest long long).
  long long size() const noexcept { return count_; }
  int samples_per_joint() const noexcept { return samples_; }

  /// The joint values of sample k (0 <= k < size()).
  template <class DQ>
  void sample(long long k, DQ&& q) const noexcept {
    for (int j = 0; j < lower_.size(); ++j) {
      q(j) = lower_(j) + step_(j) * static_cast<Scalar>(k % samples_);
      k /= samples_;
    }
  }

 private:
  int samples_;
  long long count_ = 1;
  VectorN<Scalar, N> lower_, step_;
};

/// A planar occupancy grid over [x0, x0 + nx h) x [y0, y0 + ny h) with square cells of side h.
/// Storage is sized once, at construction; marking and queries allocate nothing.
template <class Scalar>
class OccupancyGrid {
 public:
  OccupancyGrid(Scalar x0, Scalar y0, Scalar cell, int nx, int ny)
      : x0_(x0), y0_(y0), cell_(cell), nx_(nx), ny_(ny), cells_(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0) {}

  int nx() const noexcept { return nx_; }
  int ny() const noexcept { return ny_; }
  Scalar cell() const noexcept { return cell_; }
  /// Centre of cell (i, j).
  Scalar x(int i) const noexcept { return x0_ + (Scalar(i) + Scalar(0.5)) * cell_; }
  Scalar y(int j) const noexcept { return y0_ + (Scalar(j) + Scalar(0.5)) * cell_; }

  /// The cell (i, j) holding (x, y); false when the point is outside the grid (or not finite).
  bool cell_of(Scalar x, Scalar y, int& i, int& j) const noexcept {
    using std::floor;
    const Scalar fi = floor((x - x0_) / cell_), fj = floor((y - y0_) / cell_);
    if (!(fi >= Scalar(0) && fj >= Scalar(0) && fi < Scalar(nx_) && fj < Scalar(ny_))) return false;
    i = static_cast<int>(fi);
    j = static_cast<int>(fj);
    return true;
  }
  /// Marks the cell holding (x, y); false when the point is outside the grid (or not finite).
  bool mark(Scalar x, Scalar y) noexcept {
    int i = 0, j = 0;
    if (!cell_of(x, y, i, j)) return false;
    cells_[index(i, j)] = 1;
    return true;
  }
  bool occupied(int i, int j) const noexcept {
    return i >= 0 && j >= 0 && i < nx_ && j < ny_ && cells_[index(i, j)] != 0;
  }
  /// An occupied cell with an empty (or outside) 4-neighbour: the outline, outer and inner.
  bool boundary(int i, int j) const noexcept {
    return occupied(i, j) && (!occupied(i - 1, j) || !occupied(i + 1, j) || !occupied(i, j - 1) || !occupied(i, j + 1));
  }
  long long count() const noexcept {
    long long n = 0;
    for (std::uint8_t c : cells_) n += c;
    return n;
  }

 private:
  std::size_t index(int i, int j) const noexcept {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
  }
  Scalar x0_, y0_, cell_;
  int nx_, ny_;
  std::vector<std::uint8_t> cells_;
};

/// Sweeps the joint-space grid with the base held at (R0, r0): for every sample, forward
/// kinematics, then visit(q, kin, p) with p the inertial position of `point` (body CoM frame)
/// on `body`. Returns the number of samples visited. Allocates nothing; the cost is
/// grid.size() forward kinematics (and whatever visit does).
template <class Scalar, int N, int NB, class DR, class Dr, class DP, class Visitor>
long long sweep_workspace(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                          const JointSpaceGrid<Scalar, N, NB>& grid, VectorN<Scalar, N>& q,
                          const Eigen::MatrixBase<DR>& R0, const Eigen::MatrixBase<Dr>& r0, int body,
                          const Eigen::MatrixBase<DP>& point, Visitor&& visit) noexcept {
  for (long long k = 0; k < grid.size(); ++k) {
    grid.sample(k, q);
    forward_kinematics(model, kin, R0, r0, q);
    const Vector3<Scalar> p = point_on_body(kin, body, Vector3<Scalar>(point));
    visit(static_cast<const VectorN<Scalar, N>&>(q), static_cast<const KinematicsData<Scalar, N, NB>&>(kin), p);
  }
  return grid.size();
}

}  // namespace spart
