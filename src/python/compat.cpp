// SPART's quantities of one state in SPART's names (io::evaluate, as `spart eval` reports them),
// for spart.compat.
#include "common.hpp"

#include "spart/io/evaluate.hpp"

namespace spart::python {
namespace {

nb::object owned_matrix(const Eigen::MatrixXd& m) {
  // C order (rows, cols): a row-major copy the array owns
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  auto* copy = new RowMajor(m);
  nb::capsule owner(copy, [](void* p) noexcept { delete static_cast<RowMajor*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, double>(copy->data(), {std::size_t(m.rows()), std::size_t(m.cols())}, owner));
}

}  // namespace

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
          for (const auto& [key, value] : o.mat) out[key.c_str()] = owned_matrix(value);
          for (const auto& [key, stack] : o.stacks) {
            nb::list l;
            for (const Eigen::MatrixXd& x : stack) l.append(owned_matrix(x));
            out[key.c_str()] = l;
          }
          return out;
        }, "model"_a, "R0"_a, "r0"_a, "qm"_a, "u0"_a, "um"_a, "u0dot"_a, "umdot"_a, "wF0"_a, "wFm"_a, "tau0"_a, "taum"_a,
        "Every SPART output of one state by SPART's name (RJ, RL, Im, Mm_tilde as lists of matrices per link), "
        "as `spart eval` computes them: what spart.compat's functions read.");
}

}  // namespace spart::python
