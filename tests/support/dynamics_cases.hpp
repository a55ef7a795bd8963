// Test support: the models and states the dynamics' independent-route tests run on (every
// topology of random_models.hpp, two trials each, and SPART's four reference models), and H by
// the composite-body recursion.
#pragma once

#include "motion.hpp"
#include "random_models.hpp"
#include "reference.hpp"

#include <string>
#include <vector>

namespace spart::test {

struct DynamicsCase {
  std::string label;
  ModelXd model;
  State state;
};

/// Random trees (every topology, two trials, a prismatic joint every third) and SPART's models,
/// each with a random state and loads.
inline const std::vector<DynamicsCase>& dynamics_cases() {
  static const std::vector<DynamicsCase> all = [] {
    std::vector<DynamicsCase> v;
    std::mt19937 rng(31);
    for (const auto& t : topologies())
      for (int trial = 0; trial < 2; ++trial) {
        ModelXd m = random_tree(t.parents, rng, JointMix::mixed, t.fixed, t.frames);
        State s = random_state(rng, m.num_coordinates(), m.num_links());
        v.push_back({std::string(t.name) + " trial " + std::to_string(trial), std::move(m), std::move(s)});
      }
    for (const auto& name : reference_names()) {
      ModelXd m = load_reference(name).robot.model;
      State s = random_state(rng, m.num_coordinates(), m.num_links());
      v.push_back({name, std::move(m), std::move(s)});
    }
    return v;
  }();
  return all;
}

/// H by generalized_inertia (the composite-body recursion).
inline Eigen::MatrixXd recursive_H(const ModelXd& model, const Data& kin) {
  DynamicsData<double, Dynamic, Dynamic> dyn(model);
  Eigen::MatrixXd H;
  generalized_inertia(model, kin, dyn, H);
  return H;
}

}  // namespace spart::test
