// spart/dynamics/dynamics_data.hpp - the workspace of the dynamics algorithms: per-body
// composite and articulated quantities, and the dense H and its factor for the Cholesky
// route. Built once (allocates only for a Dynamic model); the algorithms never resize it.
#pragma once

#include "spart/config.hpp"
#include "spart/dynamics/rigid_inertia.hpp"
#include "spart/model/model.hpp"

#include <Eigen/Cholesky>

namespace spart {

/// (6 + N) x (6 + N) matrix type of H and C for a model with N coordinates.
template <class Scalar, int N>
using JointSpaceMatrix = Eigen::Matrix<Scalar, add_size(N, 6), add_size(N, 6)>;
/// (6 + N) vector type of [u0; um] and [tau0; taum].
template <class Scalar, int N>
using JointSpaceVector = Eigen::Matrix<Scalar, add_size(N, 6), 1>;

template <class Scalar, int N, int NB = N>
struct DynamicsData {
  static constexpr int NBodies = add_size(NB, 1);
  /// Composite inertia of the subtree of each body, about that body's CoM [M0_tilde, Mm_tilde].
  Array<RigidInertia<Scalar>, NBodies> composite{};
  /// Twist-propagation vector p_i of each body's joint [pm] (zero for fixed joints and the base).
  Array<Vector6<Scalar>, NBodies> motion{};
  /// Its time derivative, Omega_i p_i (the axis turns with the link).
  Array<Vector6<Scalar>, NBodies> motion_rate{};
  /// C: p_i carried rigidly to the base CoM r0, [omega; v + omega x (r0 - r_i)], and the rate
  /// of that carried column, [Omega_i p_i angular; its linear rate at r0].
  Array<Vector6<Scalar>, NBodies> motion_at_base{};
  Array<Vector6<Scalar>, NBodies> motion_rate_at_base{};
  /// H: the same carried p, one row per coordinate (row c: the joint of coordinate c), so that
  /// the entries of a run of joints are one matrix-vector product (generalized_inertia).
  Eigen::Matrix<Scalar, N, 6> joint_motion_at_base;
  /// Inverse dynamics: wrench the body's joint transmits (about its CoM). Forward dynamics:
  /// articulated bias wrench.
  Array<Vector6<Scalar>, NBodies> wrench{};
  /// Forward dynamics: articulated-body inertia about each CoM (6x6 symmetric).
  Array<Matrix6<Scalar>, NBodies> articulated{};
  /// Forward dynamics: articulated inertia times p_i, and the pivot p_i^T (that).
  Array<Vector6<Scalar>, NBodies> articulated_motion{};
  Array<Scalar, NBodies> pivot{};
  /// Forward dynamics: tau_i - p_i^T eta_i, the joint force left after the subtree's bias.
  Array<Scalar, NBodies> articulated_force{};
  /// Forward dynamics: velocity-product part of each twist rate (B_dot t_parent + Omega p qdot).
  Array<Vector6<Scalar>, NBodies> bias_acceleration{};
  /// Convective inertia: over each subtree (i: its root body), l_i = sum m_j (v_j - v_i) and
  /// Q_i = K_i + tr(G_i) 1 - G_i, with G_i = sum m_j (v_j - v_i)(r_j - r_i)^T, K_i = sum [omega_j x] I_j.
  Array<Vector3<Scalar>, NBodies> relative_momentum{};
  Array<Matrix3<Scalar>, NBodies> convective_moment{};
  /// Scratch of the calls that take ForceFrames: the applied forces turned into inertial
  /// components (tau0's force part, the base's and each link's wrench) when a frame is
  /// ForceFrame::body; not written otherwise (the inverse-dynamics calls leave the base force zero).
  Vector6<Scalar> inertial_base_force = Vector6<Scalar>::Zero(), inertial_base_wrench = Vector6<Scalar>::Zero();
  Matrix6N<Scalar, NB> inertial_link_wrenches;

  /// Fixed sizes: ready to use. Dynamic: empty, construct from the model instead.
  DynamicsData() {
    if constexpr (NB != Dynamic) resize(NBodies, N);
  }
  /// Sized for the model (allocates only when the model is Dynamic).
  explicit DynamicsData(const Model<Scalar, N, NB>& model) { resize(model.num_bodies(), model.num_coordinates()); }

  void resize(int num_bodies, int num_coordinates) {
    joint_motion_at_base.setZero(num_coordinates, 6);
    inertial_link_wrenches.setZero(6, num_bodies - 1);
    detail::resize_if_dynamic<RigidInertia<Scalar>, NBodies>(composite, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(motion, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(motion_rate, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(motion_at_base, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(motion_rate_at_base, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(wrench, num_bodies);
    detail::resize_if_dynamic<Matrix6<Scalar>, NBodies>(articulated, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(articulated_motion, num_bodies);
    detail::resize_if_dynamic<Scalar, NBodies>(pivot, num_bodies);
    detail::resize_if_dynamic<Scalar, NBodies>(articulated_force, num_bodies);
    detail::resize_if_dynamic<Vector6<Scalar>, NBodies>(bias_acceleration, num_bodies);
    detail::resize_if_dynamic<Vector3<Scalar>, NBodies>(relative_momentum, num_bodies);
    detail::resize_if_dynamic<Matrix3<Scalar>, NBodies>(convective_moment, num_bodies);
    for (int i = 0; i < num_bodies; ++i) {
      const auto k = static_cast<std::size_t>(i);
      composite[k] = RigidInertia<Scalar>{};
      motion[k].setZero(); motion_rate[k].setZero(); motion_at_base[k].setZero(); motion_rate_at_base[k].setZero(); wrench[k].setZero(); articulated[k].setZero();
      articulated_motion[k].setZero(); pivot[k] = Scalar(0); articulated_force[k] = Scalar(0); bias_acceleration[k].setZero();
      relative_momentum[k].setZero(); convective_moment[k].setZero();
    }
  }
};

/// Workspace of forward_dynamics_cholesky only: the dense H, its factor and the right-hand
/// side, (6 + n)^2 + 2 (6 + n) scalars that the O(n) algorithms do not need.
template <class Scalar, int N>
struct DenseDynamicsData {
  JointSpaceMatrix<Scalar, N> generalized_inertia;
  Eigen::LLT<JointSpaceMatrix<Scalar, N>> cholesky;
  JointSpaceVector<Scalar, N> rhs;

  /// Fixed sizes: ready to use. Dynamic: empty, construct from the model instead.
  DenseDynamicsData() {
    if constexpr (N != Dynamic) resize(N);
  }
  template <int NB>
  explicit DenseDynamicsData(const Model<Scalar, N, NB>& model) { resize(model.num_coordinates()); }

  void resize(int num_coordinates) {
    // factor an identity once: sizes the factor's storage (allocating only when Dynamic) and
    // leaves every member of the LLT initialized
    generalized_inertia.setIdentity(6 + num_coordinates, 6 + num_coordinates);
    cholesky.compute(generalized_inertia);
    generalized_inertia.setZero();
    rhs.setZero(6 + num_coordinates);
  }
};

namespace detail {
/// Debug-build checks of the sizes a dynamics call relies on (eigen_assert: compiled out with
/// NDEBUG, like Eigen's own). wFm needs one column per link, fixed-joint links included.
template <class Scalar, int N, int NB, class DF0, class DFm>
void check_wrench_sizes(const Model<Scalar, N, NB>& model, const DynamicsData<Scalar, N, NB>& dyn,
                        const Eigen::MatrixBase<DF0>& wF0, const Eigen::MatrixBase<DFm>& wFm) noexcept {
  static_assert(DFm::ColsAtCompileTime == Dynamic || NB == Dynamic || DFm::ColsAtCompileTime == NB,
                "wFm needs one column per link (NB), fixed-joint links included");
  static_assert(DFm::RowsAtCompileTime == Dynamic || DFm::RowsAtCompileTime == 6, "wFm is 6 x NB");
  static_assert(DF0::SizeAtCompileTime == Dynamic || DF0::SizeAtCompileTime == 6, "wF0 is a 6-vector");
  eigen_assert(wFm.rows() == 6 && wFm.cols() == model.num_links() && wF0.size() == 6);
  eigen_assert(static_cast<int>(dyn.composite.size()) == model.num_bodies());
  (void)model; (void)dyn; (void)wF0; (void)wFm;
}
}  // namespace detail

}  // namespace spart
