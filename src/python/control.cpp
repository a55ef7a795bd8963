// The controllers from Python (docs/control.md): resolved motion rate, desired- and zero-reaction
// maneuvers, transpose-Jacobian and computed-torque control, and the momentum map of a free-
// floating system they are built on. Each is a class built once from the model and its options
// (keyword arguments of the constructor; options the C++ check() refuses raise ValueError with its
// message), then called with (model, data, ...) after spart.update_kinematics of the measured state.
#include "common.hpp"
#include "controllers.hpp"

#include <limits>
#include <memory>

namespace spart::python {
namespace {

using Index = Eigen::Index;
/// An option the C++ check() refused: a ValueError with its message.
void refuse(const char* error) {
  if (error) throw nb::value_error(error);
}

Vector3<double> vector3(ArrayLike h, const char* name, const Vector3<double>& fallback) {
  return h.is_none() ? fallback : Vector3<double>(input(h, name, 3).vec());
}
Vector6<double> vector6(ArrayLike h, const char* name, const Vector6<double>& fallback) {
  return h.is_none() ? fallback : Vector6<double>(input(h, name, 6).vec());
}
Matrix3<double> matrix3(ArrayLike h, const char* name, const Matrix3<double>& fallback) {
  return h.is_none() ? fallback : Matrix3<double>(input(h, name, 3, 3).map());
}
/// A per-joint option: one number for every joint coordinate, or n of them.
Eigen::VectorXd per_joint(ArrayLike h, const char* name, int n) {
  const nb::object a = real_array(h, name, false);
  if (nb::cast<int>(a.attr("ndim")) == 0) return Eigen::VectorXd::Constant(n, nb::cast<double>(a.attr("item")()));
  return input(a, name, n).vec();
}

Vector6<double> optional6(ArrayLike h, const char* name) { return vector6(h, name, Vector6<double>::Zero()); }

/// The external wrenches known to a controller: wF0 (6) and wFm (6 x num_links), None for zero.
Eigen::Matrix<double, 6, Eigen::Dynamic> link_wrenches(ArrayLike wFm, const Sizes& s) {
  if (wFm.is_none()) return Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, s.num_bodies - 1);
  return input(wFm, "wFm", 6, s.num_bodies - 1).map();
}

void require_finite(bool ok, const char* what) {
  if (!ok)
    throw DynamicsError(std::string(what) +
                        " failed: a non-finite input or state, or a base inertia H0 that is not positive definite; "
                        "no command");
}


}  // namespace

void bind_control(nb::module_& m) {
  const auto fresh = nb::rv_policy::move;  // properties return new arrays, not views of the object
  // --- the momentum map --------------------------------------------------------------------
  nb::class_<PyMap>(m, "FloatingBaseJacobian",
                    "The momentum map of a free-floating system and the generalized Jacobian of a point "
                    "(docs/control.md, SPART paper Eq. 46-47): with the generalized momentum M' = H0 u0 + H0m um "
                    "(6: angular about the base CoM in the base frame, linear inertial; constant without external "
                    "forces), u0 = H0^-1 (M' - H0m um) and the point's twist t = J* um + J0 H0^-1 M', "
                    "J* = Jm - J0 H0^-1 H0m. Build it once per model; update() once per state, then the "
                    "properties (new arrays, zero before the first update) and methods.")
      .def(nb::init<const PyModel&>(), "model"_a)
      .def("update", [](PyMap& self, const PyModel& model, PyData& w, int body, ArrayLike point) {
            self.sizes.check("FloatingBaseJacobian", model, w);
            check_body(model, body);
            const Vector3<double> p = input(point, "point", 3).vec();
            if (!self.map.update(model.model(), w.kin, w.dyn, body, p))
              throw DynamicsError("FloatingBaseJacobian.update failed: H0 is not positive definite or J* is not finite "
                                  "(a non-finite state); the map is unreliable");
          }, "model"_a, "data"_a, "body"_a, "point"_a,
          "Computes J0, Jm (as spart.jacobian: the twist [angular; linear velocity] (inertial) of the inertial point "
          "`point` (3, m) moving with body `body`), H0, H0m, H0^-1 H0m and J* for the state of data (after "
          "spart.update_kinematics). Raises spart.DynamicsError when H0 is not positive definite (the map is then "
          "unreliable), IndexError for a body the model does not have.")
      .def_prop_ro("J0", [](const PyMap& s) { return copy_of(s.map.J0()); }, fresh, "J0 (6x6) of the last update.")
      .def_prop_ro("Jm", [](const PyMap& s) { return copy_of(s.map.Jm()); }, fresh, "Jm (6 x n) of the last update.")
      .def_prop_ro("H0", [](const PyMap& s) { return copy_of(s.map.H0()); }, fresh,
                   "H0 (6x6), the base block of the generalized inertia H (kg, kg m, kg m^2).")
      .def_prop_ro("H0m", [](const PyMap& s) { return copy_of(s.map.H0m()); }, fresh, "H0m (6 x n), the base-joint block of H.")
      .def_prop_ro("base_response", [](const PyMap& s) { return copy_of(s.map.base_response()); }, fresh,
                   "H0^-1 H0m (6 x n): minus the base velocity u0 per unit joint rate at zero momentum.")
      .def_prop_ro("generalized", [](const PyMap& s) { return copy_of(s.map.generalized()); }, fresh,
                   "J* = Jm - J0 H0^-1 H0m (6 x n), the generalized Jacobian: the point's twist per unit joint rate "
                   "at zero momentum, the base free.")
      .def("momentum", [](const PyMap& s, ArrayLike u0, ArrayLike um) {
            const Input a = input(u0, "u0", 6), b = input(um, "um", s.sizes.num_coordinates);
            return copy_of(s.map.momentum(a.vec(), b.vec()));
          }, "u0"_a, "um"_a,
          "M' = H0 u0 + H0m um (6) for u0 = [angular velocity (base frame); r0 rate (inertial)] and the joint "
          "rates um (n), with the H0, H0m of the last update.")
      .def("base_velocity", [](const PyMap& s, ArrayLike momentum, ArrayLike um) {
            const Input a = input(momentum, "momentum", 6), b = input(um, "um", s.sizes.num_coordinates);
            return copy_of(s.map.base_velocity(a.vec(), b.vec()));
          }, "momentum"_a, "um"_a, "u0 = H0^-1 (M' - H0m um) (6): the base velocity that the momentum M' (6) leaves "
                                   "for the joint rates um (n).")
      .def("base_drift", [](const PyMap& s, ArrayLike momentum) {
            return copy_of(s.map.base_drift(input(momentum, "momentum", 6).vec()));
          }, "momentum"_a, "H0^-1 M' (6): the base velocity of the momentum alone (um = 0).");

  // --- resolved motion rate ------------------------------------------------------------------
  nb::class_<PyRmrc>(m, "ResolvedMotionRate",
                     "Resolved motion-rate control (docs/control.md): a desired twist of a point on the arm -> joint "
                     "rates, by damped least squares on the selected task rows S: um = A^T (A A^T + damping^2 1)^-1 e "
                     "with A = S J*, e = S (t_des - J0 H0^-1 M') (floating base) or A = S Jm, e = S t_des (base held), "
                     "then scaled uniformly down to the rate limits. Options are keyword arguments of the "
                     "constructor; those the C++ check() refuses raise ValueError with its message.")
      .def("__init__", [](PyRmrc* self, const PyModel& model, int body, ArrayLike point, bool floating_base,
                          ArrayLike task_rows, double damping, ArrayLike max_rate) {
            RmrcX::Options o(model.model());  // no rate limit
            o.body = body;
            o.point = vector3(point, "point", Vector3<double>::Zero());
            o.floating_base = floating_base;
            o.task_rows = vector6(task_rows, "task_rows", Vector6<double>::Ones());
            o.damping = damping;
            if (!max_rate.is_none()) o.max_rate = per_joint(max_rate, "max_rate", model.model().num_coordinates());
            refuse(RmrcX::check(model.model(), o));
            new (self) PyRmrc(model, o);
          }, "model"_a, "body"_a = 0, "point"_a = nb::none(), "floating_base"_a = true, "task_rows"_a = nb::none(),
          "damping"_a = 1e-3, "max_rate"_a = nb::none(),
          "body: the body carrying the controlled point (0 is the base); point (3, m): the point in that body's CoM "
          "frame (None: its CoM); floating_base: True for a free-floating base (J*, the base moves to conserve the "
          "momentum), False for a base held still (Jm); task_rows (6 of 0/1, None: all six): the rows of the twist "
          "[omega; v] to control, e.g. (0, 0, 1, 1, 1, 0) for planar yaw, x, y; damping: lambda (>= 0, in the units "
          "of the Jacobian: m for linear rows; 0 is the exact minimum-norm solution); max_rate: joint-rate limits "
          "(> 0, rad/s or m/s; one number for every joint or n of them; None or inf: no limit). Raises ValueError "
          "with the C++ message (naming the option) for refused options, or for a max_rate of the wrong shape.")
      .def("__call__", [](PyRmrc& self, const PyModel& model, PyData& w, ArrayLike desired_twist, ArrayLike momentum) {
            self.sizes.check("ResolvedMotionRate", model, w);
            const Input t = input(desired_twist, "desired_twist", 6);
            const Vector6<double> M = optional6(momentum, "momentum");
            const auto& um = self.controller(model.model(), w.kin, w.dyn, t.vec(), M);
            require_finite(self.controller.ok() && um.allFinite(), "ResolvedMotionRate");
            return copy_of(um);
          }, "model"_a, "data"_a, "desired_twist"_a, "momentum"_a = nb::none(),
          "Joint rates um (n, a new array, rad/s or m/s) for the desired twist [omega; v] (6, inertial, rad/s and m/s) "
          "of the point, given the system's generalized momentum M' (6, FloatingBaseJacobian.momentum; None: zero, "
          "a system that started at rest; unused with the base held). After spart.update_kinematics of the current "
          "state. Raises spart.DynamicsError where the C++ call fails (ok() false: H0 not positive definite) or its "
          "rates are not finite (non-finite input).")
      .def_prop_ro("options", [](const PyRmrc& s) {
            nb::dict d;
            d["body"] = s.options.body;
            d["point"] = copy_of(s.options.point);
            d["floating_base"] = s.options.floating_base;
            d["task_rows"] = copy_of(s.options.task_rows);
            d["damping"] = s.options.damping;
            d["max_rate"] = copy_of(s.options.max_rate);
            return d;
          }, "The options as accepted (a new dict): body, point, floating_base, task_rows, damping, max_rate (n).");

  // --- reaction maneuvers ----------------------------------------------------------------------
  nb::class_<PyManeuver>(m, "ReactionManeuver",
                         "Desired- and zero-reaction maneuvers (DRM, ZRM; docs/control.md, SPART paper Eq. 46-49): "
                         "joint rates that give the point the imposed rows of a desired twist while imposing rows of "
                         "the base velocity. With G = [-S0 H0^-1 H0m; St J*] and b = [S0 u0_des; St t_des] - [S0 H0^-1; "
                         "St J0 H0^-1] M', um = k adj(G) b with k = sign(det G) min(1/|det G|, max_gain) (Eq. 48): G^-1 b "
                         "below the bound, and bounded near a singularity. ZRM: base_velocity = 0 and momentum = 0. "
                         "Options are keyword arguments of the constructor; those the C++ check() refuses raise "
                         "ValueError with its message.")
      .def("__init__", [](PyManeuver* self, const PyModel& model, int body, ArrayLike point, ArrayLike base_rows,
                          ArrayLike task_rows, double max_gain) {
            ManeuverX::Options o;
            o.body = body;
            o.point = vector3(point, "point", Vector3<double>::Zero());
            o.base_rows = vector6(base_rows, "base_rows", Vector6<double>::Zero());
            o.task_rows = vector6(task_rows, "task_rows", Vector6<double>::Zero());
            o.max_gain = max_gain;
            refuse(ManeuverX::check(model.model(), o));
            new (self) PyManeuver(model, o);
          }, "model"_a, "body"_a = 0, "point"_a = nb::none(), "base_rows"_a = nb::none(), "task_rows"_a = nb::none(),
          "max_gain"_a = 1e6,
          "body, point (3, m, in the body's CoM frame; None: its CoM): the controlled point; base_rows (6 of 0/1): "
          "the rows of u0 = [omega0 (base frame); v0] to impose; task_rows (6 of 0/1): the rows of the point's twist "
          "[omega; v] (inertial) to impose; together as many ones as the model has joint coordinates (None: no "
          "rows); max_gain (> 0, units of 1/det G): the bound of k. E.g. the NPS arm: base_rows (0, 0, 1, 0, 0, 0), "
          "task_rows (0, 0, 1, 1, 1, 0), max_gain 5e3. Raises ValueError with the C++ message for refused options.")
      .def("__call__", [](PyManeuver& self, const PyModel& model, PyData& w, ArrayLike base_velocity,
                          ArrayLike desired_twist, ArrayLike momentum) {
            self.sizes.check("ReactionManeuver", model, w);
            const Vector6<double> u0 = optional6(base_velocity, "base_velocity");
            const Vector6<double> t = optional6(desired_twist, "desired_twist");
            const Vector6<double> M = optional6(momentum, "momentum");
            const auto& um = self.controller(model.model(), w.kin, w.dyn, u0, t, M);
            require_finite(um.allFinite(), "ReactionManeuver");
            return copy_of(um);
          }, "model"_a, "data"_a, "base_velocity"_a = nb::none(), "desired_twist"_a = nb::none(),
          "momentum"_a = nb::none(),
          "Joint rates um (n, a new array) for the desired base velocity u0_des (6, [rad/s, base frame; m/s, "
          "inertial]; only the imposed rows count) and point twist t_des (6, inertial; imposed rows), given the "
          "generalized momentum M' (6); None is zero for each (all three None: the zero-reaction maneuver from rest). "
          "After spart.update_kinematics. Near a singularity the rates are bounded, not exact: there |gain * "
          "determinant_magnitude| < 1. Raises spart.DynamicsError when the rates are not finite (non-finite input, "
          "or H0 not positive definite).")
      .def_prop_ro("determinant_magnitude", [](const PyManeuver& s) { return s.controller.determinant_magnitude(); },
                   "|det G| of the last call.")
      .def_prop_ro("gain", [](const PyManeuver& s) { return s.controller.gain(); },
                   "|k| of the last call: 1/|det G|, or max_gain where that is larger.")
      .def_prop_ro("options", [](const PyManeuver& s) {
            nb::dict d;
            d["body"] = s.options.body;
            d["point"] = copy_of(s.options.point);
            d["base_rows"] = copy_of(s.options.base_rows);
            d["task_rows"] = copy_of(s.options.task_rows);
            d["max_gain"] = s.options.max_gain;
            return d;
          }, "The options as accepted (a new dict): body, point, base_rows, task_rows, max_gain.");

  // --- transpose Jacobian ----------------------------------------------------------------------
  nb::class_<PyTranspose>(m, "TransposeJacobian",
                          "Transpose-Jacobian control (docs/control.md): an operational-space PD on the pose of a frame "
                          "on the arm, e = [rotation vector of R_des R^T; p_des - p], F = stiffness * e + damping * "
                          "(t_des - t) (elementwise, [torque N m; force N]), taum = J*^T F - joint_damping * um "
                          "(floating base) or Jm^T F - joint_damping * um (base held). No inverse, so no singularity "
                          "blows it up. Options are keyword arguments of the constructor; those the C++ check() "
                          "refuses raise ValueError with its message.")
      .def("__init__", [](PyTranspose* self, const PyModel& model, int body, ArrayLike point, ArrayLike orientation,
                          ArrayLike stiffness, ArrayLike damping, double joint_damping, bool floating_base) {
            TransposeX::Options o;
            o.body = body;
            o.point = vector3(point, "point", Vector3<double>::Zero());
            o.orientation = matrix3(orientation, "orientation", Matrix3<double>::Identity());
            o.stiffness = vector6(stiffness, "stiffness", Vector6<double>::Zero());
            o.damping = vector6(damping, "damping", Vector6<double>::Zero());
            o.joint_damping = joint_damping;
            o.floating_base = floating_base;
            refuse(TransposeX::check(model.model(), o));
            new (self) PyTranspose(model, o);
          }, "model"_a, "body"_a = 0, "point"_a = nb::none(), "orientation"_a = nb::none(), "stiffness"_a = nb::none(),
          "damping"_a = nb::none(), "joint_damping"_a = 0.0, "floating_base"_a = true,
          "body, point (3, m), orientation (3x3 rotation, controlled frame -> body CoM frame; None: identity): the "
          "controlled frame on the body; stiffness, damping (6 each, >= 0, on [orientation error; position error] "
          "and on [angular; linear] velocity error, N m/rad, N/m, N m s/rad, N s/m; None: zero, a zero row leaves "
          "that direction free); joint_damping (>= 0, N m s/rad); floating_base: J*^T (True) or Jm^T (False). Raises "
          "ValueError with the C++ message for refused options (a gain < 0, an orientation that is not a rotation, "
          "...).")
      .def("__call__", [](PyTranspose& self, const PyModel& model, PyData& w, ArrayLike R_des, ArrayLike p_des,
                          ArrayLike desired_twist) {
            self.sizes.check("TransposeJacobian", model, w);
            const Input R = input(R_des, "R_des", 3, 3), p = input(p_des, "p_des", 3);
            const Vector6<double> t = optional6(desired_twist, "desired_twist");
            const auto& tau = self.controller(model.model(), w.kin, w.dyn, R.map(), p.vec(), t);
            require_finite(tau.allFinite(), "TransposeJacobian");
            return copy_of(tau);
          }, "model"_a, "data"_a, "R_des"_a, "p_des"_a, "desired_twist"_a = nb::none(),
          "Joint torques taum (n, a new array, N m or N) towards the pose R_des (3x3, frame -> inertial), p_des (3, "
          "inertial, m) with the desired twist [omega; v] (6, inertial; None: zero), from the current pose and twist "
          "of data (after spart.update_kinematics, positions and velocities). Raises spart.DynamicsError when the "
          "torques are not finite (non-finite input or state, H0 not positive definite).")
      .def_prop_ro("options", [](const PyTranspose& s) {
            nb::dict d;
            d["body"] = s.options.body;
            d["point"] = copy_of(s.options.point);
            d["orientation"] = copy_of(s.options.orientation);
            d["stiffness"] = copy_of(s.options.stiffness);
            d["damping"] = copy_of(s.options.damping);
            d["joint_damping"] = s.options.joint_damping;
            d["floating_base"] = s.options.floating_base;
            return d;
          }, "The options as accepted (a new dict).");

  // --- computed torque -------------------------------------------------------------------------
  nb::class_<PyTorque>(m, "ComputedTorque",
                       "Computed-torque joint tracking and base-reaction compensation (docs/control.md): qddot_cmd = "
                       "qddot_des + damping (qdot_des - qdot) + stiffness (q_des - q) (elementwise), then the torques of "
                       "floating-base inverse dynamics (__call__: the base free, unactuated) or, with base_reaction, of "
                       "flying-base inverse dynamics that also give the base the acceleration u0dot_des (zero cancels "
                       "the arm's reaction). Options are keyword arguments of the constructor; those the C++ check() "
                       "refuses raise ValueError with its message.")
      .def("__init__", [](PyTorque* self, const PyModel& model, ArrayLike stiffness, ArrayLike damping) {
            const int n = model.model().num_coordinates();
            TorqueX::Options o(model.model());
            o.stiffness = per_joint(stiffness, "stiffness", n);
            o.damping = per_joint(damping, "damping", n);
            refuse(TorqueX::check(model.model(), o));
            new (self) PyTorque(model, o);
          }, "model"_a, "stiffness"_a = 0.0, "damping"_a = 0.0,
          "stiffness K_p (1/s^2) and damping K_d (1/s): finite and >= 0, one number for every joint coordinate or n "
          "of them (default zero: feedforward only). Raises ValueError with the C++ message for refused gains, or "
          "for a gain vector of the wrong shape.")
      .def("__call__", [](PyTorque& self, const PyModel& model, PyData& w, ArrayLike q, ArrayLike q_des,
                          ArrayLike qdot_des, ArrayLike qddot_des, ArrayLike wF0, ArrayLike wFm) {
            self.sizes.check("ComputedTorque", model, w);
            const int n = self.sizes.num_coordinates;
            const Input a = input(q, "q", n), b = input(q_des, "q_des", n), c = input(qdot_des, "qdot_des", n),
                        d = input(qddot_des, "qddot_des", n);
            const Vector6<double> f0 = optional6(wF0, "wF0");
            const auto fm = link_wrenches(wFm, self.sizes);
            if (!self.controller(model.model(), w.kin, w.dyn, a.vec(), b.vec(), c.vec(), d.vec(), f0, fm))
              throw DynamicsError("ComputedTorque failed: floating_inverse_dynamics returned false (a base inertia that "
                                  "is not positive definite, or a non-finite input); no command");
            return nb::make_tuple(copy_of(self.controller.torques()), copy_of(self.controller.base_acceleration()));
          }, "model"_a, "data"_a, "q"_a, "q_des"_a, "qdot_des"_a, "qddot_des"_a, "wF0"_a = nb::none(), "wFm"_a = nb::none(),
          "Free-floating base: (taum (n, N m or N), u0dot (6, the base's resulting acceleration [rad/s^2, base frame; "
          "m/s^2, inertial])), new arrays, for the measured joint positions q (n; the measured rates are those of "
          "spart.update_kinematics, which must come first) and the reference q_des, qdot_des, qddot_des (n each), "
          "with the external wrenches known to the controller wF0 (6, [torque; force] at the base CoM, inertial) "
          "and wFm (6 x num_links), None for zero. Raises spart.DynamicsError where the C++ call returns false "
          "(a singular base inertia, non-finite input).")
      .def("base_reaction", [](PyTorque& self, const PyModel& model, PyData& w, ArrayLike u0dot_des, ArrayLike q,
                               ArrayLike q_des, ArrayLike qdot_des, ArrayLike qddot_des, ArrayLike wF0, ArrayLike wFm) {
            self.sizes.check("ComputedTorque", model, w);
            const int n = self.sizes.num_coordinates;
            const Input a = input(q, "q", n), b = input(q_des, "q_des", n), c = input(qdot_des, "qdot_des", n),
                        d = input(qddot_des, "qddot_des", n);
            const Vector6<double> a0 = optional6(u0dot_des, "u0dot_des");
            const Vector6<double> f0 = optional6(wF0, "wF0");
            const auto fm = link_wrenches(wFm, self.sizes);
            if (!self.controller.base_reaction(model.model(), w.kin, w.dyn, a0, a.vec(), b.vec(), c.vec(), d.vec(), f0, fm))
              throw DynamicsError("ComputedTorque.base_reaction failed: the commands are not finite (a non-finite "
                                  "input or state); no command");
            return nb::make_tuple(copy_of(self.controller.base_force()), copy_of(self.controller.torques()));
          }, "model"_a, "data"_a, "u0dot_des"_a.none(), "q"_a, "q_des"_a, "qdot_des"_a, "qddot_des"_a, "wF0"_a = nb::none(),
          "wFm"_a = nb::none(),
          "Flying base, base-reaction compensation: (tau0 (6, [torque N m, base frame; force N, inertial]), taum (n)), "
          "new arrays, that give the base exactly the acceleration u0dot_des (6, [rad/s^2, base frame; m/s^2]; None "
          "or zero: no reaction) while the joints track the reference; arguments otherwise as __call__. Raises "
          "spart.DynamicsError when the C++ call returns false (non-finite commands).")
      .def_prop_ro("command", [](const PyTorque& s) { return copy_of(s.controller.command()); }, fresh,
                   "qddot_cmd (n, rad/s^2) of the last call (a new array).")
      .def_prop_ro("options", [](const PyTorque& s) {
            nb::dict d;
            d["stiffness"] = copy_of(s.options.stiffness);
            d["damping"] = copy_of(s.options.damping);
            return d;
          }, "The options as accepted (a new dict): stiffness (n), damping (n).");
}

}  // namespace spart::python
