// spart/io/load.hpp - a model file by its extension, and a loaded model at fixed sizes.
#pragma once

#include "spart/io/robot_json.hpp"
#include "spart/io/urdf.hpp"
#include "spart/model/convert.hpp"

#include <string>

namespace spart::io {

/// `.urdf` (URDF, docs/urdf.md) or `.json` (a SPART robot struct); of the options, the
/// mass-property policy (strict_mass_properties) applies to both, the rest to URDF.
Loaded<NamedModel> load_model_file(const std::string& path, const UrdfOptions& options = {});

/// A loaded model as `Model<Scalar, N, NB>` (N moving joints, NB links with fixed ones), for
/// controllers built at fixed sizes; a message saying both counts when they differ.
template <class Scalar, int N, int NB = N>
Loaded<Model<Scalar, N, NB>> as_fixed_size(const NamedModel& named) {
  Loaded<Model<Scalar, N, NB>> out;
  const auto resized = resize_model<N, NB>(named.model);
  if (!resized.ok()) {
    out.error = "model '" + named.name + "' has " + std::to_string(named.model.num_coordinates()) + " moving joints and " +
                std::to_string(named.model.num_links()) + " links; the model type has " + std::to_string(N) +
                " and " + std::to_string(NB);
    return out;
  }
  out.value = resized.value.template cast<Scalar>();
  return out;
}

}  // namespace spart::io
