// spart/control/transpose_jacobian.hpp - transpose-Jacobian control: an operational-space PD
// on the pose error of a point on the arm, mapped to joint torques.
#pragma once

#include "spart/control/floating_base_jacobian.hpp"
#include "spart/control/options_check.hpp"

#include <Eigen/Geometry>

namespace spart {

template <class Scalar>
struct TransposeJacobianOptions {
  /// Body carrying the controlled frame, and the frame in that body's CoM frame.
  int body = 0;
  Vector3<Scalar> point = Vector3<Scalar>::Zero();
  Matrix3<Scalar> orientation = Matrix3<Scalar>::Identity();
  /// Gains on [orientation error; position error] and on [angular; linear] velocity error
  /// (zero on a row leaves that direction free).
  Vector6<Scalar> stiffness = Vector6<Scalar>::Zero();
  Vector6<Scalar> damping = Vector6<Scalar>::Zero();
  /// Joint-rate damping D: tau -= D qdot. The task-space damping does not reach the motions of a
  /// redundant arm that leave the point still (its null space); D damps them.
  Scalar joint_damping = Scalar(0);
  /// true: free-floating base, torques tau = J*^T F (the base is not actuated); false: Jm^T F.
  bool floating_base = true;
};

/// F = K_p e + K_d (t_des - t), e = [rotation vector of R_des R^T; p_des - p], and
/// tau_m = J*^T F - D qdot (floating) or Jm^T F - D qdot (fixed base). Holds no singularity: near one, the
/// torques in the lost direction vanish instead of growing. Non-finite input gives non-finite
/// torques, and so do refused options (error()).
template <class Scalar, int N, int NB = N>
class TransposeJacobian {
 public:
  using Options = TransposeJacobianOptions<Scalar>;

  /// nullptr when the options suit the model, else what is wrong, naming the option.
  static const char* check(const Model<Scalar, N, NB>& model, const Options& options) noexcept {
    if (!detail::is_body_of(model, options.body)) return "TransposeJacobianOptions::body: not a body of the model";
    if (!options.point.allFinite()) return "TransposeJacobianOptions::point: must be finite";
    if (detail::check_rotation(options.orientation) != ErrorCode::none)  // the rule for a model's rotations
      return "TransposeJacobianOptions::orientation: not a rotation matrix";
    if (!detail::finite_non_negative(options.stiffness)) return "TransposeJacobianOptions::stiffness: gains must be finite and >= 0";
    if (!detail::finite_non_negative(options.damping)) return "TransposeJacobianOptions::damping: gains must be finite and >= 0";
    if (!detail::finite_non_negative(options.joint_damping)) return "TransposeJacobianOptions::joint_damping: must be finite and >= 0";
    return nullptr;
  }

  /// Refused options (check()) leave a controller whose calls return NaN torques: see error().
  TransposeJacobian(const Model<Scalar, N, NB>& model, const Options& options)
      : options_(options), error_(check(model, options)), map_(model) {
    torques_.setZero(model.num_coordinates());
    if (error_) torques_.setConstant(detail::no_command<Scalar>());  // the calls return before using the options
  }

  /// nullptr when the options were accepted; else why they were refused (check()).
  const char* error() const noexcept { return error_; }

  /// Joint torques towards the pose (R_des, p_des) with desired twist t_des = [omega; v] (inertial).
  /// Needs update_kinematics for the current state (positions and velocities).
  template <class DR, class Dp, class DT>
  const VectorN<Scalar, N>& operator()(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                                       DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<DR>& R_des,
                                       const Eigen::MatrixBase<Dp>& p_des,
                                       const Eigen::MatrixBase<DT>& desired_twist) noexcept {
    if (error_) return torques_;
    const auto k = static_cast<std::size_t>(options_.body);
    const Vector3<Scalar> p = kin.r[k] + kin.R[k] * options_.point;
    const Matrix3<Scalar> R = kin.R[k] * options_.orientation;
    map_.update(model, kin, dyn, options_.body, p);
    const Eigen::AngleAxis<Scalar> rotation(Matrix3<Scalar>(R_des * R.transpose()));
    Vector6<Scalar> error;
    error.template head<3>() = rotation.angle() * rotation.axis();
    error.template tail<3>() = p_des - p;
    Vector6<Scalar> twist;  // of the controlled point
    twist.template head<3>() = kin.twist[k].template head<3>();
    twist.template tail<3>() = kin.twist[k].template tail<3>() + kin.twist[k].template head<3>().cross(p - kin.r[k]);
    const Vector6<Scalar> F =
        options_.stiffness.cwiseProduct(error) + options_.damping.cwiseProduct(desired_twist - twist);
    torques_.noalias() = (options_.floating_base ? map_.generalized() : map_.Jm()).transpose() * F;
    torques_ -= options_.joint_damping * kin.joint_rates;
    return torques_;
  }

 private:
  Options options_;
  const char* error_ = nullptr;
  FloatingBaseJacobian<Scalar, N, NB> map_;
  VectorN<Scalar, N> torques_;
};

}  // namespace spart
