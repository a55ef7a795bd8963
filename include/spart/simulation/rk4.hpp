// spart/simulation/rk4.hpp - the state of a floating-base system and one fixed-step
// Runge-Kutta (RK4) step of it, with the base attitude kept on SO(3) as a unit quaternion.
#pragma once

#include "spart/config.hpp"

#include <Eigen/Geometry>

#include <type_traits>

namespace spart {

/// Configuration and velocities of a floating-base system. u0 = [omega0 in the base frame;
/// r0dot in the inertial frame] (SPART's convention), so the attitude obeys q' = q (0, omega0) / 2.
template <class Scalar, int N>
struct FloatingBaseState {
  Eigen::Quaternion<Scalar> base_attitude = Eigen::Quaternion<Scalar>::Identity();  ///< base -> inertial (R0)
  Vector3<Scalar> base_position = Vector3<Scalar>::Zero();                          ///< r0
  VectorN<Scalar, N> joint_positions = detail::default_vector<Scalar, N>(Scalar(0));  ///< qm
  Vector6<Scalar> base_velocity = Vector6<Scalar>::Zero();                          ///< u0
  VectorN<Scalar, N> joint_rates = detail::default_vector<Scalar, N>(Scalar(0));      ///< um

  /// Fixed N: the zero state. Dynamic: empty joint vectors (size them, or use State(n)).
  FloatingBaseState() = default;
  /// Zero state sized for n joints (what a Dynamic state needs before use).
  explicit FloatingBaseState(int n)
      : joint_positions(VectorN<Scalar, N>::Zero(n)), joint_rates(VectorN<Scalar, N>::Zero(n)) {}

  Matrix3<Scalar> base_rotation() const noexcept { return base_attitude.toRotationMatrix(); }
};

/// Time derivative of a FloatingBaseState: the velocities that move the configuration and the
/// accelerations that move the velocities. A rate function fills all four; a plant driven by
/// forward dynamics copies the state's velocities, a kinematic plant imposes its own and
/// leaves the accelerations zero.
template <class Scalar, int N>
struct FloatingBaseRate {
  Vector6<Scalar> base_velocity = Vector6<Scalar>::Zero();
  VectorN<Scalar, N> joint_rates = detail::default_vector<Scalar, N>(Scalar(0));
  Vector6<Scalar> base_acceleration = Vector6<Scalar>::Zero();
  VectorN<Scalar, N> joint_accelerations = detail::default_vector<Scalar, N>(Scalar(0));

  FloatingBaseRate() = default;
  explicit FloatingBaseRate(int n)
      : joint_rates(VectorN<Scalar, N>::Zero(n)), joint_accelerations(VectorN<Scalar, N>::Zero(n)) {}
};

/// One classical RK4 step x(t) -> x(t + h) of x' = f(x, t), with f given by
/// rate(const FloatingBaseState&, Scalar t, FloatingBaseRate&). Each stage moves the attitude
/// quaternion along q' = q (0, omega0) / 2 and renormalizes it, so R0 stays a rotation to
/// round-off (the projection keeps RK4's fourth order). The integrator owns its stage storage:
/// build it once (sized from n for Dynamic), then step() allocates nothing and calls rate
/// four times. rate may be any callable (a lambda costs no indirection) and must not throw:
/// step() is noexcept. The state must be sized for the integrator's n (checked in debug
/// builds); its attitude is normalized on entry.
template <class Scalar, int N>
class RungeKutta4 {
 public:
  using State = FloatingBaseState<Scalar, N>;
  using Rate = FloatingBaseRate<Scalar, N>;

  /// Fixed N only: a Dynamic integrator needs its size.
  template <int M = N, std::enable_if_t<M != Dynamic, int> = 0>
  RungeKutta4() {}
  explicit RungeKutta4(int n) : stage_(n), k_(n), sum_(n) {}

  /// The classical RK4 tableau: stage k (0..3) is evaluated at t + stage_time(k) h, at x moved
  /// by stage_time(k) h along the previous stage's rate; the step moves x by
  /// h / 6 * sum(stage_weight(k) k_k).
  static constexpr int stages = 4;
  static Scalar stage_time(int k) noexcept { return k == 0 ? Scalar(0) : k == 3 ? Scalar(1) : Scalar(1) / Scalar(2); }
  static Scalar stage_weight(int k) noexcept { return k == 0 || k == 3 ? Scalar(1) : Scalar(2); }
  static Scalar weight_sum() noexcept { return Scalar(6); }

  template <class RateFunction>
  void step(State& x, Scalar t, Scalar h, RateFunction&& rate) noexcept {
    eigen_assert(x.joint_positions.size() == k_.joint_rates.size() && x.joint_rates.size() == k_.joint_rates.size());
    x.base_attitude.normalize();
    rate(x, t, k_);
    dq_ = attitude_rate(x.base_attitude, k_.base_velocity);
    scale(sum_, k_, stage_weight(0));
    dq_sum_ = dq_;
    for (int k = 1; k < stages; ++k) {
      const Scalar c = stage_time(k) * h;
      advance(x, k_, dq_, c, stage_);
      stage(stage_, t + c, stage_weight(k), rate);
    }
    advance(x, sum_, dq_sum_, h / weight_sum(), x);
  }

  /// q' = q (0, omega0) / 2 as quaternion coefficients [x, y, z, w], omega0 (the first three
  /// entries of the base velocity) in the base frame.
  static Eigen::Matrix<Scalar, 4, 1> attitude_rate(const Eigen::Quaternion<Scalar>& q, const Vector6<Scalar>& base_velocity) noexcept {
    const Eigen::Quaternion<Scalar> w(Scalar(0), base_velocity(0), base_velocity(1), base_velocity(2));
    return (q * w).coeffs() / Scalar(2);
  }

 private:
  using Coefficients = Eigen::Matrix<Scalar, 4, 1>;

  /// k = f(s, t); sum += weight k (the attitude's rate at the stage's own attitude).
  template <class RateFunction>
  void stage(const State& s, Scalar t, Scalar weight, RateFunction& rate) noexcept {
    rate(s, t, k_);
    dq_ = attitude_rate(s.base_attitude, k_.base_velocity);
    sum_.base_velocity += weight * k_.base_velocity;
    sum_.joint_rates += weight * k_.joint_rates;
    sum_.base_acceleration += weight * k_.base_acceleration;
    sum_.joint_accelerations += weight * k_.joint_accelerations;
    dq_sum_ += weight * dq_;
  }
  static void scale(Rate& sum, const Rate& k, Scalar c) noexcept {
    sum.base_velocity = c * k.base_velocity;
    sum.joint_rates = c * k.joint_rates;
    sum.base_acceleration = c * k.base_acceleration;
    sum.joint_accelerations = c * k.joint_accelerations;
  }
  /// y = x + h (r, dq), attitude renormalized; y may be x.
  static void advance(const State& x, const Rate& r, const Coefficients& dq, Scalar h, State& y) noexcept {
    y.base_attitude.coeffs() = x.base_attitude.coeffs() + h * dq;
    y.base_attitude.normalize();
    y.base_position = x.base_position + h * r.base_velocity.template tail<3>();
    y.joint_positions = x.joint_positions + h * r.joint_rates;
    y.base_velocity = x.base_velocity + h * r.base_acceleration;
    y.joint_rates = x.joint_rates + h * r.joint_accelerations;
  }

  State stage_;
  Rate k_, sum_;
  Coefficients dq_ = Coefficients::Zero(), dq_sum_ = Coefficients::Zero();
};

}  // namespace spart
