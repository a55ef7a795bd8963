// One generated model in `spart bench`: its header comes from the generator of `spart codegen`
// at build time (src/bench/CMakeLists.txt writes one translation unit per model).
#pragma once

#include "cases.hpp"
#include "pinocchio_side.hpp"
#include "spart/model/convert.hpp"

namespace spart::bench {

/// The model of the generated namespace `ns` (e.g. bench_kuka_iiwa), double and float.
#define SPART_BENCH_ADD_MODEL(ns, stem, cases, with_float, errors)                            \
  do {                                                                                        \
    CaseInfo info;                                                                            \
    info.model = stem;                                                                        \
    info.n = ns::num_coordinates;                                                             \
    const State state = make_state(info.n, Eigen::Vector3d::Zero());                          \
    const auto model = ns::make_model<double>();                                              \
    add_cases(cases, info, model, state);                                                     \
    if (with_float) add_cases(cases, info, ns::make_model<float>(), state);                   \
    add_pinocchio_cases(cases, info, resize_model<Dynamic, Dynamic>(model).value, state, errors); \
  } while (false)

}  // namespace spart::bench
