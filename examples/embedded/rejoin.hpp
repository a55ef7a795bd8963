// The reference point's way back to its task after the controller restarts from the measured
// state (control_loop.hpp, ArmController::restart): an offset added to the task's point that
// starts at the difference between the measured and the task's position, velocity and
// acceleration, and is zero, with its rate and curvature, at the end of a window.
#pragma once

#include <spart/spart.hpp>

#include <cmath>

namespace spart::embedded {

template <class Scalar>
class Rejoin {
 public:
  /// Starts at time t (s) with the differences measured - task of the position e (m), the
  /// velocity e' and the acceleration e''. The offset is e h0(u) + T e' h1(u) + T^2 e'' h2(u),
  /// u = (t - t0) / T, with the quintic Hermite functions h0 = 1 - 10u^3 + 15u^4 - 6u^5,
  /// h1 = u - 6u^3 + 8u^4 - 3u^5 and h2 = u^2/2 - 3u^3/2 + 3u^4/2 - u^5/2 (value, slope and
  /// curvature 1 at u = 0 in turn, all three zero at u = 1). Their second derivatives are at
  /// most 5.774, 3.94 and 1 in size, so the position and velocity parts need at most
  /// 5.774 |e| / T^2 + 3.94 |e'| / T: the window T is the shortest for which that is at most
  /// `acceleration` (m/s^2), and at least `shortest` (s). The acceleration part goes from e''
  /// to 0.
  void start(Scalar t, const Vector3<Scalar>& e, const Vector3<Scalar>& de, const Vector3<Scalar>& dde,
             Scalar acceleration, Scalar shortest) noexcept {
    position_ = e;
    velocity_ = de;
    acceleration_ = dde;
    const Scalar a = acceleration, rate = Scalar(3.94) * de.norm();
    using std::sqrt;
    const Scalar window = (rate + sqrt(rate * rate + Scalar(4) * a * Scalar(5.774) * e.norm())) / (Scalar(2) * a);
    start_ = t;
    window_ = window > shortest ? window : shortest;
    end_ = t + window_;
  }

  /// Whether time t is in the window.
  bool active(Scalar t) const noexcept { return t >= start_ && t < end_; }
  Scalar end() const noexcept { return end_; }      ///< s; -1 before the first start()
  Scalar window() const noexcept { return window_; }  ///< s

  /// h0 at time t in the window: 1 at its start, 0 at its end.
  Scalar fade(Scalar t) const noexcept {
    const Scalar u = (t - start_) / window_;
    return Scalar(1) - u * u * u * (Scalar(10) - Scalar(15) * u + Scalar(6) * u * u);
  }

  /// Adds the offset and its rate at time t in the window to a point and its velocity.
  void add(Scalar t, Vector3<Scalar>& point, Vector3<Scalar>& velocity) const noexcept {
    const Scalar T = window_, u = (t - start_) / T, u2 = u * u, u3 = u2 * u;
    const Scalar h1 = u - u3 * (Scalar(6) - Scalar(8) * u + Scalar(3) * u2);
    const Scalar h2 = u2 * (Scalar(0.5) - Scalar(1.5) * u + Scalar(1.5) * u2 - Scalar(0.5) * u3);
    const Scalar dh0 = -u2 * (Scalar(30) - Scalar(60) * u + Scalar(30) * u2);  // d/du
    const Scalar dh1 = Scalar(1) - u2 * (Scalar(18) - Scalar(32) * u + Scalar(15) * u2);
    const Scalar dh2 = u * (Scalar(1) - Scalar(4.5) * u + Scalar(6) * u2 - Scalar(2.5) * u3);
    point += fade(t) * position_ + (T * h1) * velocity_ + (T * T * h2) * acceleration_;
    velocity += (dh0 / T) * position_ + dh1 * velocity_ + (T * dh2) * acceleration_;
  }

 private:
  Vector3<Scalar> position_ = Vector3<Scalar>::Zero(), velocity_ = Vector3<Scalar>::Zero();
  Vector3<Scalar> acceleration_ = Vector3<Scalar>::Zero();
  Scalar start_ = Scalar(0), window_ = Scalar(1), end_ = Scalar(-1);
};

}  // namespace spart::embedded
