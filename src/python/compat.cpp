// SPART's quantities of one state in SPART's names (io::evaluate, as `spart eval` reports them),
// for spart.compat; SPART's attitude conversions (spart/attitude.hpp).
#include "common.hpp"

#include "spart/io/evaluate.hpp"

namespace spart::python {

void bind_compat(nb::module_& m) {
  m.def("_spart_quantities", [](const PyModel& model, ArrayLike R0, ArrayLike r0, ArrayLike qm, ArrayLike u0,
                                ArrayLike um, ArrayLike u0dot, ArrayLike umdot, ArrayLike wF0, ArrayLike wFm,
                                ArrayLike tau0, ArrayLike taum) {
          const int n = model.model().num_coordinates(), links = model.model().num_links();
          io::Inputs s;
          s.R0 = input(R0, "R0", 3, 3).map();
          s.r0 = input(r0, "r0", 3).vec();
          s.qm = input(qm, "qm", n).vec();
          s.u0 = input(u0, "u0", 6).vec();
          s.um = input(um, "um", n).vec();
          s.u0dot = input(u0dot, "u0dot", 6).vec();
          s.umdot = input(umdot, "umdot", n).vec();
          s.wF0 = input(wF0, "wF0", 6).vec();
          s.wFm = input(wFm, "wFm", 6, links).map();
          s.tau0 = input(tau0, "tau0", 6).vec();
          s.taum = input(taum, "taum", n).vec();
          const io::Outputs o = io::evaluate(model.model(), s);
          nb::dict out;
          for (const auto& [key, value] : o.mat) out[key.c_str()] = copy_of(value);
          for (const auto& [key, stack] : o.stacks) {
            nb::list l;
            for (const Eigen::MatrixXd& x : stack) l.append(copy_of(x));
            out[key.c_str()] = l;
          }
          return out;
        }, "model"_a, "R0"_a, "r0"_a, "qm"_a, "u0"_a, "um"_a, "u0dot"_a, "umdot"_a, "wF0"_a, "wFm"_a, "tau0"_a, "taum"_a,
        "Every SPART output of one state by SPART's name (RJ, RL, Im, Mm_tilde as lists of matrices per link), "
        "as `spart eval` computes them: what spart.compat's functions read.");

  // Attitude (docs/conventions.md, "Attitude and quaternions"): SPART's conventions, DCMs as
  // SPART's (the transpose of the rotation base -> inertial for quaternions), quaternions
  // scalar-last [e sin(a/2); cos(a/2)].
  m.def("dcm_from_angles321", [](ArrayLike angles) {
          return copy_of(dcm_from_angles321<double>(input(angles, "angles", 3).vec()));
        }, "angles"_a, "SPART's Angles321_DCM: the DCM of the 3-2-1 sequence of angles [phi; theta; psi] (rad): phi about x, "
        "theta about y, psi about z, applied z first.");
  m.def("dcm_from_angles123", [](ArrayLike angles) {
          return copy_of(dcm_from_angles123<double>(input(angles, "angles", 3).vec()));
        }, "angles"_a, "SPART's Angles123_DCM: the DCM of the 1-2-3 angles (rad).");
  m.def("angles321_from_dcm", [](ArrayLike C) {
          return copy_of(angles321_from_dcm<double>(input(C, "C", 3, 3).map()));
        }, "C"_a, "SPART's DCM_Angles321: the 3-2-1 angles (3, rad) of a DCM.");
  m.def("angles123_from_dcm", [](ArrayLike C) {
          return copy_of(angles123_from_dcm<double>(input(C, "C", 3, 3).map()));
        }, "C"_a, "The 1-2-3 angles (3, rad) of a DCM (inverse of dcm_from_angles123).");
  m.def("dcm_from_quaternion", [](ArrayLike q) {
          return copy_of(dcm_from_quaternion<double>(input(q, "q", 4).vec()));
        }, "q"_a, "SPART's quat_DCM: the DCM of a scalar-last quaternion q = [e sin(a/2); cos(a/2)] (4).");
  m.def("quaternion_from_dcm", [](ArrayLike C) {
          return copy_of(quaternion_from_dcm<double>(input(C, "C", 3, 3).map()));
        }, "C"_a, "SPART's DCM_quat: the scalar-last quaternion (4) of a DCM.");
  m.def("dcm_from_euler_axis", [](ArrayLike axis, double angle) {
          return copy_of(dcm_from_euler_axis<double>(input(axis, "axis", 3).vec(), angle));
        }, "axis"_a, "angle"_a, "SPART's Euler_DCM: the DCM of a rotation by angle (rad) about the unit axis (3).");
  m.def("euler_axis_from_dcm", [](ArrayLike C) {
          Vector3<double> axis;
          double angle = 0;
          euler_axis_from_dcm<double>(input(C, "C", 3, 3).map(), axis, angle);
          return nb::make_tuple(copy_of(axis), angle);
        }, "C"_a, "(axis (3), angle (rad)) of a DCM (inverse of dcm_from_euler_axis).");
}

}  // namespace spart::python
