// spart/control/computed_torque.hpp - joint-level tracking by computed torque (inverse dynamics
// plus PD), and base-reaction compensation: the base force that gives the base a chosen
// acceleration (zero: no reaction) while the arm follows a commanded motion.
#pragma once

#include "spart/control/options_check.hpp"
#include "spart/dynamics/inverse_dynamics.hpp"

namespace spart {

template <class Scalar, int N>
struct ComputedTorqueOptions {
  /// Joint position and rate gains (per joint coordinate, 1/s^2 and 1/s, finite and >= 0).
  /// Default zero (feedforward only). With N = Dynamic the default vectors are empty: build the
  /// options from the model, ComputedTorqueOptions(model), before setting them.
  VectorN<Scalar, N> stiffness = detail::default_vector<Scalar, N>(Scalar(0));
  VectorN<Scalar, N> damping = detail::default_vector<Scalar, N>(Scalar(0));

  ComputedTorqueOptions() = default;
  /// One gain per joint coordinate of the model, every one stiffness and damping.
  template <int NB>
  explicit ComputedTorqueOptions(const Model<Scalar, N, NB>& model, Scalar stiffness_gain = Scalar(0),
                                 Scalar damping_gain = Scalar(0))
      : stiffness(VectorN<Scalar, N>::Constant(model.num_coordinates(), stiffness_gain)),
        damping(VectorN<Scalar, N>::Constant(model.num_coordinates(), damping_gain)) {}
};

/// qddot_cmd = qddot_des + K_d (qdot_des - qdot) + K_p (q_des - q), then
///  - floating base (base unactuated): tau_m from floating_inverse_dynamics(qddot_cmd); with an
///    exact model the joint error obeys e'' + K_d e' + K_p e = 0;
///  - base_reaction(): flying base, tau0 and tau_m from inverse_dynamics(u0dot_des, qddot_cmd):
///    the base gets exactly u0dot_des (zero: the arm's reaction is cancelled by the base
///    actuators, SPART's base-reaction compensation).
/// External wrenches wF0, wFm known to the controller enter both. Returns false where the
/// dynamics call does (singular base block, non-finite input), and on every call of a controller
/// whose options were refused (error()), whose torques are then NaN.
template <class Scalar, int N, int NB = N>
class ComputedTorque {
 public:
  using Options = ComputedTorqueOptions<Scalar, N>;

  /// nullptr when the options suit the model, else what is wrong, naming the option.
  static const char* check(const Model<Scalar, N, NB>& model, const Options& options) noexcept {
    const int nq = model.num_coordinates();
    if (options.stiffness.size() != nq)
      return "ComputedTorqueOptions::stiffness: needs one gain per joint coordinate of the model "
             "(build the options from the model: ComputedTorqueOptions(model, stiffness, damping))";
    if (options.damping.size() != nq)
      return "ComputedTorqueOptions::damping: needs one gain per joint coordinate of the model "
             "(build the options from the model: ComputedTorqueOptions(model, stiffness, damping))";
    if (!detail::finite_non_negative(options.stiffness)) return "ComputedTorqueOptions::stiffness: gains must be finite and >= 0";
    if (!detail::finite_non_negative(options.damping)) return "ComputedTorqueOptions::damping: gains must be finite and >= 0";
    return nullptr;
  }

  /// Refused options (check()) leave a controller that gives no command: see error().
  ComputedTorque(const Model<Scalar, N, NB>& model, const Options& options)
      : options_(options), error_(check(model, options)) {
    const int nq = model.num_coordinates();
    command_.setZero(nq);
    torques_.setZero(nq);
    if (error_) {
      torques_.setConstant(detail::no_command<Scalar>());
      base_acceleration_.setConstant(detail::no_command<Scalar>());
    }
  }

  /// nullptr when the options were accepted; else why they were refused (check()).
  const char* error() const noexcept { return error_; }

  /// Floating base: joint torques for the reference (q_des, qdot_des, qddot_des) from the
  /// measured q (the rates are those of update_kinematics). Writes the resulting base
  /// acceleration into base_acceleration().
  template <class DQ, class DQd, class DQdd, class DQddd, class DF0, class DFm>
  [[nodiscard]] bool operator()(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<DQ>& q,
                                const Eigen::MatrixBase<DQd>& q_des, const Eigen::MatrixBase<DQdd>& qdot_des,
                                const Eigen::MatrixBase<DQddd>& qddot_des, const Eigen::MatrixBase<DF0>& wF0,
                                const Eigen::MatrixBase<DFm>& wFm) noexcept {
    if (error_) return false;
    reference(kin, q, q_des, qdot_des, qddot_des);
    return floating_inverse_dynamics(model, kin, dyn, command_, wF0, wFm, base_acceleration_, torques_);
  }

  /// Flying base: base force tau0 and joint torques that give the base the acceleration
  /// u0dot_des (zero for no reaction) while the joints track the reference. Returns false, with
  /// NaN commands, when the options were refused (error()).
  template <class D0dd, class DQ, class DQd, class DQdd, class DQddd, class DF0, class DFm>
  [[nodiscard]] bool base_reaction(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& kin,
                                   DynamicsData<Scalar, N, NB>& dyn, const Eigen::MatrixBase<D0dd>& u0dot_des,
                                   const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DQd>& q_des,
                                   const Eigen::MatrixBase<DQdd>& qdot_des, const Eigen::MatrixBase<DQddd>& qddot_des,
                                   const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm) noexcept {
    if (error_) {
      base_force_.setConstant(detail::no_command<Scalar>());
      return false;
    }
    reference(kin, q, q_des, qdot_des, qddot_des);
    base_acceleration_ = u0dot_des;
    inverse_dynamics(model, kin, dyn, u0dot_des, command_, wF0, wFm, base_force_, torques_);
    return base_force_.allFinite() && torques_.allFinite();  // false for non-finite input
  }

  const VectorN<Scalar, N>& torques() const noexcept { return torques_; }
  /// tau0 of the last base_reaction() call ([torque, base frame; force, inertial]).
  const Vector6<Scalar>& base_force() const noexcept { return base_force_; }
  /// u0dot of the last call (floating: the base's resulting acceleration).
  const Vector6<Scalar>& base_acceleration() const noexcept { return base_acceleration_; }
  /// qddot_cmd of the last call.
  const VectorN<Scalar, N>& command() const noexcept { return command_; }

 private:
  template <class DQ, class DQd, class DQdd, class DQddd>
  void reference(const KinematicsData<Scalar, N, NB>& kin, const Eigen::MatrixBase<DQ>& q,
                 const Eigen::MatrixBase<DQd>& q_des, const Eigen::MatrixBase<DQdd>& qdot_des,
                 const Eigen::MatrixBase<DQddd>& qddot_des) noexcept {
    command_ = qddot_des;
    command_ += options_.damping.cwiseProduct(qdot_des - kin.joint_rates);
    command_ += options_.stiffness.cwiseProduct(q_des - q);
  }

  Options options_;
  const char* error_ = nullptr;
  VectorN<Scalar, N> command_, torques_;
  Vector6<Scalar> base_force_ = Vector6<Scalar>::Zero(), base_acceleration_ = Vector6<Scalar>::Zero();
};

}  // namespace spart
