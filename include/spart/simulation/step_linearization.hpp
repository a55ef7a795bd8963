// spart/simulation/step_linearization.hpp - the discrete-time linearization of one plant step
// (RK4, as FloatingBasePlant::step, or semi-implicit Euler): A = dx+/dx and B = dx+/dtau, by
// the chain rule through the stages with the forward-dynamics derivatives at each stage.
#pragma once

#include "spart/dynamics/forward_dynamics_derivatives.hpp"
#include "spart/simulation/floating_base_plant.hpp"
#include "spart/so3.hpp"

namespace spart {

/// Size of the state's tangent [dtheta; dr0; dqm; du0; dum]: 12 + 2 n.
constexpr int state_tangent_size(int n) { return n == Dynamic ? Dynamic : 12 + 2 * n; }
/// Columns of a step's Jacobian, [state tangent; tau]: 18 + 3 n.
constexpr int step_jacobian_columns(int n) { return n == Dynamic ? Dynamic : 18 + 3 * n; }

enum class StepIntegrator : unsigned char {
  rk4,                  ///< FloatingBasePlant::step: classical RK4, the attitude quaternion renormalized per stage
  semi_implicit_euler,  ///< FloatingBasePlant::step_semi_implicit_euler: u first, then the configuration with the new u
};

/// Workspace of linearize_step: the kinematics and dynamics of the stages, the derivatives
/// workspace, and the Jacobians of each stage's state and rate with respect to [x tangent; tau]
/// (columns), the state kept as [quaternion (4); r0; qm; u0; um] (rows). Built once
/// (allocates only for a Dynamic model).
template <class Scalar, int N, int NB = N>
struct StepLinearizationData {
  static constexpr int NX = state_tangent_size(N), NU = add_size(N, 6), NC = step_jacobian_columns(N);
  using Columns4 = Eigen::Matrix<Scalar, 4, NC>;
  using Columns3 = Eigen::Matrix<Scalar, 3, NC>;
  using ColumnsN = Eigen::Matrix<Scalar, N, NC>;
  using ColumnsU = Eigen::Matrix<Scalar, NU, NC>;
  KinematicsData<Scalar, N, NB> kin;
  DynamicsData<Scalar, N, NB> dyn;
  DerivativesData<Scalar, N, NB> derivatives;
  RungeKutta4<Scalar, N> rk4;
  FloatingBaseRate<Scalar, N> rate;
  JointSpaceMatrix<Scalar, N> dudot_dq, dudot_du, dudot_dtau;
  /// The start state's, the current stage's, and the RK4 sums' Jacobians.
  Columns4 quaternion_x, quaternion_s, attitude_rate_k, attitude_rate_sum, quaternion_sum;
  Columns3 position_x, position_s;
  ColumnsN joints_x, joints_s;
  ColumnsU velocity_x, velocity_s, acceleration_k, velocity_sum, acceleration_sum;
  /// The stage's configuration tangent [dtheta; dr0; dqm] against the columns.
  Eigen::Matrix<Scalar, NU, NC> configuration_s;

  /// Fixed sizes: ready to use. Dynamic: empty, construct from the model instead.
  StepLinearizationData() {
    if constexpr (N != Dynamic) resize(N);
  }
  /// Sized for the model (allocates only when the model is Dynamic).
  explicit StepLinearizationData(const Model<Scalar, N, NB>& model)
      : kin(model), dyn(model), derivatives(model), rk4(make_rk4(model.num_coordinates())),
        rate(model.num_coordinates()) {
    resize(model.num_coordinates());
  }

  void resize(int n) {
    const int nu = 6 + n, nc = 18 + 3 * n;
    dudot_dq.setZero(nu, nu); dudot_du.setZero(nu, nu); dudot_dtau.setZero(nu, nu);
    for (Columns4* m : {&quaternion_x, &quaternion_s, &attitude_rate_k, &attitude_rate_sum, &quaternion_sum}) m->setZero(4, nc);
    position_x.setZero(3, nc); position_s.setZero(3, nc);
    joints_x.setZero(n, nc); joints_s.setZero(n, nc);
    for (ColumnsU* m : {&velocity_x, &velocity_s, &acceleration_k, &velocity_sum, &acceleration_sum}) m->setZero(nu, nc);
    configuration_s.setZero(nu, nc);
  }

 private:
  static RungeKutta4<Scalar, N> make_rk4(int n) {
    if constexpr (N == Dynamic) return RungeKutta4<Scalar, N>(n);
    else { (void)n; return RungeKutta4<Scalar, N>(); }
  }
};

namespace detail {
/// The stage's configuration tangent from its quaternion's Jacobian: dtheta = 2 vec(q* dq).
template <class Scalar, int N, int NB>
void stage_tangent(const Eigen::Quaternion<Scalar>& q, StepLinearizationData<Scalar, N, NB>& w, int n) noexcept {
  const Eigen::Matrix<Scalar, 4, 4> L = quaternion_left_matrix(q.conjugate());
  w.configuration_s.template topRows<3>().noalias() = Scalar(2) * L.template topRows<3>().lazyProduct(w.quaternion_s);
  w.configuration_s.template middleRows<3>(3) = w.position_s;
  w.configuration_s.bottomRows(n) = w.joints_s;
}

/// Which of a stage's Jacobian columns can be nonzero: at RK4's first stage (and semi-implicit
/// Euler's one) the stage's state is x, whose Jacobian is the identity in x's own columns; at
/// the second, the configuration does not depend on tau yet (it moved by x's velocities only).
enum class StageColumns { of_x, configuration_without_tau, all };

/// The rate at the stage (forward dynamics and its derivatives) into w.rate, and its Jacobians:
/// acceleration_k (of udot) and attitude_rate_k (of q' = q (w, 0) / 2).
template <class Scalar, int N, int NB>
bool stage_rate(const Model<Scalar, N, NB>& model, const FloatingBaseState<Scalar, N>& s,
                const GeneralizedForces<Scalar, N, NB>& forces, StepLinearizationData<Scalar, N, NB>& w,
                StageColumns columns) noexcept {
  const int n = model.num_coordinates(), nu = 6 + n, nx = 12 + 2 * n;
  update_kinematics(model, w.kin, s.base_rotation(), s.base_position, s.joint_positions, s.base_velocity, s.joint_rates);
  const bool ok = forward_dynamics_derivatives(model, w.kin, w.dyn, w.derivatives, forces.frames, forces.base, forces.joints, forces.base_wrench,
                                               forces.link_wrenches, w.dudot_dq, w.dudot_du, w.dudot_dtau);
  w.rate.base_velocity = s.base_velocity;
  w.rate.joint_rates = s.joint_rates;
  w.rate.base_acceleration = w.derivatives.udot.template head<6>();
  w.rate.joint_accelerations = w.derivatives.udot.tail(n);
  if (columns == StageColumns::of_x) {
    // the configuration's Jacobian is [1 0 0] (its dtheta rows 2 vec(q* q (dtheta, 0) / 2)
    // exactly 1 up to rounding), the velocity's [0 1 0]
    w.acceleration_k.leftCols(nu) = w.dudot_dq;
    w.acceleration_k.middleCols(nu, nu) = w.dudot_du;
    w.acceleration_k.rightCols(nu) = w.dudot_dtau;
  } else {
    stage_tangent(s.base_attitude, w, n);
    // The stage's products, (6 + n)^2 by (6 + n) x (18 + 3 n), over the turn's and the joints'
    // rows only: dudot's columns of dr0 and of the base's linear velocity are zero
    // (forward_dynamics_derivatives); the configuration's tau columns skipped where they are
    // zero. By columns from n = 7 on for fixed sizes; below, the coefficient-based product is
    // as fast or faster (docs/performance.md, "linearize_rk4")
    constexpr auto assign = detail::Product::assign, add = detail::Product::add;
    const int configuration_columns = columns == StageColumns::all ? nx + nu : nx;
    auto acceleration = w.acceleration_k.leftCols(configuration_columns);
    const auto configuration = w.configuration_s.leftCols(configuration_columns);
    detail::dense_product<N, assign, 7>(w.dudot_du.template leftCols<3>(), w.velocity_s.template topRows<3>(), w.acceleration_k);
    detail::dense_product<N, add, 7>(w.dudot_dq.template leftCols<3>(), configuration.template topRows<3>(), acceleration);
    if constexpr (N == Dynamic) {
      detail::dense_product<N, add, 7>(w.dudot_du.rightCols(n), w.velocity_s.bottomRows(n), w.acceleration_k);
      detail::dense_product<N, add, 7>(w.dudot_dq.rightCols(n), configuration.bottomRows(n), acceleration);
    } else {
      detail::dense_product<N, add, 7>(w.dudot_du.template rightCols<N>(), w.velocity_s.template bottomRows<N>(), w.acceleration_k);
      detail::dense_product<N, add, 7>(w.dudot_dq.template rightCols<N>(), configuration.template bottomRows<N>(), acceleration);
    }
    w.acceleration_k.rightCols(nu) += w.dudot_dtau;
  }
  const Eigen::Quaternion<Scalar> omega(Scalar(0), s.base_velocity(0), s.base_velocity(1), s.base_velocity(2));
  w.attitude_rate_k.noalias() = (Scalar(0.5) * quaternion_right_matrix(omega)).lazyProduct(w.quaternion_s);
  w.attitude_rate_k.noalias() +=
      (Scalar(0.5) * quaternion_left_matrix(s.base_attitude).template leftCols<3>()).lazyProduct(w.velocity_s.template topRows<3>());
  return ok;
}

/// The Jacobian of y = x + h (rate) with the quaternion renormalized (RungeKutta4's advance),
/// given the quaternion sum p = x's + h (attitude rate) before normalization.
template <class Scalar, int N, int NB, class DQ, class DV, class DA>
void advance_jacobian(const Eigen::Quaternion<Scalar>& p, Scalar h, const DQ& attitude_rate, const DV& velocity,
                      const DA& acceleration, StepLinearizationData<Scalar, N, NB>& w, int n) noexcept {
  const Scalar norm = p.norm();
  const Eigen::Matrix<Scalar, 4, 1> y = p.coeffs() / norm;
  const Eigen::Matrix<Scalar, 4, 4> projection = (Eigen::Matrix<Scalar, 4, 4>::Identity() - y * y.transpose()) / norm;
  w.quaternion_sum = w.quaternion_x + h * attitude_rate;  // (a product of the sum would build it on the heap)
  w.quaternion_s.noalias() = projection.lazyProduct(w.quaternion_sum);
  w.position_s = w.position_x + h * velocity.template middleRows<3>(3);
  w.joints_s = w.joints_x + h * velocity.bottomRows(n);
  w.velocity_s = w.velocity_x + h * acceleration;
}
}  // namespace detail

/// The discrete-time linearization of one plant step of length h with the forces held over it:
/// x_next, A = dx_next/dx ((12 + 2n) square) and B = dx_next/dtau ((12 + 2n) x (6 + n), tau =
/// [tau0; taum]), the state's tangent [dtheta; dr0; dqm; du0; dum] at both ends (R0 <- R0
/// exp([dtheta x]), dtheta in the base frame; docs/dynamics.md, "Derivatives"). The forces are
/// held in their frames (forces.frames): fixed in the inertial frame, or in their bodies and
/// turning with them through the step; B's base-force columns are those of tau0 as given.
/// RK4 repeats FloatingBasePlant::step operation for operation (x_next is the plant's), each
/// stage's Jacobian from the forward-dynamics derivatives at that stage and the Jacobians of
/// the quaternion's update and renormalization; semi-implicit Euler is
/// FloatingBasePlant::semi_implicit_euler_update on one forward dynamics.
/// Four (RK4) or one (Euler) forward_dynamics_derivatives per call, O(n^3) for the products.
/// Returns false when forward dynamics fails at any stage (outputs then unreliable). Dynamic
/// outputs are resized if needed.
template <class Scalar, int N, int NB, class DA, class DB>
bool linearize_step(const Model<Scalar, N, NB>& model, StepLinearizationData<Scalar, N, NB>& w,
                    const FloatingBaseState<Scalar, N>& x, typename Model<Scalar, N, NB>::Scalar h,
                    const GeneralizedForces<Scalar, N, NB>& forces,
                    StepIntegrator integrator, FloatingBaseState<Scalar, N>& x_next, DA&& A, DB&& B) noexcept {
  const int n = model.num_coordinates(), nx = 12 + 2 * n, nu = 6 + n;
  if constexpr (detail::Plain<DA>::RowsAtCompileTime == Dynamic) A.derived().resize(nx, nx);
  if constexpr (detail::Plain<DB>::RowsAtCompileTime == Dynamic) B.derived().resize(nx, nu);
  eigen_assert(A.rows() == nx && A.cols() == nx && B.rows() == nx && B.cols() == nu);
  x_next = x;
  x_next.base_attitude.normalize();
  const Eigen::Quaternion<Scalar> q0 = x_next.base_attitude;
  // the start state's Jacobian: identity in the tangent, the quaternion as q0 (dtheta, 0) / 2
  w.quaternion_x.setZero();
  w.quaternion_x.template leftCols<3>() = Scalar(0.5) * quaternion_left_matrix(q0).template leftCols<3>();
  w.position_x.setZero();
  w.position_x.template middleCols<3>(3).setIdentity();
  w.joints_x.setZero();
  w.joints_x.middleCols(6, n).setIdentity();
  w.velocity_x.setZero();
  w.velocity_x.middleCols(6 + n, nu).setIdentity();
  bool ok = true;
  if (integrator == StepIntegrator::semi_implicit_euler) {
    w.quaternion_s = w.quaternion_x;
    w.position_s = w.position_x;
    w.joints_s = w.joints_x;
    w.velocity_s = w.velocity_x;
    ok = detail::stage_rate(model, x_next, forces, w, detail::StageColumns::of_x);
    detail::stage_tangent(x_next.base_attitude, w, n);  // the configuration rows of A below
    // u+ = u + h udot; then qm+, r0+ with u+; R0+ = R0 exp([h w+ x])
    FloatingBasePlant<Scalar, N, NB>::semi_implicit_euler_update(x_next, w.rate, h);
    const Vector3<Scalar> phi = h * x_next.base_velocity.template head<3>();
    w.velocity_s = w.velocity_x + h * w.acceleration_k;
    A.bottomRows(nu) = w.velocity_s.leftCols(nx);
    B.bottomRows(nu) = w.velocity_s.rightCols(nu);
    A.middleRows(3, 3 + n) = w.configuration_s.middleRows(3, 3 + n).leftCols(nx);
    A.middleRows(3, 3).noalias() += h * w.velocity_s.template middleRows<3>(3).leftCols(nx);
    A.middleRows(6, n).noalias() += h * w.velocity_s.bottomRows(n).leftCols(nx);
    B.middleRows(3, 3 + n).setZero();
    B.middleRows(3, 3).noalias() += h * w.velocity_s.template middleRows<3>(3).rightCols(nu);
    B.middleRows(6, n).noalias() += h * w.velocity_s.bottomRows(n).rightCols(nu);
    // dtheta+ = exp(-[phi x]) dtheta + J_r(phi) h dw+
    const Matrix3<Scalar> turn_back = rotation_quaternion(phi).toRotationMatrix().transpose();
    const Matrix3<Scalar> Jr = so3_right_jacobian(phi) * h;
    A.template topRows<3>().noalias() = Jr.lazyProduct(w.velocity_s.template topRows<3>().leftCols(nx));
    A.template topLeftCorner<3, 3>() += turn_back;
    B.template topRows<3>().noalias() = Jr.lazyProduct(w.velocity_s.template topRows<3>().rightCols(nu));
    return ok && x_next.base_velocity.allFinite() && x_next.joint_rates.allFinite();
  }
  // RK4, stage by stage as RungeKutta4::step; each stage's Jacobian from the one before
  w.attitude_rate_sum.setZero();
  w.velocity_sum.setZero();
  w.acceleration_sum.setZero();
  using Integrator = RungeKutta4<Scalar, N>;
  int stage = 0;
  Eigen::Matrix<Scalar, 4, 1> previous_attitude_rate = Eigen::Matrix<Scalar, 4, 1>::Zero(), attitude_sum = previous_attitude_rate;
  w.rk4.step(x_next, Scalar(0), h, [&](const FloatingBaseState<Scalar, N>& s, Scalar, FloatingBaseRate<Scalar, N>& r) {
    if (stage == 0) {
      w.quaternion_s = w.quaternion_x;
      w.position_s = w.position_x;
      w.joints_s = w.joints_x;
      w.velocity_s = w.velocity_x;
    } else {
      const Scalar c = Integrator::stage_time(stage) * h;
      Eigen::Quaternion<Scalar> p;
      p.coeffs() = q0.coeffs() + c * previous_attitude_rate;
      // the previous stage's rate Jacobians: velocity part = that stage's state (kept in velocity_sum's last term)
      detail::advance_jacobian(p, c, w.attitude_rate_k, w.velocity_s, w.acceleration_k, w, n);
    }
    const auto columns = stage == 0   ? detail::StageColumns::of_x
                         : stage == 1 ? detail::StageColumns::configuration_without_tau
                                      : detail::StageColumns::all;
    ok = detail::stage_rate(model, s, forces, w, columns) && ok;
    r = w.rate;
    previous_attitude_rate = Integrator::attitude_rate(s.base_attitude, s.base_velocity);
    const Scalar weight = Integrator::stage_weight(stage);
    attitude_sum += weight * previous_attitude_rate;
    w.attitude_rate_sum += weight * w.attitude_rate_k;
    w.velocity_sum += weight * w.velocity_s;
    w.acceleration_sum += weight * w.acceleration_k;
    ++stage;
  });
  const Scalar c = h / Integrator::weight_sum();
  Eigen::Quaternion<Scalar> p;
  p.coeffs() = q0.coeffs() + c * attitude_sum;
  detail::advance_jacobian(p, c, w.attitude_rate_sum, w.velocity_sum, w.acceleration_sum, w, n);
  detail::stage_tangent(x_next.base_attitude, w, n);
  A.topRows(6 + n) = w.configuration_s.leftCols(nx);
  B.topRows(6 + n) = w.configuration_s.rightCols(nu);
  A.bottomRows(nu) = w.velocity_s.leftCols(nx);
  B.bottomRows(nu) = w.velocity_s.rightCols(nu);
  return ok && x_next.base_velocity.allFinite() && x_next.joint_rates.allFinite();
}

}  // namespace spart
