// spart/analysis/straight_path.hpp - the straight-path workspace of a floating (or fixed)
// base system (SPART paper Sec. 4.2, Fig. 6): from a starting configuration at rest, move a
// point of the arm along a straight line, the base free to react with the momentum conserved
// (zero), until a joint limit or a singularity stops it. Run it once per direction; the end
// points outline the workspace reachable from that configuration.
#pragma once

#include "spart/control/resolved_motion_rate.hpp"
#include "spart/simulation/rk4.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spart {

/// Why a straight path ended.
enum class PathStop {
  distance,     ///< the whole max_distance was travelled
  joint_limit,  ///< a joint reached its position limit (StraightPathResult::joint says which)
  singularity,  ///< the line needs joint rates above max_joint_rate: the Jacobian is (near) singular
  off_path,     ///< the point left the line by more than path_tolerance (a damped solve near a singularity)
  failed,       ///< a non-finite state or a base inertia that is not positive definite, or a zero direction
};

inline const char* to_string(PathStop stop) noexcept {
  switch (stop) {
    case PathStop::distance: return "distance";
    case PathStop::joint_limit: return "joint_limit";
    case PathStop::singularity: return "singularity";
    case PathStop::off_path: return "off_path";
    case PathStop::failed: return "failed";
  }
  return "unknown";
}

template <class Scalar>
struct StraightPathOptions {
  /// Body carrying the moving point, and the point in that body's CoM frame.
  int body = 0;
  Vector3<Scalar> point = Vector3<Scalar>::Zero();
  /// true: the base floats with zero momentum (J*, Eq. 46-47); false: the base is held.
  bool floating_base = true;
  /// Linear rows of the point's velocity that follow the line (1 = follows): all three in
  /// space, {x, y} for a planar arm. The other rows are left free.
  Vector3<Scalar> rows = Vector3<Scalar>::Ones();
  /// Path length of one RK4 step and the most a path may travel (m).
  Scalar step = Scalar(1e-3);
  Scalar max_distance = Scalar(10);
  /// Singularity: the line needs more than this joint rate (rad or m) per metre of path.
  Scalar max_joint_rate = Scalar(100);
  /// Largest distance of the point from the line (across it, within the rows) before the path
  /// counts as lost (m).
  Scalar path_tolerance = Scalar(1e-4);
  /// Feedback of the distance to the line's current point (1/m of path): keeps integration
  /// error from accumulating; the line is followed exactly without it to RK4's error.
  Scalar feedback = Scalar(100);
  /// Bisections of the last step that locate the stop: it is found to step * 2^-refinements.
  int refinements = 30;
};

template <class Scalar>
struct StraightPathResult {
  PathStop stop = PathStop::failed;
  Vector3<Scalar> start = Vector3<Scalar>::Zero();  ///< the point at the start (inertial)
  Vector3<Scalar> end = Vector3<Scalar>::Zero();    ///< where the path ended (inertial)
  Scalar distance = Scalar(0);                      ///< distance travelled along the line (m)
  Scalar max_deviation = Scalar(0);                 ///< largest distance from the line seen (m)
  int joint = -1;                                   ///< the coordinate at its limit (joint_limit)
  int steps = 0;                                    ///< accepted RK4 steps
};

/// Moves the point of StraightPathOptions along straight lines. Per unit path length s the
/// point's velocity is the line's direction d plus feedback k (p0 + s d - p) on the chosen rows;
/// resolved motion rate (exact, undamped) gives the joint rates qm' and, floating, the base
/// responds with u0 = -H0^-1 H0m qm' (Eq. 46 with M' = 0). The configuration (base attitude
/// quaternion, r0, qm) is integrated in s by RK4. A step that would break a condition (joint
/// limit, rate above max_joint_rate, off the line, non-finite) is bisected until the stop is
/// located; the path ends there, and the result says why.
/// Cost: 5 O(n) evaluations per step (4 RK4 stages, each a kinematics pass, the base rows of H
/// and one 6x6 solve, and the end point's kinematics), and as many per refinement at the stop.
/// Build once; run() allocates nothing. The start is taken at rest (its velocities are
/// ignored); a start outside the joint limits stops at once (joint_limit, distance 0).
template <class Scalar, int N, int NB = N>
class StraightPath {
 public:
  using State = FloatingBaseState<Scalar, N>;
  using Options = StraightPathOptions<Scalar>;
  using Result = StraightPathResult<Scalar>;

  StraightPath(const Model<Scalar, N, NB>& model, const Options& options)
      : options_(options),
        rmrc_(model, rate_options(model, options)),
        rk4_(model.num_coordinates()),
        trial_(model.num_coordinates()),
        best_(model.num_coordinates()) {
    const int nq = model.num_coordinates();
    lower_ = VectorN<Scalar, N>::Constant(nq, -std::numeric_limits<Scalar>::infinity());
    upper_ = VectorN<Scalar, N>::Constant(nq, std::numeric_limits<Scalar>::infinity());
    for (int b = 1; b < model.num_bodies(); ++b) {
      const Body<Scalar>& body = model.body(b);
      if (body.coordinate < 0) continue;
      lower_(body.coordinate) = body.limits.lower;
      upper_(body.coordinate) = body.limits.upper;
    }
  }

  const Options& options() const noexcept { return options_; }

  /// One path from `start` along `direction` (inertial; normalized here). `end` receives the
  /// final configuration (velocities zero). visit(s, state, point, kin) is called at the start
  /// and after every accepted step; kin holds that state's poses (forward_kinematics only:
  /// call link_inertias and velocities on a copy for more). A zero or non-finite direction, or
  /// a step that is not positive, fails at once.
  template <class DD, class Visitor>
  Result run(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin, DynamicsData<Scalar, N, NB>& dyn,
             const State& start, const Eigen::MatrixBase<DD>& direction, State& end, Visitor&& visit) noexcept {
    Result result;
    end = start;
    end.base_velocity.setZero();
    end.joint_rates.setZero();
    end.base_attitude.normalize();
    const Vector3<Scalar> masked = options_.rows.asDiagonal() * Vector3<Scalar>(direction);
    const Scalar length = masked.norm();
    if (!(length > Scalar(0)) || !(Eigen::numext::isfinite)(length) || !(options_.step > Scalar(0))) return result;
    direction_ = masked / length;
    origin_ = point(model, kin, end);
    result.start = origin_;
    result.end = origin_;
    visit(Scalar(0), static_cast<const State&>(end), static_cast<const Vector3<Scalar>&>(origin_),
          static_cast<const KinematicsData<Scalar, N, NB>&>(kin));

    result.stop = PathStop::distance;
    Scalar s = Scalar(0);
    while (s < options_.max_distance) {
      const Scalar h = std::min(options_.step, options_.max_distance - s);
      const PathStop why = try_step(model, kin, dyn, end, s, h, trial_);
      if (why != PathStop::distance) {
        result.stop = why;
        s += locate_stop(model, kin, dyn, end, s, h, result.stop);  // end: the last good state
        break;
      }
      end = trial_;
      s += h;
      ++result.steps;
      result.max_deviation = std::max(result.max_deviation, deviation(last_point_));
      visit(s, static_cast<const State&>(end), static_cast<const Vector3<Scalar>&>(last_point_),
            static_cast<const KinematicsData<Scalar, N, NB>&>(kin));
    }
    result.end = point(model, kin, end);
    result.distance = (result.end - origin_).dot(direction_);
    result.max_deviation = std::max(result.max_deviation, deviation(result.end));
    if (result.stop == PathStop::joint_limit) result.joint = nearest_limit(end);
    return result;
  }

  template <class DD>
  Result run(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin, DynamicsData<Scalar, N, NB>& dyn,
             const State& start, const Eigen::MatrixBase<DD>& direction, State& end) noexcept {
    return run(model, kin, dyn, start, direction, end, [](Scalar, const State&, const Vector3<Scalar>&, const auto&) {});
  }

 private:
  static ResolvedMotionRateOptions<Scalar, N> rate_options(const Model<Scalar, N, NB>& model, const Options& o) {
    ResolvedMotionRateOptions<Scalar, N> r(model);  // no rate limit
    r.body = o.body;
    r.point = o.point;
    r.floating_base = o.floating_base;
    r.task_rows << Scalar(0), Scalar(0), Scalar(0), o.rows;
    r.damping = Scalar(0);  // exact: a singularity shows as growing rates, which stop the path
    return r;
  }

  /// Kinematics of the configuration x (at rest) and the point's inertial position.
  Vector3<Scalar> point(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin, const State& x) noexcept {
    forward_kinematics(model, kin, x.base_rotation(), x.base_position, x.joint_positions);
    return point_on_body(kin, options_.body, options_.point);
  }

  /// Bisects the step length in (0, h] from x (at s), whose full step broke a condition: x
  /// becomes the furthest acceptable state found, `why` the condition that the shortest
  /// rejected trial broke. Returns the length advanced.
  Scalar locate_stop(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                     DynamicsData<Scalar, N, NB>& dyn, State& x, Scalar s, Scalar h, PathStop& why) noexcept {
    Scalar lo = Scalar(0), hi = h;
    best_ = x;
    for (int r = 0; r < options_.refinements; ++r) {
      const Scalar mid = (lo + hi) / Scalar(2);
      const PathStop w = try_step(model, kin, dyn, x, s, mid, trial_);
      if (w == PathStop::distance) {
        lo = mid;
        best_ = trial_;
      } else {
        hi = mid;
        why = w;
      }
    }
    x = best_;
    return lo;
  }

  /// Distance of p from the line, within the followed rows.
  Scalar deviation(const Vector3<Scalar>& p) const noexcept {
    const Vector3<Scalar> e = options_.rows.asDiagonal() * (p - origin_);
    return (e - e.dot(direction_) * direction_).norm();
  }

  /// y = one RK4 step of length h from x at path length s; distance when y is acceptable,
  /// otherwise the condition it breaks.
  PathStop try_step(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                    DynamicsData<Scalar, N, NB>& dyn, const State& x, Scalar s, Scalar h, State& y) noexcept {
    y = x;
    failed_ = false;
    singular_ = false;
    rk4_.step(y, s, h, [&](const State& z, Scalar t, typename RungeKutta4<Scalar, N>::Rate& rate) {
      rates(model, kin, dyn, z, t, rate);
    });
    if (failed_ || !y.joint_positions.allFinite() || !y.base_position.allFinite() || !y.base_attitude.coeffs().allFinite())
      return PathStop::failed;
    if (singular_) return PathStop::singularity;
    for (int j = 0; j < y.joint_positions.size(); ++j)
      if (y.joint_positions(j) < lower_(j) || y.joint_positions(j) > upper_(j)) return PathStop::joint_limit;
    last_point_ = point(model, kin, y);
    if (deviation(last_point_) > options_.path_tolerance) return PathStop::off_path;
    return PathStop::distance;
  }

  /// The configuration's rate per unit path length: qm' by resolved motion rate, u0 from zero momentum.
  void rates(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin, DynamicsData<Scalar, N, NB>& dyn,
             const State& z, Scalar t, typename RungeKutta4<Scalar, N>::Rate& rate) noexcept {
    const Vector3<Scalar> p = point(model, kin, z);
    link_inertias(model, kin);
    Vector6<Scalar> twist = Vector6<Scalar>::Zero();
    twist.template tail<3>() = direction_ + options_.feedback * (origin_ + t * direction_ - p);
    rate.joint_rates = rmrc_(model, kin, dyn, twist, Vector6<Scalar>::Zero());
    if (options_.floating_base)
      rate.base_velocity.noalias() = -rmrc_.map().base_response() * rate.joint_rates;
    else
      rate.base_velocity.setZero();
    rate.base_acceleration.setZero();
    rate.joint_accelerations.setZero();
    if (!rmrc_.ok() || !rate.joint_rates.allFinite() || !rate.base_velocity.allFinite()) {
      failed_ = true;
      rate.joint_rates.setZero();  // keep the trial finite; failed_ rejects it
      rate.base_velocity.setZero();
    } else if (rate.joint_rates.cwiseAbs().maxCoeff() > options_.max_joint_rate) {
      singular_ = true;
    }
  }

  /// The coordinate nearest its limit (after a joint_limit stop: the one at its limit).
  int nearest_limit(const State& x) const noexcept {
    int best = -1;
    Scalar margin = std::numeric_limits<Scalar>::infinity();
    for (int j = 0; j < x.joint_positions.size(); ++j) {
      const Scalar m = std::min(x.joint_positions(j) - lower_(j), upper_(j) - x.joint_positions(j));
      if (m < margin) {
        margin = m;
        best = j;
      }
    }
    return best;
  }

  Options options_;
  ResolvedMotionRate<Scalar, N, NB> rmrc_;
  RungeKutta4<Scalar, N> rk4_;
  State trial_, best_;
  VectorN<Scalar, N> lower_, upper_;
  Vector3<Scalar> direction_ = Vector3<Scalar>::Zero(), origin_ = Vector3<Scalar>::Zero();
  Vector3<Scalar> last_point_ = Vector3<Scalar>::Zero();  // of the last trial state
  bool failed_ = false, singular_ = false;
};

}  // namespace spart
