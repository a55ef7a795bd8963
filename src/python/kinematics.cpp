// Kinematics from Python: poses, velocities, accelerations, Jacobians, N and its derivative,
// centre of mass, momentum and energy; the workspace's kinematic quantities as arrays.
#include "common.hpp"

namespace spart::python {
namespace {

using Index = Eigen::Index;

/// The per-body quantities of the workspace as (num_bodies, ...) views (row-major shapes of
/// column-major Eigen storage).
template <class T>
ResultArray per_body(const std::vector<T>& v, std::initializer_list<std::size_t> tail, std::initializer_list<std::int64_t> strides) {
  std::size_t shape[3] = {v.size(), 0, 0};
  std::int64_t st[3] = {std::int64_t(T::SizeAtCompileTime), 0, 0};
  std::size_t k = 1;
  for (std::size_t s : tail) shape[k++] = s;
  k = 1;
  for (std::int64_t s : strides) st[k++] = s;
  return ResultArray(v.data()->data(), 1 + tail.size(), shape, nb::handle(), st);
}

}  // namespace

void bind_data_views(nb::class_<PyData>& d) {
  const auto ref = nb::rv_policy::reference_internal;
  d.def_prop_ro("R", [](const PyData& w) { return per_body(w.kin.R, {3, 3}, {1, 3}); }, ref,
                "CoM frame rotation of each body, frame -> inertial (body 0: R0), (num_bodies, 3, 3) [SPART RL].")
      .def_prop_ro("r", [](const PyData& w) { return per_body(w.kin.r, {3}, {1}); }, ref,
                   "Centre of mass of each body, inertial (body 0: r0), (num_bodies, 3) (m) [rL].")
      .def_prop_ro("R_joint", [](const PyData& w) { return per_body(w.kin.R_joint, {3, 3}, {1, 3}); }, ref,
                   "Joint frame rotation of each body's joint, (num_bodies, 3, 3) [RJ].")
      .def_prop_ro("r_joint", [](const PyData& w) { return per_body(w.kin.r_joint, {3}, {1}); }, ref,
                   "Joint origin of each body's joint, inertial, (num_bodies, 3) (m) [rJ].")
      .def_prop_ro("axis", [](const PyData& w) { return per_body(w.kin.axis, {3}, {1}); }, ref,
                   "Joint axis of each body's joint, inertial unit vector, (num_bodies, 3) [e].")
      .def_prop_ro("joint_to_com", [](const PyData& w) { return per_body(w.kin.joint_to_com, {3}, {1}); }, ref,
                   "r - r_joint per body, (num_bodies, 3) (m) [g].")
      .def_prop_ro("twist", [](const PyData& w) { return per_body(w.kin.twist, {6}, {1}); }, ref,
                   "Twist [angular velocity; CoM velocity] of each body, inertial, (num_bodies, 6) [t0, tL].")
      .def_prop_ro("twist_rate", [](const PyData& w) { return per_body(w.kin.twist_rate, {6}, {1}); }, ref,
                   "Time derivative of each twist (after accelerations()), (num_bodies, 6) [t0dot, tLdot].")
      .def_prop_ro("inertia", [](const PyData& w) { return per_body(w.kin.inertia, {3, 3}, {1, 3}); }, ref,
                   "Inertia of each body about its CoM, inertial frame (after link_inertias()), (num_bodies, 3, 3) "
                   "[I0, Im].");
}

void bind_kinematics(nb::module_& m) {
  m.def("forward_kinematics", [](const PyModel& model, PyData& w, ArrayLike R0, ArrayLike r0, ArrayLike qm) {
          w.check(model);
          const Input R = input(R0, "R0", 3, 3), r = input(r0, "r0", 3), q = input(qm, "qm", w.num_coordinates);
          forward_kinematics(model.model(), w.kin, R.map(), r.vec(), q.vec());
          w.stages = PyData::poses;
        }, "model"_a, "data"_a, "R0"_a, "r0"_a, "qm"_a,
        "Poses of every joint and body for the base attitude R0 (3x3, base -> inertial), base position r0 (3, m) "
        "and joint positions qm (n) into data (data.R, data.r, data.R_joint, data.r_joint, data.axis, "
        "data.joint_to_com). SPART: Kinematics.");
  m.def("link_inertias", [](const PyModel& model, PyData& w) {
          w.check(model);
          w.require(PyData::poses, "link_inertias");
          link_inertias(model.model(), w.kin);
          w.stages |= PyData::inertias;
        }, "model"_a, "data"_a, "Each body's inertia in the inertial frame (data.inertia), after forward_kinematics. SPART: I_I.");
  m.def("velocities", [](const PyModel& model, PyData& w, ArrayLike u0, ArrayLike um) {
          w.check(model);
          const Input a = input(u0, "u0", 6), b = input(um, "um", w.num_coordinates);
          w.require(PyData::poses, "velocities");
          velocities(model.model(), w.kin, a.vec(), b.vec());
          w.stages = (w.stages | PyData::twists) & ~unsigned(PyData::twist_rates);
        }, "model"_a, "data"_a, "u0"_a, "um"_a,
        "Twists of every body (data.twist) for u0 = [angular velocity (base frame); r0 rate (inertial)] and joint "
        "rates um, after forward_kinematics. SPART: Velocities.");
  m.def("accelerations", [](const PyModel& model, PyData& w, ArrayLike u0dot, ArrayLike umdot) {
          w.check(model);
          const Input a = input(u0dot, "u0dot", 6), b = input(umdot, "umdot", w.num_coordinates);
          w.require(PyData::twists, "accelerations");
          accelerations(model.model(), w.kin, a.vec(), b.vec());
          w.stages |= PyData::twist_rates;
        }, "model"_a, "data"_a, "u0dot"_a, "umdot"_a,
        "Twist rates of every body (data.twist_rate) for the rates of u0 and um, after velocities. SPART: Accelerations.");
  m.def("update_kinematics", [](const PyModel& model, PyData& w, ArrayLike R0, ArrayLike r0, ArrayLike qm,
                                ArrayLike u0, ArrayLike um) {
          w.check(model);
          const Input R = input(R0, "R0", 3, 3), r = input(r0, "r0", 3), q = input(qm, "qm", w.num_coordinates);
          const Input a = input(u0, "u0", 6), b = input(um, "um", w.num_coordinates);
          update_kinematics(model.model(), w.kin, R.map(), r.vec(), q.vec(), a.vec(), b.vec());
          w.stages = PyData::kinematic_state;
        }, "model"_a, "data"_a, "R0"_a, "r0"_a, "qm"_a, "u0"_a, "um"_a,
        "forward_kinematics, link_inertias and velocities of the state (R0, r0, qm, u0, um): what every dynamics "
        "call needs first.");
  m.def("center_of_mass", [](const PyModel& model, const PyData& w) {
          w.check(model);
          w.require(PyData::poses, "center_of_mass");
          w.results->com = center_of_mass(model.model(), w.kin);
          return returned<Array>(w.com);
        }, "model"_a, "data"_a, "The system's centre of mass (3, inertial, m), after forward_kinematics. SPART: Center_of_Mass.");
  m.def("point_on_body", [](const PyModel& model, const PyData& w, int body, ArrayLike point) {
          w.check(model);
          w.require(PyData::poses, "point_on_body");
          check_body(model, body);
          const Input p = input(point, "point", 3);
          w.results->point = point_on_body(w.kin, body, Vector3<double>(p.vec()));
          return returned<Array>(w.point);
        }, "model"_a, "data"_a, "body"_a, "point"_a,
        "Inertial position (3) of a point given in body `body`'s CoM frame (a tool tip), after forward_kinematics.");
  m.def("jacobian", [](const PyModel& model, PyData& w, int body, ArrayLike point) {
          w.check(model);
          w.require(PyData::poses, "jacobian");
          check_body(model, body);
          const Input p = input(point, "point", 3);
          jacobian(model.model(), w.kin, body, Vector3<double>(p.vec()), w.results->J0, w.results->Jm);
          return returned<Pair>(w.jacobian_out);
        }, "model"_a, "data"_a, "body"_a, "point"_a,
        "(J0 (6x6), Jm (6xn)): the twist [angular velocity; velocity] of the inertial point `point` (3) moving with "
        "body `body` is J0 u0 + Jm um. After forward_kinematics. SPART: Jacob.");
  m.def("jacobian_derivative", [](const PyModel& model, PyData& w, int body, ArrayLike point) {
          w.check(model);
          w.require(PyData::twists, "jacobian_derivative");
          check_body(model, body);
          const Input p = input(point, "point", 3);
          jacobian_derivative(model.model(), w.kin, body, Vector3<double>(p.vec()), w.results->J0dot, w.results->Jmdot);
          return returned<Pair>(w.jacobian_derivative_out);
        }, "model"_a, "data"_a, "body"_a, "point"_a,
        "(J0dot, Jmdot): the time derivatives of jacobian()'s, after velocities. SPART: Jacobdot.");
  m.def("natural_orthogonal_complement", [](const PyModel& model, PyData& w) {
          w.check(model);
          w.require(PyData::poses, "natural_orthogonal_complement");
          natural_orthogonal_complement(model.model(), w.kin, w.results->N);
          return returned<Array>(w.N);
        }, "model"_a, "data"_a,
        "N ((6 + 6 num_links) x (6 + n)): every body's twist from u = [u0; um], [t0; tL] = N u (SPART: NOC).");
  m.def("natural_orthogonal_complement_derivative", [](const PyModel& model, PyData& w) {
          w.check(model);
          w.require(PyData::twists, "natural_orthogonal_complement_derivative");
          natural_orthogonal_complement_derivative(model.model(), w.kin, w.results->Ndot);
          return returned<Array>(w.Ndot);
        }, "model"_a, "data"_a, "Ndot, the time derivative of N, after velocities (SPART: NOCdot).");
  m.def("linear_momentum", [](const PyModel& model, const PyData& w) {
          w.check(model);
          w.require(PyData::twists, "linear_momentum");
          w.results->linear_momentum = linear_momentum(model.model(), w.kin);
          return returned<Array>(w.linear_momentum);
        }, "model"_a, "data"_a, "The system's linear momentum (3, inertial, kg m/s), after velocities.");
  m.def("angular_momentum", [](const PyModel& model, const PyData& w, ArrayLike point) {
          w.check(model);
          w.require(PyData::inertias | PyData::twists, "angular_momentum");
          const Input p = input(point, "point", 3);
          w.results->angular_momentum = angular_momentum(model.model(), w.kin, p.vec());
          return returned<Array>(w.angular_momentum);
        }, "model"_a, "data"_a, "point"_a,
        "The angular momentum about the fixed inertial point `point` (3, inertial, kg m^2/s), after update_kinematics.");
  m.def("kinetic_energy", [](const PyModel& model, const PyData& w) {
          w.check(model);
          w.require(PyData::inertias | PyData::twists, "kinetic_energy");
          return kinetic_energy(model.model(), w.kin);
        }, "model"_a, "data"_a, "The kinetic energy 1/2 u^T H u (J), after update_kinematics.");
}

}  // namespace spart::python
