// Dynamics from Python: H, C, inverse dynamics (flying and floating base), forward dynamics,
// H^-1, and the derivatives of inverse and forward dynamics; the force frames.
#include "common.hpp"

#include <nanobind/stl/optional.h>

#include <optional>

namespace spart::python {
namespace {

/// The inputs of a dynamics call copied into the workspace's plain vectors (no allocation):
/// a 6-vector and an n-vector (the accelerations or forces), and the wrenches wF0 (6) and wFm
/// (6 x num_links), None for zero. One instantiation of each algorithm, on the C++ API's own
/// types, whatever the layout of the arrays given.
struct Loads {
  const Vector6<double>& base;
  const Eigen::VectorXd& joints;
  const Vector6<double>& wF0;
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& wFm;
};
Loads loads(PyData& w, ArrayLike base, const char* base_name, ArrayLike joints, const char* joints_name, ArrayLike wF0,
            ArrayLike wFm) {
  Results& r = *w.results;
  if (base_name) r.in_base = input(base, base_name, 6).vec();
  r.in_joints = input(joints, joints_name, w.num_coordinates).vec();
  if (wF0.is_none()) r.in_wF0.setZero(); else r.in_wF0 = input(wF0, "wF0", 6).vec();
  if (wFm.is_none()) r.in_wFm.setZero(); else r.in_wFm = input(wFm, "wFm", 6, w.num_bodies - 1).map();
  return {r.in_base, r.in_joints, r.in_wF0, r.in_wFm};
}

void require(bool ok, const char* what) {
  if (!ok)
    throw DynamicsError(std::string(what) +
                        " failed: a non-finite input, or a joint whose subtree moves no inertia (a singular H); "
                        "its outputs are unreliable");
}

}  // namespace

void bind_dynamics(nb::module_& m) {
  nb::enum_<ForceFrame>(m, "ForceFrame", "Where the components of an applied force are fixed.")
      .value("inertial", ForceFrame::inertial, "In the inertial frame: the force keeps its direction as the body turns.")
      .value("body", ForceFrame::body, "In the CoM frame of the body it acts on: it turns with the body (thrusters).");
  nb::class_<ForceFrames>(m, "ForceFrames",
                          "The frames of the applied forces: base_force for the force part of tau0 (its torque is in "
                          "the base frame either way), wrenches for wF0 and wFm. Default: all inertial.")
      .def(nb::init<>())
      .def("__init__", [](ForceFrames* f, ForceFrame base_force, ForceFrame wrenches) { new (f) ForceFrames{base_force, wrenches}; },
           "base_force"_a = ForceFrame::inertial, "wrenches"_a = ForceFrame::inertial)
      .def_rw("base_force", &ForceFrames::base_force, "The frame of tau0's force part (the base's thrusters).")
      .def_rw("wrenches", &ForceFrames::wrenches, "The frame of the external wrenches wF0 and wFm.")
      .def("__repr__", [](const ForceFrames& f) {
        auto name = [](ForceFrame x) { return x == ForceFrame::body ? "body" : "inertial"; };
        return std::string("spart.ForceFrames(base_force=") + name(f.base_force) + ", wrenches=" + name(f.wrenches) + ")";
      });

  m.def("generalized_inertia", [](const PyModel& model, PyData& w) {
          w.check(model);
          w.require(PyData::poses | PyData::inertias, "generalized_inertia");
          generalized_inertia(model.model(), w.kin, w.dyn, w.results->H);
          return returned<Array>(w.H);
        }, "model"_a, "data"_a,
        "H ((6 + n) x (6 + n)), the generalized inertia [[H0, H0m], [H0m^T, Hm]] of u = [u0; um], after "
        "update_kinematics (forward_kinematics and link_inertias suffice). SPART: GIM.");
  m.def("convective_inertia", [](const PyModel& model, PyData& w) {
          w.check(model);
          w.require(PyData::kinematic_state, "convective_inertia");
          convective_inertia(model.model(), w.kin, w.dyn, w.results->C);
          return returned<Array>(w.C);
        }, "model"_a, "data"_a,
        "C ((6 + n) x (6 + n)), the convective inertia: H udot + C u = tau. After update_kinematics. SPART: CIM.");
  m.def("inverse_dynamics", [](const PyModel& model, PyData& w, ArrayLike u0dot, ArrayLike umdot, ArrayLike wF0,
                               ArrayLike wFm, std::optional<ForceFrames> frames_arg) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
          w.check(model);
          w.require(PyData::kinematic_state, "inverse_dynamics");
          const Loads in = loads(w, u0dot, "u0dot", umdot, "umdot", wF0, wFm);
          inverse_dynamics(model.model(), w.kin, w.dyn, frames, in.base, in.joints, in.wF0, in.wFm, w.results->tau0,
                           w.results->taum);
          return returned<Pair>(w.id_out);
        }, "model"_a, "data"_a, "u0dot"_a, "umdot"_a, "wF0"_a = nb::none(), "wFm"_a = nb::none(),
        "frames"_a = nb::none(),
        "(tau0 (6), taum (n)): the generalized forces that give the accelerations u0dot, umdot with the external "
        "wrenches wF0 (6, [torque; force] at the base CoM) and wFm (6 x num_links, one column per link), by the "
        "O(n) recursive Newton-Euler (flying base). After update_kinematics. Non-finite input gives non-finite "
        "output. SPART: ID.");
  m.def("floating_inverse_dynamics", [](const PyModel& model, PyData& w, ArrayLike umdot, ArrayLike wF0,
                                        ArrayLike wFm, std::optional<ForceFrames> frames_arg) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
          w.check(model);
          w.require(PyData::kinematic_state, "floating_inverse_dynamics");
          const Loads in = loads(w, ArrayLike{}, nullptr, umdot, "umdot", wF0, wFm);
          const bool ok = floating_inverse_dynamics(model.model(), w.kin, w.dyn, frames, in.joints, in.wF0, in.wFm,
                                                    w.results->fid_u0dot, w.results->fid_taum);
          require(ok, "floating_inverse_dynamics");
          return returned<Pair>(w.fid_out);
        }, "model"_a, "data"_a, "umdot"_a, "wF0"_a = nb::none(), "wFm"_a = nb::none(), "frames"_a = nb::none(),
        "(u0dot (6), taum (n)): the base's acceleration and the joint forces of a free-floating base (no base "
        "force) for the joint accelerations umdot. After update_kinematics. Raises spart.DynamicsError where the "
        "C++ call returns false (a singular base inertia, non-finite input). SPART: Floating_ID.");
  m.def("forward_dynamics", [](const PyModel& model, PyData& w, ArrayLike tau0, ArrayLike taum, ArrayLike wF0,
                               ArrayLike wFm, std::optional<ForceFrames> frames_arg) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
          w.check(model);
          w.require(PyData::kinematic_state, "forward_dynamics");
          const Loads in = loads(w, tau0, "tau0", taum, "taum", wF0, wFm);
          const bool ok = forward_dynamics(model.model(), w.kin, w.dyn, frames, in.base, in.joints, in.wF0, in.wFm,
                                           w.results->u0dot, w.results->umdot);
          require(ok, "forward_dynamics");
          return returned<Pair>(w.fd_out);
        }, "model"_a, "data"_a, "tau0"_a, "taum"_a, "wF0"_a = nb::none(), "wFm"_a = nb::none(),
        "frames"_a = nb::none(),
        "(u0dot (6), umdot (n)): the accelerations under the base generalized force tau0 = [torque (base frame); "
        "force] and joint forces taum, with the wrenches wF0, wFm, by the O(n) articulated-body recursion "
        "(DeNOC). After update_kinematics. Raises spart.DynamicsError where the C++ call returns false (non-finite "
        "input, a joint that moves no inertia). SPART: FD.");
  m.def("inverse_generalized_inertia", [](const PyModel& model, PyData& w) {
          w.check(model);
          w.require(PyData::poses | PyData::inertias, "inverse_generalized_inertia");
          require(inverse_generalized_inertia(model.model(), w.kin, w.dyn, w.inverse, w.results->Hinv),
                  "inverse_generalized_inertia");
          return returned<Array>(w.Hinv);
        }, "model"_a, "data"_a, "H^-1 ((6 + n) x (6 + n)) in O(n^2) from the articulated inertias, after update_kinematics.");
  m.def("inverse_dynamics_derivatives", [](const PyModel& model, PyData& w, ArrayLike u0dot, ArrayLike umdot,
                                           ArrayLike wF0, ArrayLike wFm, std::optional<ForceFrames> frames_arg) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
          w.check(model);
          w.require(PyData::kinematic_state, "inverse_dynamics_derivatives");
          const Loads in = loads(w, u0dot, "u0dot", umdot, "umdot", wF0, wFm);
          Results& r = *w.results;
          inverse_dynamics_derivatives(model.model(), w.kin, w.dyn, w.derivatives, frames, in.base, in.joints, in.wF0,
                                       in.wFm, r.id_dq, r.id_du, r.id_dudot);
          return returned<Triple>(w.idd_out);
        }, "model"_a, "data"_a, "u0dot"_a, "umdot"_a, "wF0"_a = nb::none(), "wFm"_a = nb::none(),
        "frames"_a = nb::none(),
        "(dtau_dq, dtau_du, dtau_dudot), each (6 + n) x (6 + n): the derivatives of inverse_dynamics' [tau0; taum] "
        "with respect to the configuration's tangent [dtheta (base frame); dr0; dqm], u and udot "
        "(docs/dynamics.md). After update_kinematics.");
  m.def("forward_dynamics_derivatives", [](const PyModel& model, PyData& w, ArrayLike tau0, ArrayLike taum,
                                           ArrayLike wF0, ArrayLike wFm, std::optional<ForceFrames> frames_arg) {
          const ForceFrames frames = frames_arg.value_or(ForceFrames{});
          w.check(model);
          w.require(PyData::kinematic_state, "forward_dynamics_derivatives");
          const Loads in = loads(w, tau0, "tau0", taum, "taum", wF0, wFm);
          Results& r = *w.results;
          const bool ok = forward_dynamics_derivatives(model.model(), w.kin, w.dyn, w.derivatives, frames, in.base,
                                                       in.joints, in.wF0, in.wFm, r.fd_dq, r.fd_du, r.fd_dtau);
          require(ok, "forward_dynamics_derivatives");
          return returned<Triple>(w.fdd_out);
        }, "model"_a, "data"_a, "tau0"_a, "taum"_a, "wF0"_a = nb::none(), "wFm"_a = nb::none(),
        "frames"_a = nb::none(),
        "(dudot_dq, dudot_du, dudot_dtau), each (6 + n) x (6 + n): the derivatives of forward_dynamics' [u0dot; "
        "umdot] with respect to the configuration's tangent, u and [tau0; taum]. After update_kinematics. Raises "
        "spart.DynamicsError as forward_dynamics.");
}

}  // namespace spart::python
