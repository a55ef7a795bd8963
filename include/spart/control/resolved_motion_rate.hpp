// spart/control/resolved_motion_rate.hpp - resolved motion-rate control: a desired twist of a
// point on the arm -> joint rates, on a floating base (through the generalized Jacobian) or a
// fixed one, by damped least squares, with joint-rate limits.
#pragma once

#include "spart/control/floating_base_jacobian.hpp"
#include "spart/control/options_check.hpp"

#include <Eigen/Cholesky>

#include <limits>

namespace spart {

template <class Scalar, int N>
struct ResolvedMotionRateOptions {
  /// Body carrying the controlled point, and the point in that body's CoM frame.
  int body = 0;
  Vector3<Scalar> point = Vector3<Scalar>::Zero();
  /// true: free-floating base, the base moves to conserve the momentum (J*); false: base held.
  bool floating_base = true;
  /// Rows of the twist [omega; v] to control (1 = controlled), e.g. a planar task x, y, yaw.
  Vector6<Scalar> task_rows = Vector6<Scalar>::Ones();
  /// Damping lambda of the least-squares solve, in the units of the Jacobian (m for linear rows).
  Scalar damping = Scalar(1e-3);
  /// Joint-rate limits (> 0, one per joint coordinate); the whole solution is scaled down so
  /// none is exceeded. Default: none (infinite). With N = Dynamic the default vector is empty:
  /// build the options from the model, ResolvedMotionRateOptions(model), before setting it.
  VectorN<Scalar, N> max_rate = detail::default_vector<Scalar, N>(std::numeric_limits<Scalar>::infinity());

  ResolvedMotionRateOptions() = default;
  /// max_rate sized for the model's joint coordinates, every one max_rate_all (default: none).
  template <int NB>
  explicit ResolvedMotionRateOptions(const Model<Scalar, N, NB>& model,
                                     Scalar max_rate_all = std::numeric_limits<Scalar>::infinity())
      : max_rate(VectorN<Scalar, N>::Constant(model.num_coordinates(), max_rate_all)) {}
};

/// um = A^T (A A^T + lambda^2 1)^-1 (S t_des - S J0 H0^-1 M') with A = S J* (floating) or
/// A = S Jm (fixed base), S the selection of task rows, then uniformly scaled to the rate limits.
/// Near a singularity the damping keeps |um| bounded (the error along the lost direction is left);
/// lambda = 0 gives the exact (minimum-norm) solution away from singularities.
template <class Scalar, int N, int NB = N>
class ResolvedMotionRate {
 public:
  using Options = ResolvedMotionRateOptions<Scalar, N>;

  /// nullptr when the options suit the model, else what is wrong, naming the option.
  static const char* check(const Model<Scalar, N, NB>& model, const Options& options) noexcept {
    if (!detail::is_body_of(model, options.body)) return "ResolvedMotionRateOptions::body: not a body of the model";
    if (!options.point.allFinite()) return "ResolvedMotionRateOptions::point: must be finite";
    if (!detail::is_selection(options.task_rows)) return "ResolvedMotionRateOptions::task_rows: each entry must be 0 or 1";
    if (!detail::finite_non_negative(options.damping)) return "ResolvedMotionRateOptions::damping: must be finite and >= 0";
    if (options.max_rate.size() != model.num_coordinates())
      return "ResolvedMotionRateOptions::max_rate: needs one limit per joint coordinate of the model "
             "(build the options from the model: ResolvedMotionRateOptions(model, max_rate))";
    for (Eigen::Index i = 0; i < options.max_rate.size(); ++i)
      if (!(options.max_rate(i) > Scalar(0)))
        return "ResolvedMotionRateOptions::max_rate: limits must be > 0 (infinity: no limit)";
    return nullptr;
  }

  /// Refused options (check()) leave a controller whose calls return NaN rates: see error().
  ResolvedMotionRate(const Model<Scalar, N, NB>& model, const Options& options)
      : options_(options), error_(check(model, options)), map_(model) {
    rates_.setZero(model.num_coordinates());
    A_.setZero(6, model.num_coordinates());
    if (error_) rates_.setConstant(detail::no_command<Scalar>());  // the calls return before using the options
  }

  /// nullptr when the options were accepted; else why they were refused (check()).
  const char* error() const noexcept { return error_; }

  /// Joint rates for the desired twist [omega; point velocity] (inertial) of the point, given the
  /// system's generalized momentum M' (FloatingBaseJacobian::momentum; zero when starting at rest).
  /// Needs update_kinematics for the current state. Non-finite input gives non-finite rates, and
  /// so do refused options (error(); ok() is then false).
  template <class DT, class DP>
  const VectorN<Scalar, N>& operator()(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                       DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<DT>& desired_twist,
                                       const Eigen::MatrixBase<DP>& momentum) noexcept {
    if (error_) {
      map_ok_ = false;
      return rates_;
    }
    const auto k = static_cast<std::size_t>(options_.body);
    const Vector3<Scalar> p = kin.r[k] + kin.R[k] * options_.point;
    map_ok_ = map_.update(model, kin, dyn, options_.body, p);
    Vector6<Scalar> error = desired_twist;
    if (options_.floating_base) error.noalias() -= map_.J0() * map_.base_drift(momentum);
    const Matrix6N<Scalar, N>& J = options_.floating_base ? map_.generalized() : map_.Jm();
    A_ = options_.task_rows.asDiagonal() * J;
    error = options_.task_rows.asDiagonal() * error;
    Matrix6<Scalar> system;
    system.noalias() = A_ * A_.transpose();
    system.diagonal().array() += options_.damping * options_.damping;
    // rows not controlled: an identity row with a zero right-hand side, so that the 6x6 solve is
    // the reduced one
    system.diagonal() += (Vector6<Scalar>::Ones() - options_.task_rows);
    const Eigen::LDLT<Matrix6<Scalar>> ldlt(system);
    rates_.noalias() = A_.transpose() * ldlt.solve(error);
    const Scalar scale = (rates_.cwiseAbs().array() / options_.max_rate.array()).maxCoeff();
    if (scale > Scalar(1)) rates_ /= scale;
    return rates_;
  }

  const Options& options() const noexcept { return options_; }
  /// false when the last call's H0 was not positive definite (its rates are then unreliable), or
  /// the options were refused.
  bool ok() const noexcept { return map_ok_; }
  /// The map of the last call (J0, Jm, J*, H0, H0m).
  const FloatingBaseJacobian<Scalar, N, NB>& map() const noexcept { return map_; }

 private:
  Options options_;
  const char* error_ = nullptr;
  FloatingBaseJacobian<Scalar, N, NB> map_;
  Matrix6N<Scalar, N> A_;
  VectorN<Scalar, N> rates_;
  bool map_ok_ = true;
};

}  // namespace spart
