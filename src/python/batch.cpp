// Batched work without Python in the loop: plant rollouts of many initial states, and forward
// and inverse dynamics over many states, on C++ threads with the GIL released. Each row is
// computed by one thread alone, start to end, so results do not depend on the thread count.
#include "common.hpp"
#include "controllers.hpp"

#include <algorithm>
#include <atomic>
#ifdef __linux__
#include <sched.h>
#endif
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

namespace spart::python {
namespace {

using Index = Eigen::Index;

/// A C-ordered float64 array of the given shape (-1: any), converted once if it is not one.
struct Block {
  InArray array;
  const double* data = nullptr;
  std::size_t shape[3] = {0, 0, 0};
};
Block block(nb::handle h, const char* name, std::initializer_list<long> shape) {
  Block b;
  // a copy: read by threads while the GIL is released, so that no Python thread can change it meanwhile
  b.array = nb::cast<InArray>(real_array(h, name, true), false);
  std::string want = "(", got = shape_text(b.array);
  bool ok = b.array.ndim() == shape.size();
  std::size_t k = 0;
  for (long s : shape) {
    want += (k ? ", " : "") + (s < 0 ? std::string("*") : std::to_string(s));
    if (ok && s >= 0 && long(b.array.shape(k)) != s) ok = false;
    if (ok) b.shape[k] = b.array.shape(k);
    ++k;
  }
  want += shape.size() == 1 ? ",)" : ")";
  if (!ok) throw nb::value_error((std::string(name) + ": expected shape " + want + ", got " + got).c_str());
  b.data = b.array.data();
  return b;
}

/// The cores this process may run on (its CPU affinity on Linux, as os.sched_getaffinity).
int usable_cores() {
#ifdef __linux__
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
  return int(std::max(1u, std::thread::hardware_concurrency()));
}

int thread_count(int threads, Index rows) {
  if (threads < 0) throw nb::value_error(("threads: expected 0 (one per core) or more, got " + std::to_string(threads)).c_str());
  const int cores = usable_cores();
  const int t = threads == 0 ? cores : threads;
  return int(std::max<Index>(1, std::min<Index>(t, rows)));
}

/// work(first, last, thread) over contiguous blocks of rows on `threads` threads (thread = 0, 1,
/// ...), the GIL released: work touches no Python object.
/// A failure to start a thread (or to allocate in one) is raised after all have joined.
template <class F>
void parallel_rows(Index rows, int threads, F&& work) {
  std::atomic<bool> failed{false};
  auto guarded = [&](Index first, Index last, int thread) {
    try {
      work(first, last, thread);
    } catch (...) {
      failed = true;
    }
  };
  {
    nb::gil_scoped_release release;
    if (threads <= 1) {
      guarded(0, rows, 0);
    } else {
      std::vector<std::thread> pool;
      try {
        for (int t = 0; t < threads; ++t)
          pool.emplace_back(guarded, rows * t / threads, rows * (t + 1) / threads, t);
      } catch (...) {
        failed = true;
      }
      for (std::thread& t : pool) t.join();
    }
  }
  if (failed) throw std::runtime_error("spart: a worker thread could not run (out of memory?)");
}

/// Each state's kinematics in turn, on `threads` threads: for rows [0, B) of the flat states xs,
/// update_kinematics, then row(r, kin, dyn, zero_wrenches, state_ok) with this thread's workspaces
/// (state_ok false: the state's quaternion is not a unit one, the row is to be marked failed).
template <class Row>
void for_each_state(const ModelXd& model, const Block& xs, Index rows, int threads, Row&& row) {
  const int n = model.num_coordinates();
  const Index nx = state_size(n);
  parallel_rows(rows, threads, [&](Index first, Index last, int) {
    KinematicsX kin(model);
    DynamicsX dyn(model);
    StateX s(n);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> zero = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.num_links());
    for (Index r = first; r < last; ++r) {
      const Eigen::Map<const Eigen::VectorXd> x(xs.data + r * nx, nx);
      state_from_vector(x, n, s);
      s.base_attitude.normalize();
      update_kinematics(model, kin, s.base_rotation(), s.base_position, s.joint_positions, s.base_velocity, s.joint_rates);
      row(r, kin, dyn, zero, unit_quaternion(x));
    }
  });
}

/// Where a rollout writes: the states (B x (T + 1) x nx), and when `torques` is given the joint
/// forces held over each step (B x T x n); ok and failed_step per row.
struct RolloutOutput {
  double* states;
  double* torques;  ///< nullptr: not recorded
  bool* ok;
  std::int64_t* failed_step;
};

/// The rows of a rollout on `workers` threads. Row r starts at x0[r]; before each step t,
/// set_forces(context, r, t, s, forces) sets the forces held over it from the state s (false: the
/// row fails at t); context = make_context(thread) is each thread's own. A failed step, a state
/// that stops being finite or a start quaternion that is not a unit one (t = 0) ends the row:
/// NaN from there on, the other rows go on.
template <class MakeContext, class SetForces>
void roll(const ModelXd& model, const Block& x0, Index rows, Index steps, double h, StepIntegrator integrator,
          int workers, const RolloutOutput& out, MakeContext&& make_context, SetForces&& set_forces) {
  const int n = model.num_coordinates();
  const Index nx = state_size(n);
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  parallel_rows(rows, workers, [&](Index first, Index last, int thread) {
    PlantX plant(model);
    ForcesX forces(model);
    StateX s(n);
    auto context = make_context(thread);
    for (Index r = first; r < last; ++r) {
      double* row = out.states + r * (steps + 1) * nx;
      double* torques = out.torques ? out.torques + r * steps * n : nullptr;
      Eigen::Map<Eigen::VectorXd>(row, nx) = Eigen::Map<const Eigen::VectorXd>(x0.data + r * nx, nx);
      state_from_vector(Eigen::Map<const Eigen::VectorXd>(row, nx), n, s);
      std::int64_t failed_at = unit_quaternion(Eigen::Map<const Eigen::VectorXd>(row, nx)) ? -1 : 0;
      for (Index t = 0; t < steps && failed_at < 0; ++t) {
        const bool forces_ok = set_forces(context, r, t, s, forces);
        if (torques) Eigen::Map<Eigen::VectorXd>(torques + t * n, n) = forces.joints;
        const bool step_ok = forces_ok && step(plant, model, s, h, forces, integrator);
        Eigen::Map<Eigen::VectorXd> next(row + (t + 1) * nx, nx);
        state_to_vector(s, n, next);
        if (!step_ok || !next.allFinite()) failed_at = t;
      }
      if (failed_at >= 0) {  // nothing after a failed step is a state
        Eigen::Map<Eigen::VectorXd>(row + (failed_at + 1) * nx, (steps - failed_at) * nx).setConstant(nan);
        if (torques) Eigen::Map<Eigen::VectorXd>(torques + failed_at * n, (steps - failed_at) * n).setConstant(nan);
      }
      out.ok[r] = failed_at < 0;
      out.failed_step[r] = failed_at;
    }
  });
}

}  // namespace

void bind_batch(nb::module_& m) {
  m.def("rollout", [](const PyModel& model, ArrayLike x0, ArrayLike taum, double h, ArrayLike tau0,
                      StepIntegrator integrator, int threads) {
          const int n = model.model().num_coordinates();
          const Index nx = state_size(n);
          const Block x = block(x0, "x0", {-1, long(nx)});
          const Index rows = Index(x.shape[0]);
          const Block u = block(taum, "taum", {long(rows), -1, long(n)});
          const Index steps = Index(u.shape[1]);
          Block b;
          const bool has_base = !tau0.is_none();
          if (has_base) b = block(tau0, "tau0", {long(rows), long(steps), 6});
          if (!(h > 0) || !std::isfinite(h)) throw nb::value_error(("h: expected a positive step, got " + std::to_string(h)).c_str());
          auto states = new_array<double>({std::size_t(rows), std::size_t(steps + 1), std::size_t(nx)});
          auto ok = new_array<bool>({std::size_t(rows)});
          auto failed_step = new_array<std::int64_t>({std::size_t(rows)});
          roll(model.model(), x, rows, steps, h, integrator, thread_count(threads, rows),
               {states.data(), nullptr, ok.data(), failed_step.data()}, [](int) { return 0; },
               [&](int, Index r, Index t, const StateX&, ForcesX& forces) {
                 forces.joints = Eigen::Map<const Eigen::VectorXd>(u.data + (r * steps + t) * n, n);
                 if (has_base) forces.base = Eigen::Map<const Vector6<double>>(b.data + (r * steps + t) * 6);
                 return true;
               });
          return nb::make_tuple(states, ok, failed_step);
        }, "model"_a, "x0"_a, "taum"_a, "h"_a, nb::kw_only(), "tau0"_a = nb::none(), "integrator"_a = StepIntegrator::rk4,
        "threads"_a = 0,
        "Rollouts of the plant, open loop: from each flat initial state x0[b] (B x (13 + 2 n)) over T steps of h "
        "seconds with the joint forces taum[b, t] (B x T x n) and base forces tau0[b, t] (B x T x 6, None: zero) "
        "held over step t (tau0 by keyword). Returns (states (B x (T + 1) x (13 + 2 n), states[b, 0] = x0[b]), ok (B,), failed_step "
        "(B,): the step at which row b's forward dynamics failed or its state stopped being finite (0 for a "
        "start state whose quaternion is not a unit one), -1 if none; "
        "that row is NaN after it, the other rows are not affected). On `threads` C++ threads (0: one per core) "
        "with the GIL released; the result is the same for any thread count, to the bit.");

  m.def("rollout_computed_torque", [](const PyModel& model, ArrayLike x0, const PyTorque& controller, ArrayLike q_des,
                                      double h, ArrayLike qdot_des, ArrayLike qddot_des, int control_every,
                                      StepIntegrator integrator, int threads) {
          controller.sizes.check("rollout_computed_torque: the controller", model);
          const int n = model.model().num_coordinates();
          const Index nx = state_size(n);
          const Block x = block(x0, "x0", {-1, long(nx)});
          const Index rows = Index(x.shape[0]);
          const Block qd = block(q_des, "q_des", {long(rows), -1, long(n)});
          const Index steps = Index(qd.shape[1]);
          Block qdd, qddd;
          const bool has_rate = !qdot_des.is_none(), has_acceleration = !qddot_des.is_none();
          if (has_rate) qdd = block(qdot_des, "qdot_des", {long(rows), long(steps), long(n)});
          if (has_acceleration) qddd = block(qddot_des, "qddot_des", {long(rows), long(steps), long(n)});
          if (!(h > 0) || !std::isfinite(h)) throw nb::value_error(("h: expected a positive step, got " + std::to_string(h)).c_str());
          if (control_every < 1)
            throw nb::value_error(("control_every: expected 1 or more plant steps, got " + std::to_string(control_every)).c_str());
          auto states = new_array<double>({std::size_t(rows), std::size_t(steps + 1), std::size_t(nx)});
          auto torques = new_array<double>({std::size_t(rows), std::size_t(steps), std::size_t(n)});
          auto ok = new_array<bool>({std::size_t(rows)});
          auto failed_step = new_array<std::int64_t>({std::size_t(rows)});
          const ModelXd& mdl = model.model();
          // each thread its own copy of the controller (its work buffers), made here, with the GIL held
          const int workers = thread_count(threads, rows);
          std::vector<TorqueX> copies(std::size_t(workers), controller.controller);
          struct Context {  // a thread's: the controller's own kinematics, as on a flight computer
            KinematicsX kin;
            DynamicsX dyn;
            TorqueX* joints;
          };
          const Eigen::Matrix<double, 6, Eigen::Dynamic> zero = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, mdl.num_links());
          const Eigen::VectorXd none = Eigen::VectorXd::Zero(n);
          roll(mdl, x, rows, steps, h, integrator, workers, {states.data(), torques.data(), ok.data(), failed_step.data()},
               [&](int thread) { return Context{KinematicsX(mdl), DynamicsX(mdl), &copies[std::size_t(thread)]}; },
               [&](Context& c, Index r, Index t, const StateX& s, ForcesX& forces) {
                 if (t % control_every != 0) return true;  // held until the next control step
                 // the state as the controller reads it (the plant's own state is not touched)
                 update_kinematics(mdl, c.kin, s.base_attitude.normalized().toRotationMatrix(), s.base_position,
                                   s.joint_positions, s.base_velocity, s.joint_rates);
                 const Index at = (r * steps + t) * n;
                 const Eigen::Map<const Eigen::VectorXd> target(qd.data + at, n),
                     rate(has_rate ? qdd.data + at : none.data(), n),
                     acceleration(has_acceleration ? qddd.data + at : none.data(), n);
                 const bool control_ok = (*c.joints)(mdl, c.kin, c.dyn, s.joint_positions, target, rate, acceleration,
                                                     Vector6<double>::Zero(), zero);
                 forces.joints = c.joints->torques();
                 return control_ok && forces.joints.allFinite();
               });
          return nb::make_tuple(states, torques, ok, failed_step);
        }, "model"_a, "x0"_a, "controller"_a, "q_des"_a, "h"_a, "qdot_des"_a = nb::none(), "qddot_des"_a = nb::none(),
        nb::kw_only(), "control_every"_a = 1, "integrator"_a = StepIntegrator::rk4, "threads"_a = 0,
        "Closed-loop rollouts with a spart.ComputedTorque in the loop: from each flat state x0[b] (B x (13 + 2 n)), "
        "T plant steps of h seconds; every `control_every` steps the controller reads the state (its own "
        "update_kinematics) and the reference q_des[b, t] (B x T x n; qdot_des, qddot_des the same shape, None: "
        "zero) and its joint torques are held until the next control step (a free-floating base: no base force). "
        "Returns (states (B x (T + 1) x (13 + 2 n)), taum (B x T x n, the torques held over each step), ok (B,), "
        "failed_step (B,)): a row whose controller or plant step fails, or whose state stops being finite, is "
        "flagged at that step and NaN after it, the others go on. Threads as rollout (each its own copy of the "
        "controller); the same to the bit for any thread count.");

  m.def("_plant_loop_seconds", [](const PyModel& model, ArrayLike x0, ArrayLike taum, double h) {
          // the steps of rollout(x0[None], taum[None], h) in a plain C++ loop (python -m spart.bench)
          const int n = model.model().num_coordinates();
          const Input x = input(x0, "x0", state_size(n));
          const Block u = block(taum, "taum", {-1, long(n)});
          const ModelXd& mdl = model.model();
          PlantX plant(mdl);
          ForcesX forces(mdl);
          StateX s(n);
          state_from_vector(x.vec(), n, s);
          nb::gil_scoped_release release;
          const auto start = std::chrono::steady_clock::now();
          bool ok = true;
          for (std::size_t t = 0; t < u.shape[0]; ++t) {
            forces.joints = Eigen::Map<const Eigen::VectorXd>(u.data + Index(t) * n, n);
            ok = step(plant, mdl, s, h, forces, StepIntegrator::rk4) && ok;
          }
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          return ok ? seconds : std::numeric_limits<double>::quiet_NaN();
        }, "model"_a, "x0"_a, "taum"_a, "h"_a,
        "Seconds for the plant steps from x0 under taum (T x n) in a C++ loop, without storing the states "
        "(NaN if a step failed): the reference python -m spart.bench sets a rollout against.");

  m.def("forward_dynamics_batch", [](const PyModel& model, ArrayLike x, ArrayLike tau, int threads) {
          const int n = model.model().num_coordinates();
          const Index nx = state_size(n), nu = 6 + n;
          const Block xs = block(x, "x", {-1, long(nx)});
          const Index rows = Index(xs.shape[0]);
          const Block taus = block(tau, "tau", {long(rows), long(nu)});
          auto udot = new_array<double>({std::size_t(rows), std::size_t(nu)});
          auto ok = new_array<bool>({std::size_t(rows)});
          double* out = udot.data();
          bool* ok_out = ok.data();
          const ModelXd& mdl = model.model();
          for_each_state(mdl, xs, rows, thread_count(threads, rows), [&](Index r, KinematicsX& kin, DynamicsX& dyn, const auto& zero, bool state_ok) {
            Eigen::Map<const Eigen::VectorXd> t(taus.data + r * nu, nu);
            Eigen::Map<Eigen::VectorXd> o(out + r * nu, nu);
            ok_out[r] = forward_dynamics(mdl, kin, dyn, t.head<6>(), t.tail(n), Vector6<double>::Zero(), zero, o.head<6>(), o.tail(n)) &&
                        state_ok;
            if (!state_ok) o.setConstant(std::numeric_limits<double>::quiet_NaN());
          });
          return nb::make_tuple(udot, ok);
        }, "model"_a, "x"_a, "tau"_a, "threads"_a = 0,
        "Forward dynamics of B states: (udot (B x (6 + n)), ok (B,)) for the flat states x (B x (13 + 2 n)) under "
        "tau = [tau0; taum] (B x (6 + n)); ok[b] False where forward_dynamics failed or the state's quaternion "
        "is not a unit one (its row unreliable, NaN for the latter). Threads "
        "as rollout.");

  m.def("inverse_dynamics_batch", [](const PyModel& model, ArrayLike x, ArrayLike udot, int threads) {
          const int n = model.model().num_coordinates();
          const Index nx = state_size(n), nu = 6 + n;
          const Block xs = block(x, "x", {-1, long(nx)});
          const Index rows = Index(xs.shape[0]);
          const Block acc = block(udot, "udot", {long(rows), long(nu)});
          auto tau = new_array<double>({std::size_t(rows), std::size_t(nu)});
          double* out = tau.data();
          const ModelXd& mdl = model.model();
          for_each_state(mdl, xs, rows, thread_count(threads, rows), [&](Index r, KinematicsX& kin, DynamicsX& dyn, const auto& zero, bool state_ok) {
            Eigen::Map<const Eigen::VectorXd> a(acc.data + r * nu, nu);
            Eigen::Map<Eigen::VectorXd> o(out + r * nu, nu);
            inverse_dynamics(mdl, kin, dyn, a.head<6>(), a.tail(n), Vector6<double>::Zero(), zero, o.head<6>(), o.tail(n));
            if (!state_ok) o.setConstant(std::numeric_limits<double>::quiet_NaN());  // a malformed state: no forces
          });
          return tau;
        }, "model"_a, "x"_a, "udot"_a, "threads"_a = 0,
        "Inverse dynamics of B states: tau = [tau0; taum] (B x (6 + n)) for the flat states x (B x (13 + 2 n)) and "
        "accelerations udot = [u0dot; umdot] (B x (6 + n)). Threads as rollout.");
}

}  // namespace spart::python
