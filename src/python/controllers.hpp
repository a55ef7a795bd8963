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
/// A controller of the C++ API with the options it was built with and the model's sizes (to
/// check inputs against), one per bound class.
template <class Controller>
struct PyController {
  PyController(const PyModel& m, const typename Controller::Options& o) : sizes(m), options(o), controller(m.model(), o) {}
  Sizes sizes;
  typename Controller::Options options;
  Controller controller;
};
using PyRmrc = PyController<RmrcX>;
using PyManeuver = PyController<ManeuverX>;
using PyTranspose = PyController<TransposeX>;
using PyTorque = PyController<TorqueX>;

}  // namespace spart::python
