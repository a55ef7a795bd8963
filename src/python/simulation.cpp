// The plant from Python: the flat state, RK4 and semi-implicit Euler steps, and the step's
// linearization (A, B).
#include "common.hpp"

#include <nanobind/stl/optional.h>

#include <optional>

namespace spart::python {
namespace {

using Index = Eigen::Index;

/// The loads of a step, into forces (held by the caller): None is zero.
void set_forces(const ModelXd& model, ArrayLike taum, ArrayLike tau0, ArrayLike wF0, ArrayLike wFm,
                const ForceFrames& frames, ForcesX& f) {
  const int n = model.num_coordinates(), links = model.num_links();
  f.frames = frames;
  if (taum.is_none()) f.joints.setZero(n); else f.joints = input(taum, "taum", n).vec();
  if (tau0.is_none()) f.base.setZero(); else f.base = input(tau0, "tau0", 6).vec();
  if (wF0.is_none()) f.base_wrench.setZero(); else f.base_wrench = input(wF0, "wF0", 6).vec();
  if (wFm.is_none()) f.link_wrenches.setZero(6, links);
  else f.link_wrenches = input(wFm, "wFm", 6, links).map();
}

/// spart.Plant: a FloatingBasePlant and the forces it holds over a step.
struct PyPlant {
  explicit PyPlant(const PyModel& m)
      : model(m), plant(m.model()), forces(m.model()), state(m.model().num_coordinates()) {}
  PyModel model;
  PlantX plant;
  ForcesX forces;
  StateX state;
};

}  // namespace

void bind_simulation(nb::module_& m) {
  nb::enum_<StepIntegrator>(m, "StepIntegrator", "How a plant step integrates (docs/simulation.md).")
      .value("rk4", StepIntegrator::rk4, "Classical RK4, the attitude quaternion renormalized per stage.")
      .value("semi_implicit_euler", StepIntegrator::semi_implicit_euler,
             "u first, then the configuration with the new u (first order, one forward dynamics).");

  m.def("state_size", [](const PyModel& model) { return state_size(model.model().num_coordinates()); }, "model"_a,
        "13 + 2 n: the length of a flat state x = [quaternion w, x, y, z (base -> inertial); r0; qm; u0; um].");
  m.def("state_vector", [](const PyModel& model, ArrayLike R0, ArrayLike r0, ArrayLike qm, ArrayLike u0, ArrayLike um) {
          const int n = model.model().num_coordinates();
          StateX s(n);
          const Eigen::Matrix3d R = input(R0, "R0", 3, 3).map();
          if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
              R.determinant() <= 0)
            throw nb::value_error("R0: not a rotation matrix (orthonormal to 1e-6, determinant +1)");
          s.base_attitude = Eigen::Quaterniond(R);
          s.base_position = input(r0, "r0", 3).vec();
          s.joint_positions = input(qm, "qm", n).vec();
          if (!u0.is_none()) s.base_velocity = input(u0, "u0", 6).vec();
          if (!um.is_none()) s.joint_rates = input(um, "um", n).vec();
          auto x = new_array<double>({std::size_t(state_size(n))});
          state_to_vector(s, n, Eigen::Map<Eigen::VectorXd>(x.data(), state_size(n)));
          return x;
        }, "model"_a, "R0"_a, "r0"_a, "qm"_a, "u0"_a = nb::none(), "um"_a = nb::none(),
        "The flat state x (13 + 2 n) of R0 (3x3 rotation, base -> inertial), r0 (3), qm (n), u0 (6, "
        "[angular velocity (base frame); r0 rate]) and um (n); u0, um default to zero. Its quaternion x[0:4] is "
        "Eigen's, scalar first, of R0 itself: not SPART's scalar-last quaternion of the DCM (R0^T) that "
        "quaternion_from_dcm gives. Raises ValueError when R0 is not a rotation.");
  m.def("state_parts", [](const PyModel& model, ArrayLike x) {
          const int n = model.model().num_coordinates();
          const Input in = input(x, "x", state_size(n));
          check_state(in.vec(), "x");
          StateX s(n);
          state_from_vector(in.vec(), n, s);
          auto* R = new Eigen::Matrix<double, 3, 3, Eigen::RowMajor>(s.base_attitude.normalized().toRotationMatrix());
          nb::capsule owner(R, [](void* p) noexcept { delete static_cast<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>*>(p); });
          auto part = [](const auto& v) {
            auto out = new_array<double>({std::size_t(v.size())});
            Eigen::Map<Eigen::VectorXd>(out.data(), Index(v.size())) = v;
            return out;
          };
          return nb::make_tuple(nb::ndarray<nb::numpy, double>(R->data(), {3, 3}, owner), part(s.base_position),
                                part(s.joint_positions), part(s.base_velocity), part(s.joint_rates));
        }, "model"_a, "x"_a, "(R0, r0, qm, u0, um) of a flat state (new arrays; R0 from the normalized quaternion).");

  nb::class_<PyPlant>(m, "Plant",
                      "The simulated system: forward dynamics integrated with fixed steps (FloatingBasePlant). "
                      "Build it once per model; step() allocates nothing on the C++ side.")
      .def(nb::init<const PyModel&>(), "model"_a)
      .def("step", [](PyPlant& p, ArrayLike x, double h, ArrayLike taum, ArrayLike tau0, ArrayLike wF0,
                      ArrayLike wFm, std::optional<ForceFrames> frames_arg, StepIntegrator integrator) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
            const int n = p.model.model().num_coordinates();
            const Input in = input(x, "x", state_size(n));
            check_state(in.vec(), "x");
            if (!(h > 0) || !std::isfinite(h)) throw nb::value_error(("h: expected a positive step, got " + std::to_string(h)).c_str());
            set_forces(p.model.model(), taum, tau0, wF0, wFm, frames, p.forces);
            state_from_vector(in.vec(), n, p.state);
            const bool ok = step(p.plant, p.model.model(), p.state, h, p.forces, integrator);
            if (!ok) throw DynamicsError("Plant.step failed: forward dynamics failed at a stage (a non-finite state or force, or a joint that moves no inertia)");
            auto out = new_array<double>({std::size_t(state_size(n))});
            state_to_vector(p.state, n, Eigen::Map<Eigen::VectorXd>(out.data(), state_size(n)));
            return out;
          }, "x"_a, "h"_a, "taum"_a = nb::none(), nb::kw_only(), "tau0"_a = nb::none(), "wF0"_a = nb::none(), "wFm"_a = nb::none(),
          "frames"_a = nb::none(), "integrator"_a = StepIntegrator::rk4,
          "The state (a new array) after one step of h seconds from the flat state x with the loads held "
          "(zero-order hold; None is zero; all but taum by keyword, so that tau0 and taum cannot swap). Raises spart.DynamicsError when forward dynamics fails at a stage.");

  m.def("linearize_step", [](const PyModel& model, PyData& w, ArrayLike x, double h, ArrayLike taum, ArrayLike tau0,
                             ArrayLike wF0, ArrayLike wFm, std::optional<ForceFrames> frames_arg, StepIntegrator integrator) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
          w.check(model);
          const int n = w.num_coordinates;
          const Input in = input(x, "x", state_size(n));
          check_state(in.vec(), "x");
          if (!(h > 0) || !std::isfinite(h)) throw nb::value_error(("h: expected a positive step, got " + std::to_string(h)).c_str());
          set_forces(model.model(), taum, tau0, wF0, wFm, frames, w.forces);
          state_from_vector(in.vec(), n, w.state);
          StateX& next = w.next_state;
          Results& r = *w.results;
          const bool ok = linearize_step(model.model(), w.linearization, w.state, h, w.forces, integrator, next, r.A, r.B);
          if (!ok) throw DynamicsError("linearize_step failed: forward dynamics failed at a stage");
          state_to_vector(next, n, r.x_next);
          return returned<Triple>(w.linearization_out);
        }, "model"_a, "data"_a, "x"_a, "h"_a, "taum"_a = nb::none(), nb::kw_only(), "tau0"_a = nb::none(), "wF0"_a = nb::none(),
        "wFm"_a = nb::none(), "frames"_a = nb::none(), "integrator"_a = StepIntegrator::rk4,
        "(x_next (13 + 2 n), A ((12 + 2 n)^2), B ((12 + 2 n) x (6 + n))): one plant step from x and its "
        "linearization in the state's tangent [dtheta (base frame); dr0; dqm; du0; dum] and the inputs [tau0; "
        "taum] (docs/simulation.md). Raises spart.DynamicsError when forward dynamics fails at a stage.");
}

}  // namespace spart::python
