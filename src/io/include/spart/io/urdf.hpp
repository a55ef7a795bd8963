// spart/io/urdf.hpp - models from URDF (urdfdom), numbered as SPART's urdf2robot (host side).
//
// The root link is the base spacecraft. Bodies are numbered depth-first in pre-order from
// the base, the children of a link in the document order of their joints; joint
// coordinates follow the same order. What is supported and every error: docs/urdf.md.
#pragma once

#include "spart/io/robot_json.hpp"  // NamedModel, Loaded

#include <cstddef>
#include <string>

namespace spart::io {

/// How a URDF is read.
struct UrdfOptions {
  /// Guards applied before any XML parser sees the input (urdfdom's parser recurses once
  /// per nesting level and holds the whole document in memory).
  std::size_t max_bytes = std::size_t(64) << 20;  ///< larger input is refused (64 MiB)
  int max_depth = 64;                              ///< element nesting (a URDF needs about 6)
  /// XML elements (a 100,000-link chain has about 900,000); bounds the parser's memory.
  long max_elements = 2000000;
  /// Mass properties (docs/urdf.md, "Mass properties"): by default a model loads with what
  /// real robot files contain: point masses (sensor, flange and gripper links), inertias that
  /// are only positive semi-definite (SPART's planar bodies with only I_zz) or violate the
  /// triangle inequality slightly (CAD exports), inertia on a massless link (kept, as SPART
  /// keeps it); each such link gets one warning. `strict_mass_properties` refuses them. Either
  /// way a negative or non-finite mass, a non-finite, non-symmetric or indefinite inertia and a
  /// moving joint that moves no inertia are errors.
  bool strict_mass_properties = false;
};

/// Read a URDF document held in memory. Every problem gives a message naming the element
/// (link or joint); warnings say what was accepted but is worth a look.
Loaded<NamedModel> model_from_urdf_string(const std::string& xml, const UrdfOptions& options = {});
/// Same from a file; only a regular file is read (not a directory, pipe or device).
Loaded<NamedModel> model_from_urdf_file(const std::string& path, const UrdfOptions& options = {});

}  // namespace spart::io
