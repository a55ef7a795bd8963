// spart/io/robot_json.hpp - models from SPART robot structs stored as JSON (host side).
//
// Layout: the `robot` object of SPART (links, joints, base_link, con; matrices as lists of
// rows), as in the reference files: either that object itself or a file whose top level
// has a "robot" member (and optionally "meta" with link_names / joint_names / base_link_name).
#pragma once

#include "spart/error.hpp"
#include "spart/model/model.hpp"

#include <string>
#include <vector>

namespace spart::io {

/// A runtime-sized model with the names of its bodies and joints (index = body index;
/// body 0 is the base, joint_names[0] is empty).
struct NamedModel {
  ModelXd model;
  std::string name;
  std::vector<std::string> body_names;
  std::vector<std::string> joint_names;
};

/// A value or a message naming what is wrong. Host code reports, never aborts.
template <class T>
struct Loaded {
  T value{};
  std::string error;  ///< empty when ok
  std::vector<std::string> warnings;  ///< accepted, but worth a look (each names the element)
  bool ok() const { return error.empty(); }
};

/// How a SPART robot struct is read.
struct RobotJsonOptions {
  /// Refuse what the default loads with a warning: point masses, inertias that are only
  /// positive semi-definite or violate the triangle inequality, inertia on a massless link
  /// (docs/urdf.md, "Mass properties"; command line: --strict-inertia).
  bool strict_mass_properties = false;
};

/// Parse a SPART robot struct from JSON text. Every problem (malformed JSON, missing or
/// mistyped field, wrong shape, NaN, bad numbering, physics) gives a message naming the element.
/// Mass properties as for URDF (check_model): SPART's own models include planar bodies that
/// keep only I_zz and massless bodies with inertia; they load, each such body in `warnings`.
Loaded<NamedModel> robot_from_json_text(const std::string& text, const RobotJsonOptions& options = {});
/// Same from a file.
Loaded<NamedModel> robot_from_json_file(const std::string& path, const RobotJsonOptions& options = {});

/// "link 'Link_EE' (body 5): inertia: ..." for a validation error, using the model's names.
std::string format_error(const Error& error, const NamedModel& named);

/// Largest magnitude of a loaded model's lengths, masses and inertias. Beyond it the
/// algorithms' products (m r^2 summed over the bodies) could overflow a double to infinity;
/// 1e15 leaves room for the huge masses sometimes used to pin a base.
inline constexpr double max_model_magnitude = 1e15;
/// "" or a message naming the first body and field with a number beyond max_model_magnitude.
std::string check_magnitudes(const NamedModel& named);

}  // namespace spart::io
