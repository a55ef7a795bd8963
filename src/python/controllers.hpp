// The controller objects of the Python extension (control.cpp binds them; batch.cpp runs a
// ComputedTorque in its closed-loop rollouts): each C++ controller with the options it was built
// with and the model sizes it refuses others than.
#pragma once

#include "common.hpp"

namespace spart::python {

using MapX = FloatingBaseJacobian<double, Dynamic, Dynamic>;
using RmrcX = ResolvedMotionRate<double, Dynamic, Dynamic>;
using ManeuverX = ReactionManeuver<double, Dynamic, Dynamic>;
using TransposeX = TransposeJacobian<double, Dynamic, Dynamic>;
using TorqueX = ComputedTorque<double, Dynamic, Dynamic>;

struct PyMap {
  explicit PyMap(const PyModel& m) : sizes(m), map(m.model()) {}
  Sizes sizes;
  MapX map;
};
struct PyRmrc {
  PyRmrc(const PyModel& m, const RmrcX::Options& o) : sizes(m), options(o), controller(m.model(), o) {}
  Sizes sizes;
  RmrcX::Options options;
  RmrcX controller;
};
struct PyManeuver {
  PyManeuver(const PyModel& m, const ManeuverX::Options& o) : sizes(m), options(o), controller(m.model(), o) {}
  Sizes sizes;
  ManeuverX::Options options;
  ManeuverX controller;
};
struct PyTranspose {
  PyTranspose(const PyModel& m, const TransposeX::Options& o) : sizes(m), options(o), controller(m.model(), o) {}
  Sizes sizes;
  TransposeX::Options options;
  TransposeX controller;
};
struct PyTorque {
  PyTorque(const PyModel& m, const TorqueX::Options& o) : sizes(m), options(o), controller(m.model(), o) {}
  Sizes sizes;
  TorqueX::Options options;
  TorqueX controller;
};

}  // namespace spart::python
