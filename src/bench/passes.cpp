// spart_bench_passes: the passes of the derivatives and of H^-1 one at a time, each in a
// function of its own, so that callgrind counts each pass's instructions (scripts/bench-counts,
// docs/performance.md, "Where the derivatives' time goes"). chain7 in double, the state of
// `spart bench`.
//   spart_bench_passes                         lists the passes
//   spart_bench_passes fixed|dynamic PASS CALLS   runs one pass CALLS times, on the chain at
//                                                 fixed size or runtime-sized
#include "spart/bench/bench.hpp"
#include "spart/bench/chain.hpp"
#include "spart/spart.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using namespace spart;
constexpr int kJoints = 7;

/// Everything a call of forward_dynamics_derivatives works on, at the bench's state, for the
/// chain at fixed size (N = 7) or runtime-sized (N = Dynamic).
template <int N>
struct Passes {
  using JointMatrix = Eigen::Matrix<double, add_size(N, 6), add_size(N, 6)>;
  Model<double, N, N> model = bench::chain_model<double, N>(kJoints);
  bench::State state = bench::make_state(kJoints, Eigen::Vector3d(0.5 * bench::ChainSpec{}.link_length, 0.0, 0.0));
  KinematicsData<double, N, N> kin{model};
  DynamicsData<double, N, N> dyn{model};
  DerivativesData<double, N, N> work{model};
  JointMatrix dudot_dq, dudot_du, Hinv, H;
  Eigen::Matrix<double, 6, 1> tau0 = state.tau0, wF0 = Eigen::Matrix<double, 6, 1>::Zero();  // no loads, as `spart bench`
  Eigen::Matrix<double, N, 1> qm = state.qm, um = state.um, taum = state.taum;
  Eigen::Matrix<double, 6, N> wFm = Eigen::Matrix<double, 6, N>::Zero(6, kJoints);
  Matrix6<double> W0;
  StepLinearizationData<double, N, N> step_work{model};
  FloatingBaseState<double, N> x{kJoints}, x_next{kJoints};
  GeneralizedForces<double, N, N> forces{model};
  Eigen::Matrix<double, state_tangent_size(N), state_tangent_size(N)> A;
  Eigen::Matrix<double, state_tangent_size(N), add_size(N, 6)> B;

  Passes() {
    x.base_attitude = Eigen::Quaterniond(state.R0);
    x.base_position = state.r0;
    x.joint_positions = qm;
    x.base_velocity = state.u0;
    x.joint_rates = um;
    forces.base = tau0;
    forces.joints = taum;
    A.setZero(12 + 2 * kJoints, 12 + 2 * kJoints);
    B.setZero(12 + 2 * kJoints, 6 + kJoints);
    for (JointMatrix* m : {&dudot_dq, &dudot_du, &Hinv, &H}) m->setZero(6 + kJoints, 6 + kJoints);
    kinematics();
    forward_dynamics_derivatives(model, kin, dyn, work, tau0, taum, wF0, wFm, dudot_dq, dudot_du, Hinv);
  }
  auto accelerations() { return work.udot.tail(kJoints); }
  void kinematics() { update_kinematics(model, kin, state.R0, state.r0, qm, state.u0, um); }
  void forward() {
    auto umdot = work.udot.tail(kJoints);
    forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, work.udot.template head<6>(), umdot);
  }
  void inverse() {
    auto taum_out = work.tau.tail(kJoints);
    inverse_dynamics(model, kin, dyn, work.udot.template head<6>(), accelerations(), wF0, wFm, work.tau.template head<6>(),
                     taum_out);
  }
  void inverse_derivatives() {  // as forward_dynamics_derivatives calls it: without H
    detail::inverse_dynamics_derivatives(model, kin, dyn, work, work.udot.template head<6>(), accelerations(), wF0, wFm,
                                         ForceFrame::inertial, work.dtau_dq, work.dtau_du, static_cast<JointMatrix*>(nullptr));
  }
  void inverse_derivatives_with_H() {
    detail::inverse_dynamics_derivatives(model, kin, dyn, work, work.udot.template head<6>(), accelerations(), wF0, wFm,
                                         ForceFrame::inertial, work.dtau_dq, work.dtau_du, &H);
  }
  void inverse_inertia_passes() {  // after forward dynamics' articulated inertias
    detail::articulated_base_inverse(kin, dyn, W0);
    detail::inverse_inertia_from_articulated(model, kin, dyn, work.inverse_inertia, W0, Hinv);
  }
  void products() {
    detail::minus_inverse_inertia_times<N>(Hinv, work.dtau_dq, kJoints, dudot_dq);
    detail::minus_inverse_inertia_times<N>(Hinv, work.dtau_du, kJoints, dudot_du);
  }
  void whole() { forward_dynamics_derivatives(model, kin, dyn, work, tau0, taum, wF0, wFm, dudot_dq, dudot_du, Hinv); }
  void articulated() { detail::articulated_inertias(model, kin, dyn); }
  void composite() { generalized_inertia(model, kin, dyn, H); }
  void linearize() { linearize_step(model, step_work, x, 1e-3, forces, StepIntegrator::rk4, x_next, A, B); }
  double checksum() const { return dudot_dq(7, 8) + Hinv(3, 3) + H(2, 2) + work.tau(4) + A(3, 20) + B(20, 3); }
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
