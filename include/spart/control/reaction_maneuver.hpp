// spart/control/reaction_maneuver.hpp - desired- and zero-reaction maneuvers (DRM, ZRM): joint
// rates that give a requested motion of a point on the arm while imposing the base's motion
// (SPART paper Eq. 46-49), in the bounded adjugate form of Eq. (48).
#pragma once

#include "spart/control/floating_base_jacobian.hpp"
#include "spart/control/options_check.hpp"

#include <Eigen/SVD>

#include <cmath>

namespace spart {

template <class Scalar>
struct ReactionManeuverOptions {
  /// Body carrying the controlled point, and the point in that body's CoM frame.
  int body = 0;
  Vector3<Scalar> point = Vector3<Scalar>::Zero();
  /// Rows of the base velocity u0 = [omega0 (base frame); v0] to impose (1 = imposed).
  Vector6<Scalar> base_rows = Vector6<Scalar>::Zero();
  /// Rows of the point's twist [omega; v] (inertial) to impose.
  Vector6<Scalar> task_rows = Vector6<Scalar>::Zero();
  /// Upper bound on k in um = k adj(G) b (Eq. 48): with k = 1/det(G) below the bound this is
  /// G^-1 b; near a singularity k stops growing, so |um| stays bounded.
  Scalar max_gain = Scalar(1e6);
};

/// With the imposed rows selected (their count must equal the number of joints):
///   G = [ -S0 H0^-1 H0m ; St J* ],   b = [ S0 u0_des ; St t_des ] - [ S0 H0^-1 ; St J0 H0^-1 ] M'
/// (Eq. 46-47, 49) and um = k adj(G) b, k = sign(det G) min(1 / |det G|, max_gain) (Eq. 48).
/// The adjugate comes from the SVD G = U diag(s) V^T: adj(G) = det(U) det(V) V diag(prod_{j != i} s_j) U^T,
/// finite even where G is singular; with k's sign that of det(G), um = |k| V diag(...) U^T b.
/// ZRM: u0_des = 0 (or only omega0 = 0) and M' = 0.
template <class Scalar, int N, int NB = N>
class ReactionManeuver {
 public:
  using Options = ReactionManeuverOptions<Scalar>;

  /// nullptr when the options suit the model, else what is wrong, naming the option.
  static const char* check(const Model<Scalar, N, NB>& model, const Options& options) noexcept {
    if (!detail::is_body_of(model, options.body)) return "ReactionManeuverOptions::body: not a body of the model";
    if (!options.point.allFinite()) return "ReactionManeuverOptions::point: must be finite";
    if (!detail::is_selection(options.base_rows)) return "ReactionManeuverOptions::base_rows: each entry must be 0 or 1";
    if (!detail::is_selection(options.task_rows)) return "ReactionManeuverOptions::task_rows: each entry must be 0 or 1";
    if (options.base_rows.sum() + options.task_rows.sum() != static_cast<Scalar>(model.num_coordinates()))
      return "ReactionManeuverOptions::base_rows, task_rows: the imposed rows must be as many as the joint coordinates";
    if (!(options.max_gain > Scalar(0))) return "ReactionManeuverOptions::max_gain: must be > 0";
    return nullptr;
  }

  /// Refused options (check()) leave a controller whose calls return NaN rates: see error().
  ReactionManeuver(const Model<Scalar, N, NB>& model, const Options& options)
      : options_(options), error_(check(model, options)), map_(model),
        svd_(model.num_coordinates(), model.num_coordinates(), Eigen::ComputeFullU | Eigen::ComputeFullV) {
    const int nq = model.num_coordinates();
    G_.setZero(nq, nq);
    b_.setZero(nq);
    work_.setZero(nq);
    rates_.setZero(nq);
    adjugate_singular_values_.setZero(nq);
    if (error_) rates_.setConstant(detail::no_command<Scalar>());
  }

  /// nullptr when the options were accepted; else why they were refused (check()).
  const char* error() const noexcept { return error_; }
  /// Whether the options were accepted (error() is nullptr).
  bool valid() const noexcept { return error_ == nullptr; }

  /// Joint rates for the desired base velocity u0_des and point twist t_des given the momentum M'.
  /// Needs update_kinematics. Refused options (error()) give NaN rates.
  template <class D0, class DT, class DP>
  const VectorN<Scalar, N>& operator()(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                       DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<D0>& base_velocity,
                                       const Eigen::MatrixBase<DT>& desired_twist,
                                       const Eigen::MatrixBase<DP>& momentum) noexcept {
    if (error_) return rates_;  // NaN since construction
    rates_.setZero();
    const auto k = static_cast<std::size_t>(options_.body);
    map_.update(model, kin, dyn, options_.body, kin.r[k] + kin.R[k] * options_.point);
    const Vector6<Scalar> drift = map_.base_drift(momentum);  // H0^-1 M'
    const Vector6<Scalar> task_drift = map_.J0() * drift;
    int row = 0;
    for (int i = 0; i < 6; ++i)
      if (options_.base_rows(i) != Scalar(0)) {
        G_.row(row) = -map_.base_response().row(i);
        b_(row++) = base_velocity(i) - drift(i);
      }
    for (int i = 0; i < 6; ++i)
      if (options_.task_rows(i) != Scalar(0)) {
        G_.row(row) = map_.generalized().row(i);
        b_(row++) = desired_twist(i) - task_drift(i);
      }
    svd_.compute(G_);
    const auto& sv = svd_.singularValues();
    const int n = static_cast<int>(sv.size());
    Scalar det_abs(1);
    for (int i = 0; i < n; ++i) det_abs *= sv(i);
    for (int i = 0; i < n; ++i) {
      Scalar prod(1);
      for (int j = 0; j < n; ++j)
        if (j != i) prod *= sv(j);
      adjugate_singular_values_(i) = prod;
    }
    determinant_ = det_abs;
    using std::min;
    gain_ = det_abs > Scalar(0) ? min(Scalar(1) / det_abs, options_.max_gain) : options_.max_gain;
    // um = k adj(G) b = |k| V diag(adj s) U^T b: the signs of k and of det(U) det(V) cancel
    work_.noalias() = svd_.matrixU().transpose() * b_;
    work_ = adjugate_singular_values_.cwiseProduct(work_);
    rates_.noalias() = svd_.matrixV() * work_;
    rates_ *= gain_;
    return rates_;
  }

  /// |det(G)| and |k| of the last call (|k det(G)| = 1 away from singularities, < 1 near them).
  Scalar determinant_magnitude() const noexcept { return determinant_; }
  Scalar gain() const noexcept { return gain_; }
  const FloatingBaseJacobian<Scalar, N, NB>& map() const noexcept { return map_; }

 private:
  Options options_;
  const char* error_ = nullptr;
  FloatingBaseJacobian<Scalar, N, NB> map_;
  Eigen::Matrix<Scalar, N, N> G_;
  VectorN<Scalar, N> b_, work_, rates_, adjugate_singular_values_;
  Eigen::JacobiSVD<Eigen::Matrix<Scalar, N, N>> svd_;
  Scalar determinant_{0}, gain_{0};
};

}  // namespace spart
