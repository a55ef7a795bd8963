// spart/io/mass_properties.hpp - the loaders' check of a built model (host side): one policy
// on mass properties for URDF and SPART robot structs, in the same words (docs/urdf.md, "Mass
// properties").
#pragma once

#include "spart/io/robot_json.hpp"

#include <string>
#include <vector>

namespace spart::io {

/// What check_model found: `error` names the element; `warnings` lists, once per body, what the
/// default accepts and the strict check would refuse.
struct MassPropertyReport {
  std::string error;
  std::vector<std::string> warnings;
};

/// check_magnitudes, validate() with the mass-property policy (strict_mass_properties sets
/// ValidationOptions::physical_inertia; both are false by default), and that every moving joint
/// moves some inertia (a joint whose carried mass all lies on its axis makes H singular).
MassPropertyReport check_model(const NamedModel& named, bool strict_mass_properties);

}  // namespace spart::io
