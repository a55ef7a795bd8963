"""Time per call from Python: spart against Pinocchio's Python package (`pin`) on the same model.

    python -m spart.bench [--json] [--rounds R] [--calls K] [--filter REGEX] [--no-pinocchio]

Models: chain7 (the 7-joint chain of `spart bench`, docs/performance.md), kuka_iiwa (its URDF,
shipped with the package) and `one_body` (a base alone: the cost of a call itself, reported as
the algorithm `overhead`). Pinocchio gets the same model, converted body by body (a free-flyer
whose frame is spart's base frame, gravity off), and the same state in its coordinates. Each
algorithm is one Python call per library where both have one (spart's dynamics calls run on
kinematics updated by `update_kinematics` first, which is timed with them):

    kinematics      forward_kinematics                        | forwardKinematics(q)
    jacobian        forward_kinematics + jacobian              | computeJointJacobians + getJointJacobian
    H               forward_kinematics + link_inertias + H     | crba
    id              update_kinematics + inverse_dynamics       | rnea
    fd              update_kinematics + forward_dynamics       | aba
    id_derivatives  update_kinematics + ..._derivatives        | computeRNEADerivatives
    fd_derivatives  update_kinematics + ..._derivatives        | computeABADerivatives
    overhead        inverse_dynamics alone on one_body         | rnea on a free-flyer alone

Rollouts (per plant step, RK4 at 1 kHz, chain7 and kuka_iiwa), reported with `library` spart
unless said:

    rollout           spart.rollout of 1 state, 1 thread (from Python, the whole call)
    rollout_cpp_loop  the same steps in a plain C++ loop (no states stored): the reference
    rollout_4x1       4 states on 1 thread   | rollout_4x2   4 states on 2 threads (per step of all)
    python_loop       a Python loop of RK4 on pin.aba and pin.integrate (library pinocchio): what
                      one spart.rollout call replaces

Rounds interleave the libraries; a round times K calls and reports the mean per call; min_ns and
median_ns are over the rounds. --json prints {"results": [{"model", "algo", "library", "min_ns",
"median_ns"}, ...], "machine": ...} like `spart bench --json`.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import statistics
import sys
import time
import warnings
from importlib import resources

import numpy as np

import spart

ALGORITHMS = ["kinematics", "jacobian", "H", "id", "fd", "id_derivatives", "fd_derivatives"]


def chain_model(n=7):
    """The chain of `spart bench` (src/bench/include/spart/bench/chain.hpp): n revolute joints
    in a line along x, axes alternating z, y, z, ...; base 100 kg, links 10 kg, 0.4 m."""
    base_mass, half, m, length, r = 100.0, 0.5, 10.0, 0.4, 0.05
    axial, transverse = 0.5 * m * r * r, m * (3 * r * r + length * length) / 12

    def turn(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])

    inf = float("inf")
    bodies = [dict(parent=-1, joint="fixed", coordinate=-1, axis=[0, 0, 1], R_joint=np.eye(3), p_joint=np.zeros(3),
                   R_com=np.eye(3), p_com=np.zeros(3), mass=base_mass, inertia=np.eye(3) * base_mass / 6 * 4 * half * half,
                   lower=-inf, upper=inf, velocity=inf, effort=inf, name="base")]
    for i in range(1, n + 1):
        angle = 0.0 if i == 1 else (-1.0 if i % 2 == 0 else 1.0) * np.pi / 2
        bodies.append(dict(parent=i - 1, joint="revolute", coordinate=i - 1, axis=[0, 0, 1], R_joint=turn(angle),
                           p_joint=[half if i == 1 else 0.5 * length, 0, 0], R_com=np.eye(3), p_com=[0.5 * length, 0, 0],
                           mass=m, inertia=np.diag([axial, transverse, transverse]), lower=-inf, upper=inf,
                           velocity=inf, effort=inf, name=f"link{i}", joint_name=f"joint{i}"))
    return spart.Model.from_bodies(f"chain{n}", bodies)


def one_body_model():
    b = chain_model(1).body(0)
    return spart.Model.from_bodies("one_body", [b])


def kuka_model():
    path = resources.files("spart") / "models" / "kuka_iiwa.urdf"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", spart.ModelWarning)
        return spart.Model.from_urdf(str(path))


def state(model, seed=7):
    """A fixed state (the same for both libraries)."""
    rng = np.random.default_rng(seed)
    n = model.num_coordinates
    angle = 0.3
    R0 = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    return dict(R0=R0, r0=np.array([0.1, -0.2, 0.3]), qm=rng.uniform(-1, 1, n), u0=rng.normal(size=6) * 0.2,
                um=rng.normal(size=n) * 0.5, udot=rng.normal(size=6 + n), tau=rng.normal(size=6 + n))


# --- spart ----------------------------------------------------------------------------------
def spart_calls(model):
    d = spart.Data(model)
    s = state(model)
    R0, r0, qm, u0, um = s["R0"], s["r0"], s["qm"], s["u0"], s["um"]
    a0, am = s["udot"][:6].copy(), s["udot"][6:].copy()
    t0, tm = s["tau"][:6].copy(), s["tau"][6:].copy()
    last = model.num_bodies - 1
    tip = np.zeros(3)
    fk, uk = spart.forward_kinematics, spart.update_kinematics
    li, gi = spart.link_inertias, spart.generalized_inertia
    jac, idyn, fdyn = spart.jacobian, spart.inverse_dynamics, spart.forward_dynamics
    idd, fdd = spart.inverse_dynamics_derivatives, spart.forward_dynamics_derivatives

    def kinematics():
        fk(model, d, R0, r0, qm)

    def jacobian():
        fk(model, d, R0, r0, qm)
        jac(model, d, last, tip)

    def H():
        fk(model, d, R0, r0, qm)
        li(model, d)
        gi(model, d)

    def id_():
        uk(model, d, R0, r0, qm, u0, um)
        idyn(model, d, a0, am)

    def fd():
        uk(model, d, R0, r0, qm, u0, um)
        fdyn(model, d, t0, tm)

    def id_derivatives():
        uk(model, d, R0, r0, qm, u0, um)
        idd(model, d, a0, am)

    def fd_derivatives():
        uk(model, d, R0, r0, qm, u0, um)
        fdd(model, d, t0, tm)

    def overhead():  # one call: the binding's own cost on a model with next to nothing to compute
        idyn(model, d, a0, am)

    fk(model, d, R0, r0, qm)
    tip = spart.point_on_body(model, d, last, np.zeros(3)).copy()
    uk(model, d, R0, r0, qm, u0, um)
    return dict(overhead=overhead, kinematics=kinematics, jacobian=jacobian, H=H, id=id_, fd=fd, id_derivatives=id_derivatives,
                fd_derivatives=fd_derivatives)


# --- Pinocchio ------------------------------------------------------------------------------
def pinocchio_model(pin, model):
    """The same system in Pinocchio: a free-flyer at spart's base frame, one joint per moving
    body (its moved joint frame), each body's inertia at its CoM frame; no gravity."""
    pm = pin.Model()
    pm.gravity = pin.Motion.Zero()
    joint, com = [0] * model.num_bodies, [None] * model.num_bodies
    base = model.body(0)
    joint[0] = pm.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    com[0] = pin.SE3.Identity()
    pm.appendBodyToJoint(joint[0], pin.Inertia(base["mass"], np.zeros(3), base["inertia"]), com[0])
    v_index = [0] * model.num_coordinates
    for i in range(1, model.num_bodies):
        b = model.body(i)
        p = b["parent"]
        frame = com[p] * pin.SE3(b["R_joint"], b["p_joint"])
        inertia = pin.Inertia(b["mass"], np.zeros(3), b["inertia"])
        if b["joint"] != "fixed":
            axis = np.asarray(b["axis"])
            if b["joint"] == "revolute":
                jm = pin.JointModelRZ() if np.array_equal(axis, [0, 0, 1]) else pin.JointModelRevoluteUnaligned(axis)
            else:
                jm = pin.JointModelPZ() if np.array_equal(axis, [0, 0, 1]) else pin.JointModelPrismaticUnaligned(axis)
            joint[i] = pm.addJoint(joint[p], jm, frame, f"body{i}")
            com[i] = pin.SE3(b["R_com"], b["p_com"])
            v_index[b["coordinate"]] = pm.joints[joint[i]].idx_v
        else:
            joint[i] = joint[p]
            com[i] = frame * pin.SE3(b["R_com"], b["p_com"])
        pm.appendBodyToJoint(joint[i], inertia, com[i])
    return pm, joint, v_index


def pinocchio_calls(pin, model):
    pm, joint, v_index = pinocchio_model(pin, model)
    pd = pm.createData()
    s = state(model)
    n = model.num_coordinates
    R0, r0 = s["R0"], s["r0"]
    q = np.zeros(pm.nq)
    q[0:3] = r0
    q[3:7] = pin.Quaternion(R0).coeffs()
    v_index = np.asarray(v_index, dtype=int)
    q[7 + v_index - 6] = s["qm"]  # revolute and prismatic joints: one q per v
    # v = T u (docs/dynamics.md): [R0^T r0dot; w0; um]; a and tau of the right size
    v = np.zeros(pm.nv)
    v[0:3] = R0.T @ s["u0"][3:]
    v[3:6] = s["u0"][:3]
    v[v_index] = s["um"]
    a = np.array(s["udot"])
    tau = np.array(s["tau"])
    last = joint[-1]
    fk, jj, gj = pin.forwardKinematics, pin.computeJointJacobians, pin.getJointJacobian
    crba, rnea, aba = pin.crba, pin.rnea, pin.aba
    rd, ad = pin.computeRNEADerivatives, pin.computeABADerivatives
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def kinematics():
        fk(pm, pd, q)

    def jacobian():
        jj(pm, pd, q)
        gj(pm, pd, last, frame)

    return dict(kinematics=kinematics, jacobian=jacobian, H=lambda: crba(pm, pd, q), id=lambda: rnea(pm, pd, q, v, a),
                fd=lambda: aba(pm, pd, q, v, tau), id_derivatives=lambda: rd(pm, pd, q, v, a),
                fd_derivatives=lambda: ad(pm, pd, q, v, tau))


# --- rollouts -------------------------------------------------------------------------------
def rollout_cases(pin, name, model, steps):
    """(model, algo, library, f, per): f() runs `per` plant steps (the time is reported per step)."""
    n = model.num_coordinates
    s = state(model)
    x0 = spart.state_vector(model, s["R0"], s["r0"], s["qm"], s["u0"], s["um"])
    h = 1e-3
    taum = np.tile(s["tau"][6:] * 0.1, (1, steps, 1))
    four_x0, four_taum = np.stack([x0] * 4), np.concatenate([taum] * 4)
    loop = spart._spart._plant_loop_seconds
    cases = [
        (name, "rollout", "spart", lambda: spart.rollout(model, x0[None], taum, h, threads=1), steps),
        (name, "rollout_cpp_loop", "spart", lambda: loop(model, x0, taum[0], h), steps),
        (name, "rollout_4x1", "spart", lambda: spart.rollout(model, four_x0, four_taum, h, threads=1), 4 * steps),
        (name, "rollout_4x2", "spart", lambda: spart.rollout(model, four_x0, four_taum, h, threads=2), 4 * steps),
    ]
    python_steps = max(1, steps // 20)
    if pin:
        pm, joint, v_index = pinocchio_model(pin, model)
        pd = pm.createData()
        q = np.zeros(pm.nq)
        q[0:3] = s["r0"]
        q[3:7] = pin.Quaternion(s["R0"]).coeffs()
        q[7 + np.asarray(v_index, dtype=int) - 6] = s["qm"]
        v = np.zeros(pm.nv)
        tau = np.zeros(pm.nv)
        tau[np.asarray(v_index, dtype=int)] = taum[0, 0]
        aba, integrate = pin.aba, pin.integrate

        def python_loop_pin():
            qq, vv = q.copy(), v.copy()
            for _ in range(python_steps):
                a1 = aba(pm, pd, qq, vv, tau).copy()
                v2 = vv + h / 2 * a1
                a2 = aba(pm, pd, integrate(pm, qq, h / 2 * vv), v2, tau).copy()
                v3 = vv + h / 2 * a2
                a3 = aba(pm, pd, integrate(pm, qq, h / 2 * v2), v3, tau).copy()
                v4 = vv + h * a3
                a4 = aba(pm, pd, integrate(pm, qq, h * v3), v4, tau).copy()
                qq = integrate(pm, qq, h / 6 * (vv + 2 * v2 + 2 * v3 + v4))
                vv = vv + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)

        cases.append((name, "python_loop", "pinocchio", python_loop_pin, python_steps))
    return cases


# --- timing ---------------------------------------------------------------------------------
def per_call_ns(f, calls):
    start = time.perf_counter_ns()
    for _ in range(calls):
        f()
    return (time.perf_counter_ns() - start) / calls


def run(rounds=7, calls=2000, pattern=None, with_pinocchio=True, with_rollouts=True, rollout_steps=2000):
    pin = None
    if with_pinocchio:
        try:
            import pinocchio as pin  # noqa: F811
        except ImportError:
            print("spart.bench: Pinocchio's Python package (pin) is not installed: spart alone "
                  "(pip install pin==4.1.0, or --no-pinocchio to say so)", file=sys.stderr)
            pin = None
    models = {"chain7": chain_model(7), "kuka_iiwa": kuka_model()}
    cases = []  # (model, algo, library, callable)
    for name, model in models.items():
        ours = spart_calls(model)
        theirs = pinocchio_calls(pin, model) if pin else {}
        for algo in ALGORITHMS:
            cases.append((name, algo, "spart", ours[algo]))
            if algo in theirs:
                cases.append((name, algo, "pinocchio", theirs[algo]))
    one = one_body_model()
    cases.append(("one_body", "overhead", "spart", spart_calls(one)["overhead"]))
    if pin:
        cases.append(("one_body", "overhead", "pinocchio", pinocchio_calls(pin, one)["id"]))
    cases = [c + (1,) for c in cases]  # (model, algo, library, f, steps per call)
    if with_rollouts:
        for name, model in models.items():
            cases += rollout_cases(pin, name, model, rollout_steps)
    if pattern:
        cases = [c for c in cases if re.search(pattern, f"{c[0]}/{c[1]}/{c[2]}")]
    times = {c[:3]: [] for c in cases}

    def time_case(c, k):
        if c[1] == "rollout_cpp_loop":  # timed in C++
            return c[3]() * 1e9 / c[4]
        return per_call_ns(c[3], k) / c[4]

    for c in cases:
        time_case(c, 1 if c[4] > 1 else max(1, calls // 10))  # warm-up
    for _ in range(rounds):
        for c in cases:  # interleaved: each round times every case once
            times[c[:3]].append(time_case(c, 1 if c[4] > 1 else calls))
    results = [dict(model=m, algo=a, library=lib, min_ns=min(t), median_ns=statistics.median(t))
               for (m, a, lib), t in times.items()]
    return results, (pin.__version__ if pin else None)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m spart.bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--rounds", type=int, default=7, help="interleaved rounds (default 7)")
    parser.add_argument("--calls", type=int, default=2000, help="calls per round and case (default 2000)")
    parser.add_argument("--filter", default=None, help="regular expression on MODEL/ALGO/LIBRARY")
    parser.add_argument("--no-pinocchio", action="store_true", help="time spart alone")
    parser.add_argument("--no-rollouts", action="store_true", help="leave out the rollouts")
    parser.add_argument("--steps", type=int, default=2000, help="plant steps per rollout (default 2000)")
    args = parser.parse_args(argv)
    if args.rounds < 1 or args.calls < 1:
        parser.error("--rounds and --calls must be at least 1")
    if args.steps < 20:
        parser.error("--steps must be at least 20")
    results, pin_version = run(args.rounds, args.calls, args.filter, not args.no_pinocchio, not args.no_rollouts,
                               args.steps)
    machine = dict(python=platform.python_version(), machine=platform.machine(), processor=platform.processor(),
                   cpus=os.cpu_count(), spart=spart.__version__, pinocchio=pin_version, numpy=np.__version__)
    if args.json:
        json.dump(dict(results=results, machine=machine), sys.stdout, indent=1)
        print()
        return 0
    by = {(r["model"], r["algo"], r["library"]): r for r in results}
    print(f"{'model':10} {'algorithm':16} {'spart min':>10} {'median':>10} {'pin min':>10} {'median':>10} {'ratio':>6}")
    for m, a in dict.fromkeys((r["model"], r["algo"]) for r in results):
        ours, theirs = by.get((m, a, "spart")), by.get((m, a, "pinocchio"))
        cell = lambda r: f"{r['min_ns']:10.0f} {r['median_ns']:10.0f}" if r else f"{'':10} {'':10}"  # noqa: E731
        ratio = f"{ours['min_ns'] / theirs['min_ns']:.2f}" if ours and theirs else ""
        print(f"{m:10} {a:16} {cell(ours)} {cell(theirs)} {ratio:>6}")
    print("(ns per call from Python, per plant step for the rollouts; ratio = spart min / Pinocchio min)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
