// spart/control/options_check.hpp - what every controller checks of its options when it is built:
// vector sizes against the model, the controlled body, the gains and selections. A controller
// whose options are refused keeps the reason (error(), a message naming the option) and gives no
// command: its calls return false or NaN. The checks run once, at construction, never per call.
#pragma once

#include "spart/model/model.hpp"
#include "spart/model/validate.hpp"

#include <limits>
#include <type_traits>

namespace spart::detail {

/// body names a body of the model (0 is the base).
template <class Scalar, int N, int NB>
bool is_body_of(const Model<Scalar, N, NB>& model, int body) noexcept {
  return body >= 0 && body < model.num_bodies();
}

/// x finite and >= 0 (NaN fails); a scalar (Eigen objects take the overload below).
template <class Scalar, class = std::enable_if_t<!std::is_base_of_v<Eigen::EigenBase<Scalar>, Scalar>>>
bool finite_non_negative(const Scalar& x) noexcept {
  return is_finite(x) && x >= Scalar(0);
}

/// Every entry finite and >= 0.
template <class Derived>
bool finite_non_negative(const Eigen::MatrixBase<Derived>& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!finite_non_negative(v(i))) return false;
  return true;
}

/// Every entry 0 or 1: a selection of rows.
template <class Derived>
bool is_selection(const Eigen::MatrixBase<Derived>& v) noexcept {
  using Scalar = typename Derived::Scalar;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(v(i) == Scalar(0) || v(i) == Scalar(1))) return false;
  return true;
}

/// The NaN a refused controller writes into its command.
template <class Scalar>
Scalar no_command() noexcept {
  return std::numeric_limits<Scalar>::quiet_NaN();
}

}  // namespace spart::detail
