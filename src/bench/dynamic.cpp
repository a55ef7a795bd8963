// The runtime-sized path of `spart bench`: the 7-joint chain and model files (--model).
#include "cases.hpp"
#include "chains.hpp"
#include "pinocchio_side.hpp"
#include "spart/io/load.hpp"

#include <filesystem>

namespace spart::bench {

void add_dynamic_chain(std::vector<Case>& cases, bool with_float) {
  CaseInfo info;
  info.model = "chain7";
  info.n = 7;
  const State state = make_state(7, chain_tip());
  add_cases(cases, info, chain_model<double, Dynamic>(7), state);
  if (with_float) add_cases(cases, info, chain_model<float, Dynamic>(7), state);
}

bool add_file_cases(std::vector<Case>& cases, const std::string& path, bool strict_inertia, bool with_float,
                    std::vector<std::string>& errors) {
  io::UrdfOptions urdf;
  urdf.strict_mass_properties = strict_inertia;
  auto loaded = io::load_model_file(path, urdf);
  if (!loaded.ok()) {
    errors.push_back(loaded.error);
    return false;
  }
  const ModelXd& model = loaded.value.model;
  if (model.num_coordinates() == 0) {
    errors.push_back(path + ": the model has no moving joint, nothing to time");
    return false;
  }
  CaseInfo info;
  info.model = std::filesystem::path(path).stem().string();
  info.n = model.num_coordinates();
  const State state = make_state(info.n, Eigen::Vector3d::Zero());
  add_cases(cases, info, model, state);
  if (with_float) add_cases(cases, info, model.cast<float>(), state);
  add_pinocchio_cases(cases, info, model, state, errors);
  return true;
}

}  // namespace spart::bench
