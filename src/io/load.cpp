// Model files by extension.
#include "spart/io/load.hpp"

namespace spart::io {

Loaded<NamedModel> load_model_file(const std::string& path, const UrdfOptions& options) {
  auto ends_with = [&](const char* tail) {
    const std::string t = tail;
    return path.size() >= t.size() && path.compare(path.size() - t.size(), t.size(), t) == 0;
  };
  if (ends_with(".urdf") || ends_with(".URDF")) return model_from_urdf_file(path, options);
  if (ends_with(".json") || ends_with(".JSON")) return robot_from_json_file(path, RobotJsonOptions{options.strict_mass_properties});
  Loaded<NamedModel> out;
  out.error = path + ": unknown model format (give a .urdf file or a SPART robot struct .json)";
  return out;
}

}  // namespace spart::io
