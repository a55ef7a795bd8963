// The chain sweep of `spart bench`, split over translation units so that they compile in parallel.
#pragma once

#include "cases.hpp"
#include "pinocchio_side.hpp"
#include "spart/bench/chain.hpp"

#include <string>

namespace spart::bench {

/// The end-effector point of a chain: the far end of its last link.
inline Eigen::Vector3d chain_tip() { return Eigen::Vector3d(0.5 * ChainSpec{}.link_length, 0.0, 0.0); }

/// The chain with n joints at fixed sizes (double, and float when compiled in and `with_float`),
/// Pinocchio's beside it when built with it. One translation unit per size (CMakeLists.txt).
template <int n, bool Float>
void add_chain(std::vector<Case>& cases, bool with_float, std::vector<std::string>& errors) {
  CaseInfo info;
  info.model = "chain" + std::to_string(n);
  info.n = n;
  const State state = make_state(n, chain_tip());
  add_cases(cases, info, chain_model<double, n>(), state);
  if constexpr (Float)
    if (with_float) add_cases(cases, info, chain_model<float, n>(), state);
  add_pinocchio_cases(cases, info, chain_model<double, Dynamic>(n), state, errors);
}

}  // namespace spart::bench
