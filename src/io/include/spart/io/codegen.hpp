// spart/io/codegen.hpp - C++ headers that build a loaded model at fixed sizes (host side).
#pragma once

#include "spart/io/robot_json.hpp"  // NamedModel

#include <string>

namespace spart::io {

/// Why name cannot name the generated namespace (a keyword, a namespace the header uses, not an
/// identifier, reserved), or "" when it can.
std::string why_not_cpp_identifier(const std::string& name);

/// A self-contained header defining, in `namespace <name>`:
///   num_coordinates, num_links; `template <class Scalar = double> using Model` (the
///   fixed-size spart::Model); `make_model<Scalar>()` (no parsing, no allocation);
///   body_names, joint_names (index = body) and coordinate_names (qm order).
/// Numbers are written with 17 significant digits: a double model is bit-identical to
/// `named.model`. `source` is recorded in the header's first comment. An error when `name` is
/// not an identifier, the model has no moving joint (the fixed-size algorithms need N >= 1:
/// use the runtime-sized model), its names do not match its bodies, or it is not valid.
Loaded<std::string> generate_model_header(const NamedModel& named, const std::string& name, const std::string& source);

}  // namespace spart::io
