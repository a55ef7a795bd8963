// Test support: the evaluation of every SPART quantity (spart/io/evaluate.hpp) under the
// names the tests use.
#pragma once

#include "spart/io/evaluate.hpp"

namespace spart::test {
using State = io::Inputs;
using io::evaluate_dynamics;
using io::evaluate_kinematics;
using io::Outputs;
}  // namespace spart::test
