// spart_bench_passes: the passes of the derivatives and of H^-1 one at a time, each in a
// function of its own, so that callgrind counts each pass's instructions (scripts/bench-counts,
// docs/performance.md, "Where the derivatives' time goes"). chain7 at fixed size, double, the
// state of `spart bench`.
//   spart_bench_passes           lists the passes
//   spart_bench_passes PASS CALLS   runs one pass CALLS times
#include "spart/bench/bench.hpp"
#include "spart/bench/chain.hpp"
#include "spart/spart.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using namespace spart;
constexpr int n = 7;
using JointMatrix = Eigen::Matrix<double, 6 + n, 6 + n>;

/// Everything a call of forward_dynamics_derivatives works on, at the bench's state.
struct Passes {
  Model<double, n, n> model = bench::chain_model<double, n>();
  bench::State state = bench::make_state(n, Eigen::Vector3d(0.5 * bench::ChainSpec{}.link_length, 0.0, 0.0));
  KinematicsData<double, n, n> kin;
  DynamicsData<double, n, n> dyn;
  DerivativesData<double, n, n> work;
  JointMatrix dudot_dq, dudot_du, Hinv, H;
  Eigen::Matrix<double, 6, 1> tau0, wF0;
  Eigen::Matrix<double, n, 1> qm, um, taum;
  Eigen::Matrix<double, 6, n> wFm;
  Matrix6<double> W0;

  Passes() {
    tau0 = state.tau0;
    taum = state.taum;
    wF0.setZero();  // as `spart bench`: no external loads
    wFm.setZero();
    qm = state.qm;
    um = state.um;
    kinematics();
    forward_dynamics_derivatives(model, kin, dyn, work, tau0, taum, wF0, wFm, dudot_dq, dudot_du, Hinv);
  }
  void kinematics() { update_kinematics(model, kin, state.R0, state.r0, qm, state.u0, um); }
  void forward() {
    auto umdot = work.udot.segment<n>(6);
    forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, work.udot.head<6>(), umdot);
  }
  void inverse() {
    auto taum_out = work.tau.segment<n>(6);
    inverse_dynamics(model, kin, dyn, work.udot.head<6>(), work.udot.segment<n>(6), wF0, wFm, work.tau.head<6>(), taum_out);
  }
  void inverse_derivatives() {  // as forward_dynamics_derivatives calls it: without H
    detail::inverse_dynamics_derivatives(model, kin, dyn, work, work.udot.head<6>(), work.udot.segment<n>(6), wF0, wFm,
                                         ForceFrame::inertial, work.dtau_dq, work.dtau_du, static_cast<JointMatrix*>(nullptr));
  }
  void inverse_derivatives_with_H() {
    detail::inverse_dynamics_derivatives(model, kin, dyn, work, work.udot.head<6>(), work.udot.segment<n>(6), wF0, wFm,
                                         ForceFrame::inertial, work.dtau_dq, work.dtau_du, &H);
  }
  void inverse_inertia_passes() {  // after forward dynamics' articulated inertias
    detail::articulated_base_inverse(kin, dyn, W0);
    detail::inverse_inertia_from_articulated(model, kin, dyn, work.inverse_inertia, W0, Hinv);
  }
  void products() {
    detail::minus_inverse_inertia_times<n>(Hinv, work.dtau_dq, n, dudot_dq);
    detail::minus_inverse_inertia_times<n>(Hinv, work.dtau_du, n, dudot_du);
  }
  void whole() { forward_dynamics_derivatives(model, kin, dyn, work, tau0, taum, wF0, wFm, dudot_dq, dudot_du, Hinv); }
  void articulated() { detail::articulated_inertias(model, kin, dyn); }
  void composite() { generalized_inertia(model, kin, dyn, H); }
};

struct Pass {
  const char* name;
  const char* what;
  void (Passes::*run)();
};
constexpr Pass passes[] = {
    {"update_kinematics", "poses, twists, link inertias", &Passes::kinematics},
    {"forward_dynamics", "the O(n) forward dynamics (articulated inertias, bias, accelerations)", &Passes::forward},
    {"inverse_dynamics", "Newton-Euler at the accelerations (inside the derivatives)", &Passes::inverse},
    {"id_derivative_passes", "inverse_dynamics_derivatives as fd_derivatives runs it (inverse_dynamics included, no H)",
     &Passes::inverse_derivatives},
    {"id_derivative_passes_with_H", "the same with H (dtau/dudot), as id_derivatives runs it", &Passes::inverse_derivatives_with_H},
    {"inverse_inertia_passes", "H^-1 from forward dynamics' articulated inertias (base block, inward, outward)",
     &Passes::inverse_inertia_passes},
    {"products", "-H^-1 dtau/dq and -H^-1 dtau/du", &Passes::products},
    {"fd_derivatives", "forward_dynamics_derivatives, the whole call (no update_kinematics)", &Passes::whole},
    {"articulated_inertias", "inverse_generalized_inertia's first pass", &Passes::articulated},
    {"generalized_inertia", "H by the composite-body recursion", &Passes::composite},
};

// One function per pass, out of line: callgrind's count of the loop is the pass's.
__attribute__((noinline)) void repeat(Passes& p, void (Passes::*run)(), long calls) {
  for (long i = 0; i < calls; ++i) {
    (p.*run)();
    asm volatile("" : : "r"(&p) : "memory");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 1) {
    for (const Pass& pass : passes) std::printf("%s\t%s\n", pass.name, pass.what);
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: spart_bench_passes [PASS CALLS]\n");
    return 2;
  }
  const long calls = std::strtol(argv[2], nullptr, 10);
  for (const Pass& pass : passes) {
    if (std::strcmp(pass.name, argv[1]) != 0) continue;
    Passes p;
    repeat(p, pass.run, calls);
    std::printf("%g\n", p.dudot_dq(7, 8) + p.Hinv(3, 3) + p.H(2, 2) + p.work.tau(4));
    return 0;
  }
  std::fprintf(stderr, "spart_bench_passes: no pass %s\n", argv[1]);
  return 2;
}
