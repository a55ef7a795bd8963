// spart_bench_passes: the passes of the derivatives and of H^-1 one at a time, each in a
// function of its own, so that callgrind counts each pass's instructions (scripts/bench-counts,
// docs/performance.md, "Where the derivatives' time goes"). chain7 in double, the state of
// `spart bench`.
//   spart_bench_passes                         lists the passes
//   spart_bench_passes fixed|dynamic PASS CALLS   runs one pass CALLS times, on the chain at
//                                                 fixed size or runtime-sized
#include "cases.hpp"
#include "chains.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using namespace spart;
constexpr int kJoints = 7;

/// The passes of forward_dynamics_derivatives (and of H^-1, H, the linearization) on `spart
/// bench`'s workbench for the chain, at fixed size (N = 7) or runtime-sized (N = Dynamic): the
/// same model, state, workspaces and outputs as the timed calls. The derivatives' own
/// workspace (derivatives_work) carries the accelerations and their derivatives between passes.
template <int N>
struct Passes {
  using Bench = bench::Workbench<double, N, N>;
  Bench b{bench::chain_model<double, N>(kJoints), bench::make_state(kJoints, bench::chain_tip())};
  DerivativesData<double, N, N>& work = b.derivatives_work;
  Matrix6<double> W0;

  Passes() {
    kinematics();
    whole();
  }
  auto accelerations() { return work.udot.tail(kJoints); }
  void kinematics() { update_kinematics(b.model, b.kin, b.R0, b.r0, b.qm, b.u0, b.um); }
  void forward() {
    auto umdot = work.udot.tail(kJoints);
    forward_dynamics(b.model, b.kin, b.dyn, b.tau0, b.taum, b.wF0, b.wFm, work.udot.template head<6>(), umdot);
  }
  void inverse() {
    auto taum_out = work.tau.tail(kJoints);
    inverse_dynamics(b.model, b.kin, b.dyn, work.udot.template head<6>(), accelerations(), b.wF0, b.wFm,
                     work.tau.template head<6>(), taum_out);
  }
  void inverse_derivatives() {  // as forward_dynamics_derivatives calls it: without H
    detail::inverse_dynamics_derivatives(b.model, b.kin, b.dyn, work, work.udot.template head<6>(), accelerations(), b.wF0,
                                         b.wFm, ForceFrame::inertial, work.dtau_dq, work.dtau_du,
                                         static_cast<typename Bench::MatrixU*>(nullptr));
  }
  void inverse_derivatives_with_H() {
    detail::inverse_dynamics_derivatives(b.model, b.kin, b.dyn, work, work.udot.template head<6>(), accelerations(), b.wF0,
                                         b.wFm, ForceFrame::inertial, work.dtau_dq, work.dtau_du, &b.dtau_dudot);
  }
  void inverse_inertia_passes() {  // after forward dynamics' articulated inertias
    detail::articulated_base_inverse(b.kin, b.dyn, W0);
    detail::inverse_inertia_from_articulated(b.model, b.kin, b.dyn, work.inverse_inertia, W0, b.dudot_dtau);
  }
  void products() {
    detail::minus_inverse_inertia_times<N>(b.dudot_dtau, work.dtau_dq, kJoints, b.dudot_dq);
    detail::minus_inverse_inertia_times<N>(b.dudot_dtau, work.dtau_du, kJoints, b.dudot_du);
  }
  void whole() {
    forward_dynamics_derivatives(b.model, b.kin, b.dyn, work, b.tau0, b.taum, b.wF0, b.wFm, b.dudot_dq, b.dudot_du,
                                 b.dudot_dtau);
  }
  void articulated() { detail::articulated_inertias(b.model, b.kin, b.dyn); }
  void composite() { generalized_inertia(b.model, b.kin, b.dyn, b.H); }
  void linearize() { b.linearize_rk4(); }
  double checksum() const { return b.dudot_dq(7, 8) + b.dudot_dtau(3, 3) + b.H(2, 2) + work.tau(4) + b.A(3, 20) + b.B(20, 3); }
};

template <int N>
struct Pass {
  const char* name;
  const char* what;
  void (Passes<N>::*run)();
};
template <int N>
constexpr Pass<N> passes[] = {
    {"update_kinematics", "poses, twists, link inertias", &Passes<N>::kinematics},
    {"forward_dynamics", "the O(n) forward dynamics (articulated inertias, bias, accelerations)", &Passes<N>::forward},
    {"inverse_dynamics", "Newton-Euler at the accelerations (inside the derivatives)", &Passes<N>::inverse},
    {"id_derivative_passes", "inverse_dynamics_derivatives as fd_derivatives runs it (inverse_dynamics included, no H)",
     &Passes<N>::inverse_derivatives},
    {"id_derivative_passes_with_H", "the same with H (dtau/dudot), as id_derivatives runs it",
     &Passes<N>::inverse_derivatives_with_H},
    {"inverse_inertia_passes", "H^-1 from forward dynamics' articulated inertias (base block, inward, outward)",
     &Passes<N>::inverse_inertia_passes},
    {"products", "-H^-1 dtau/dq and -H^-1 dtau/du", &Passes<N>::products},
    {"fd_derivatives", "forward_dynamics_derivatives, the whole call (no update_kinematics)", &Passes<N>::whole},
    {"articulated_inertias", "inverse_generalized_inertia's first pass", &Passes<N>::articulated},
    {"generalized_inertia", "H by the composite-body recursion", &Passes<N>::composite},
    {"linearize_rk4", "linearize_step of one 1 ms RK4 step (four forward_dynamics_derivatives and the chain rule)",
     &Passes<N>::linearize},
};

// One function per pass, out of line: callgrind's count of the loop is the pass's.
template <int N>
__attribute__((noinline)) void repeat(Passes<N>& p, void (Passes<N>::*run)(), long calls) {
  for (long i = 0; i < calls; ++i) {
    (p.*run)();
    asm volatile("" : : "r"(&p) : "memory");
  }
}

template <int N>
bool run(const char* name, long calls) {
  for (const Pass<N>& pass : passes<N>) {
    if (std::strcmp(pass.name, name) != 0) continue;
    Passes<N> p;
    repeat(p, pass.run, calls);
    std::printf("%g\n", p.checksum());
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 1) {
    for (const auto& pass : passes<kJoints>) std::printf("%s\t%s\n", pass.name, pass.what);
    return 0;
  }
  if (argc != 4 || (std::strcmp(argv[1], "fixed") != 0 && std::strcmp(argv[1], "dynamic") != 0)) {
    std::fprintf(stderr, "usage: spart_bench_passes [fixed|dynamic PASS CALLS]\n");
    return 2;
  }
  const long calls = std::strtol(argv[3], nullptr, 10);
  const bool found = std::strcmp(argv[1], "fixed") == 0 ? run<kJoints>(argv[2], calls) : run<Dynamic>(argv[2], calls);
  if (found) return 0;
  std::fprintf(stderr, "spart_bench_passes: no pass %s\n", argv[2]);
  return 2;
}
