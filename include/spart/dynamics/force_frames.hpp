// spart/dynamics/force_frames.hpp - the frame that applied forces are given in: fixed in the
// inertial frame, or fixed in the body they act on (turning with it, as a thruster's force or a
// link actuator's wrench does), and their conversion to the inertial components that the
// dynamics' recursions use.
#pragma once

#include "spart/dynamics/dynamics_data.hpp"
#include "spart/kinematics/kinematics_data.hpp"
#include "spart/spatial.hpp"

namespace spart {

/// Where the components of an applied force are fixed.
enum class ForceFrame : unsigned char {
  inertial,  ///< in the inertial frame: the force keeps its direction as the body turns
  body,      ///< in the frame of the body it acts on, its CoM frame (kin.R[0] = R0 for the base, kin.R[i] for link i): it turns with the body
};

/// The frames of the forces applied to the system. The default, everything inertial except
/// tau0's torque, is what the calls without a ForceFrames argument take.
struct ForceFrames {
  /// The force part of the base's generalized force tau0 = [torque; force] (GeneralizedForces::base,
  /// the thrusters; not base_wrench, which follows `wrenches`). Its torque part is in the base
  /// frame either way (it pairs with the base-frame angular velocity).
  ForceFrame base_force = ForceFrame::inertial;
  /// The external wrenches wF0 (base) and wFm (links), torque and force alike, each at its
  /// body's centre of mass.
  ForceFrame wrenches = ForceFrame::inertial;

  bool all_inertial() const noexcept { return base_force == ForceFrame::inertial && wrenches == ForceFrame::inertial; }
};

namespace detail {
/// The applied forces in the components the recursions take (tau0's force and the wrenches
/// inertial), into dyn.inertial_base_force, dyn.inertial_base_wrench and
/// dyn.inertial_link_wrenches. Needs the body rotations in kin (forward_kinematics).
template <class Scalar, int N, int NB, class DT0, class DF0, class DFm>
void inertial_forces(const Model<Scalar, N, NB>& model, const KinematicsData<Scalar, N, NB>& kin,
                     DynamicsData<Scalar, N, NB>& dyn, ForceFrames frames, const Eigen::MatrixBase<DT0>& tau0,
                     const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm) noexcept {
  check_wrench_sizes(model, dyn, wF0, wFm);
  eigen_assert(dyn.inertial_link_wrenches.cols() == model.num_links());
  dyn.inertial_base_force = tau0;
  if (frames.base_force == ForceFrame::body)
    multiply_to(kin.R[0], tau0.template tail<3>(), dyn.inertial_base_force.template tail<3>());
  if (frames.wrenches == ForceFrame::inertial) {
    dyn.inertial_base_wrench = wF0;
    dyn.inertial_link_wrenches = wFm;
    return;
  }
  multiply_to(kin.R[0], wF0.template head<3>(), dyn.inertial_base_wrench.template head<3>());
  multiply_to(kin.R[0], wF0.template tail<3>(), dyn.inertial_base_wrench.template tail<3>());
  for (int i = 1; i < model.num_bodies(); ++i) {
    const Matrix3<Scalar>& R = kin.R[static_cast<std::size_t>(i)];
    multiply_to(R, wFm.col(i - 1).template head<3>(), dyn.inertial_link_wrenches.col(i - 1).template head<3>());
    multiply_to(R, wFm.col(i - 1).template tail<3>(), dyn.inertial_link_wrenches.col(i - 1).template tail<3>());
  }
}
}  // namespace detail

}  // namespace spart
