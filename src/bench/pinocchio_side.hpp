// The Pinocchio side of `spart bench` (pinocchio.cpp when spart is configured with
// -DSPART_BENCH_PINOCCHIO=ON, else pinocchio_none.cpp).
#pragma once

#include "spart/bench/bench.hpp"
#include "spart/model/model.hpp"

#include <string>
#include <vector>

namespace spart::bench {

/// Pinocchio's algorithm that `algo` is compared with ("" when none).
const char* pinocchio_counterpart(const std::string& algo);

/// Builds the Pinocchio model of `model` (free-flyer root at the base CoM, each body's frame at
/// its moved joint frame), checks that the two libraries agree at `state` (a message per
/// disagreement in `errors`) and adds Pinocchio's cases for `info`'s model. Nothing without
/// Pinocchio.
void add_pinocchio_cases(std::vector<Case>& cases, const CaseInfo& info, const ModelXd& model, const State& state,
                         std::vector<std::string>& errors);

}  // namespace spart::bench
