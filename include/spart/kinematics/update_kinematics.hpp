// spart/kinematics/update_kinematics.hpp - one call for the kinematics every dynamics
// algorithm needs: poses, inertias in the inertial frame and twists.
#pragma once

#include "spart/kinematics/forward_kinematics.hpp"
#include "spart/kinematics/velocities.hpp"

namespace spart {

/// forward_kinematics, link_inertias and velocities for the state (R0, r0, qm, u0, um).
template <class Scalar, int N, int NB, class DR, class Dr, class DQ, class D0, class DM>
void update_kinematics(const Model<Scalar, N, NB>& model, KinematicsData<Scalar, N, NB>& data,
                       const Eigen::MatrixBase<DR>& R0, const Eigen::MatrixBase<Dr>& r0,
                       const Eigen::MatrixBase<DQ>& qm, const Eigen::MatrixBase<D0>& u0,
                       const Eigen::MatrixBase<DM>& um) noexcept {
  forward_kinematics(model, data, R0, r0, qm);
  link_inertias(model, data);
  velocities(model, data, u0, um);
}

}  // namespace spart
