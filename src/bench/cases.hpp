// The algorithms `spart bench` times, for one model type (src/bench; docs/performance.md).
#pragma once

#include "spart/bench/bench.hpp"
#include "spart/spart.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <utility>

namespace spart::bench {

/// Everything one model's calls use, made once: the model, its workspaces, the state and the
/// outputs. Every timed call starts from the state (pose, joint angles, rates, accelerations
/// or forces) and includes the kinematics it needs, as a controller's call would.
template <class Scalar, int N, int NB>
struct Workbench {
  static constexpr int NU = add_size(N, 6), NX = state_tangent_size(N);
  using ModelT = Model<Scalar, N, NB>;
  using VectorM = VectorN<Scalar, N>;
  using MatrixU = Eigen::Matrix<Scalar, NU, NU>;
  using Wrenches = Eigen::Matrix<Scalar, 6, NB>;

  ModelT model;
  KinematicsData<Scalar, N, NB> kin;
  DynamicsData<Scalar, N, NB> dyn;
  DenseDynamicsData<Scalar, N> dense;
  InverseInertiaData<Scalar, N, NB> inverse_work;
  DerivativesData<Scalar, N, NB> derivatives_work;
  StepLinearizationData<Scalar, N, NB> step_work;
  FloatingBaseState<Scalar, N> x, x_next;
  GeneralizedForces<Scalar, N, NB> forces;
  Eigen::Matrix<Scalar, NX, NX> A;
  Eigen::Matrix<Scalar, NX, NU> B;
  Matrix3<Scalar> R0;
  Vector3<Scalar> r0;
  VectorM qm, um, umdot, taum, taum_out, umdot_out;
  Vector6<Scalar> u0, u0dot, tau0, tau0_out, u0dot_out, wF0;
  Wrenches wFm;
  MatrixU H, C, Hinv;
  MatrixU dtau_dq, dtau_du, dtau_dudot;     // inverse dynamics' derivatives
  MatrixU dudot_dq, dudot_du, dudot_dtau;  // forward dynamics' derivatives
  Matrix6<Scalar> J0;
  Matrix6N<Scalar, N> Jm;
  int tip_body;
  Vector3<Scalar> tip_offset;  // the end-effector point, in the last body's CoM frame

  Workbench(const ModelT& m, const State& s)
      : model(m), kin(make(m, static_cast<KinematicsData<Scalar, N, NB>*>(nullptr))),
        dyn(make(m, static_cast<DynamicsData<Scalar, N, NB>*>(nullptr))),
        dense(make(m, static_cast<DenseDynamicsData<Scalar, N>*>(nullptr))),
        inverse_work(make(m, static_cast<InverseInertiaData<Scalar, N, NB>*>(nullptr))),
        derivatives_work(make(m, static_cast<DerivativesData<Scalar, N, NB>*>(nullptr))),
        step_work(make(m, static_cast<StepLinearizationData<Scalar, N, NB>*>(nullptr))),
        forces(make(m, static_cast<GeneralizedForces<Scalar, N, NB>*>(nullptr))) {
    const int nq = m.num_coordinates(), nl = m.num_links();
    const auto cast = [](const Eigen::VectorXd& v) { return VectorM(v.cast<Scalar>()); };
    R0 = s.R0.cast<Scalar>();
    r0 = s.r0.cast<Scalar>();
    qm = cast(s.qm);
    um = cast(s.um);
    umdot = cast(s.umdot);
    taum = cast(s.taum);
    u0 = s.u0.cast<Scalar>();
    u0dot = s.u0dot.cast<Scalar>();
    tau0 = s.tau0.cast<Scalar>();
    wF0.setZero();
    wFm.setZero(6, nl);
    taum_out.setZero(nq);
    umdot_out.setZero(nq);
    H.setZero(6 + nq, 6 + nq);
    C.setZero(6 + nq, 6 + nq);
    Hinv.setZero(6 + nq, 6 + nq);
    for (MatrixU* d : {&dtau_dq, &dtau_du, &dtau_dudot, &dudot_dq, &dudot_du, &dudot_dtau}) d->setZero(6 + nq, 6 + nq);
    Jm.setZero(6, nq);
    x = FloatingBaseState<Scalar, N>(nq);
    x.base_attitude = Eigen::Quaternion<Scalar>(R0);
    x.base_position = r0;
    x.joint_positions = qm;
    x.base_velocity = u0;
    x.joint_rates = um;
    x_next = x;
    forces.base = tau0;
    forces.joints = taum;
    A.setZero(12 + 2 * nq, 12 + 2 * nq);
    B.setZero(12 + 2 * nq, 6 + nq);
    tip_body = nl;
    tip_offset = s.tip_offset.cast<Scalar>();
  }

  template <class T>
  static T make(const ModelT& m, T*) {
    if constexpr (N == Dynamic) return T(m);
    else return T();
  }

  void kinematics() noexcept { forward_kinematics(model, kin, R0, r0, qm); }
  void velocities_accelerations() noexcept {
    forward_kinematics(model, kin, R0, r0, qm);
    spart::velocities(model, kin, u0, um);
    spart::accelerations(model, kin, u0dot, umdot);
  }
  void tip_jacobian() noexcept {
    forward_kinematics(model, kin, R0, r0, qm);
    const auto k = static_cast<std::size_t>(tip_body);
    spart::jacobian(model, kin, tip_body, Vector3<Scalar>(kin.r[k] + kin.R[k] * tip_offset), J0, Jm);
  }
  void inertia() noexcept {
    forward_kinematics(model, kin, R0, r0, qm);
    link_inertias(model, kin);
    generalized_inertia(model, kin, dyn, H);
  }
  bool inverse_inertia() noexcept {
    forward_kinematics(model, kin, R0, r0, qm);
    link_inertias(model, kin);
    return inverse_generalized_inertia(model, kin, dyn, inverse_work, Hinv);
  }
  void convective() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    convective_inertia(model, kin, dyn, C);
  }
  void flying_inverse_dynamics() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    inverse_dynamics(model, kin, dyn, u0dot, umdot, wF0, wFm, tau0_out, taum_out);
  }
  bool floating_inverse() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    return floating_inverse_dynamics(model, kin, dyn, umdot, wF0, wFm, u0dot_out, taum_out);
  }
  bool recursive_forward_dynamics() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    return forward_dynamics(model, kin, dyn, tau0, taum, wF0, wFm, u0dot_out, umdot_out);
  }
  void id_derivatives() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    inverse_dynamics_derivatives(model, kin, dyn, derivatives_work, u0dot, umdot, wF0, wFm, dtau_dq, dtau_du, dtau_dudot);
  }
  bool fd_derivatives() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    return forward_dynamics_derivatives(model, kin, dyn, derivatives_work, tau0, taum, wF0, wFm, dudot_dq, dudot_du, dudot_dtau);
  }
  bool linearize_rk4() noexcept {  // one plant step of 1 ms, the forces held
    return linearize_step(model, step_work, x, Scalar(1e-3), forces, StepIntegrator::rk4, x_next, A, B);
  }
  bool dense_forward_dynamics() noexcept {
    update_kinematics(model, kin, R0, r0, qm, u0, um);
    return forward_dynamics_cholesky(model, kin, dyn, dense, tau0, taum, wF0, wFm, u0dot_out, umdot_out);
  }
};

/// Keeps the inputs opaque and the outputs observed, so the optimizer can neither hoist the
/// call out of the loop nor drop it.
template <class W, class Call, class... Out>
Case::Body timed(std::shared_ptr<W> w, Call call, Out W::*... out) {
  return [w = std::move(w), call, out...](benchmark::State& state) {
    W& b = *w;
    for (auto _ : state) {
      benchmark::DoNotOptimize(b.qm.data());
      benchmark::DoNotOptimize(b.um.data());
      call(b);
      (benchmark::DoNotOptimize((b.*out).data()), ...);
      benchmark::ClobberMemory();
    }
  };
}

/// The thirteen algorithms of `spart bench` on one model (names: docs/performance.md).
template <class Scalar, int N, int NB>
void add_cases(std::vector<Case>& cases, const CaseInfo& info, const Model<Scalar, N, NB>& model, const State& state) {
  using W = Workbench<Scalar, N, NB>;
  auto w = std::make_shared<W>(model, state);
  const auto add = [&](const char* algo, Case::Body body) {
    Case c;
    c.info = info;
    c.info.algo = algo;
    c.info.scalar = scalar_name<Scalar>();
    c.info.path = N == Dynamic ? "dynamic" : "fixed";
    c.info.library = "spart";
    c.body = std::move(body);
    cases.push_back(std::move(c));
  };
  add("kinematics", timed(w, [](W& b) { b.kinematics(); }));
  add("velocities", timed(w, [](W& b) { b.velocities_accelerations(); }));
  add("jacobian", timed(w, [](W& b) { b.tip_jacobian(); }, &W::Jm));
  add("H", timed(w, [](W& b) { b.inertia(); }, &W::H));
  add("C", timed(w, [](W& b) { b.convective(); }, &W::C));
  add("id", timed(w, [](W& b) { b.flying_inverse_dynamics(); }, &W::taum_out, &W::tau0_out));
  add("id_floating", timed(w, [](W& b) { benchmark::DoNotOptimize(b.floating_inverse()); }, &W::taum_out));
  add("fd", timed(w, [](W& b) { benchmark::DoNotOptimize(b.recursive_forward_dynamics()); }, &W::umdot_out));
  add("inverse_inertia", timed(w, [](W& b) { benchmark::DoNotOptimize(b.inverse_inertia()); }, &W::Hinv));
  add("fd_hsolve", timed(w, [](W& b) { benchmark::DoNotOptimize(b.dense_forward_dynamics()); }, &W::umdot_out));
  add("id_derivatives", timed(w, [](W& b) { b.id_derivatives(); }, &W::dtau_dq, &W::dtau_du));
  add("fd_derivatives", timed(w, [](W& b) { benchmark::DoNotOptimize(b.fd_derivatives()); }, &W::dudot_dq, &W::dudot_du));
  add("linearize_rk4", timed(w, [](W& b) { benchmark::DoNotOptimize(b.linearize_rk4()); }, &W::A, &W::B));
}

}  // namespace spart::bench
