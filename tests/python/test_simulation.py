"""The plant from Python: steps, their linearization, rollouts and batched dynamics on C++
threads (the same to the bit for any thread count, failures flagged per row, the GIL
released)."""

import threading
import time

import numpy as np
import pytest

import spart
from conftest import load, random_state


def states(model, rng, rows):
    return np.array([spart.state_vector(model, *random_state(model, rng)) for _ in range(rows)])


def test_state_vector_round_trip(rng):
    model = load("kuka_iiwa")
    R0, r0, qm, u0, um = random_state(model, rng)
    x = spart.state_vector(model, R0, r0, qm, u0, um)
    assert x.shape == (spart.state_size(model),) == (13 + 2 * 7,)
    back = spart.state_parts(model, x)
    for a, b in zip(back, (R0, r0, qm, u0, um)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


def test_rollout_rows_are_the_plant_steps_to_the_bit(rng):
    model = load("kuka_iiwa")
    x0 = states(model, rng, 3)
    taum = rng.normal(size=(3, 20, 7))
    tau0 = rng.normal(size=(3, 20, 6))
    out, ok, failed = spart.rollout(model, x0, taum, 1e-3, tau0=tau0, threads=1)
    assert out.shape == (3, 21, spart.state_size(model)) and ok.all() and (failed == -1).all()
    plant = spart.Plant(model)
    for b in range(3):
        x = x0[b]
        assert np.array_equal(out[b, 0], x)
        for t in range(20):
            x = plant.step(x, 1e-3, taum[b, t], tau0=tau0[b, t])
            assert np.array_equal(out[b, t + 1], x), (b, t)
    euler, _, _ = spart.rollout(model, x0, taum, 1e-3, tau0=tau0, integrator=spart.StepIntegrator.semi_implicit_euler)
    x = plant.step(x0[0], 1e-3, taum[0, 0], tau0=tau0[0, 0], integrator=spart.StepIntegrator.semi_implicit_euler)
    assert np.array_equal(euler[0, 1], x)


def test_rollouts_equal_for_one_and_two_threads_and_a_failure_stays_in_its_row(rng):
    model = load("ManiSat_2Arm_2_2")
    n = model.num_coordinates
    x0 = states(model, rng, 9)
    taum = rng.normal(size=(9, 50, n))
    taum[4, 17] = np.nan  # row 4 fails at step 17
    one = spart.rollout(model, x0, taum, 1e-3, threads=1)
    two = spart.rollout(model, x0, taum, 1e-3, threads=2)
    many = spart.rollout(model, x0, taum, 1e-3, threads=5)
    for a, b in ((one, two), (one, many)):
        assert np.array_equal(a[0], b[0], equal_nan=True)
        assert np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])
    states_, ok, failed = one
    assert list(np.flatnonzero(~ok)) == [4] and failed[4] == 17 and (np.delete(failed, 4) == -1).all()
    assert np.isfinite(states_[4, :18]).all() and np.isnan(states_[4, 18:]).all()
    assert np.isfinite(np.delete(states_, 4, axis=0)).all()


def test_a_python_thread_runs_while_a_rollout_does(rng):
    model = load("kuka_iiwa")
    x0 = states(model, rng, 2)
    taum = np.zeros((2, 20000, 7))
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    start = time.perf_counter()
    spart.rollout(model, x0[:1], taum[:1], 1e-3, threads=1)  # warm-up, and how long one takes
    single = time.perf_counter() - start
    t.start()
    begin = time.perf_counter()
    spart.rollout(model, x0, taum, 1e-3, threads=1)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [k for k in ticks if begin < k < end]
    # with the GIL held the counter would not tick at all during the call (~2x `single` long)
    assert end - begin > 0.05 and len(during) >= 5, (single, end - begin, len(during))


def test_batched_dynamics_against_single_calls(rng):
    model = load("kuka_iiwa")
    data = spart.Data(model)
    x = states(model, rng, 6)
    tau = rng.normal(size=(6, 13))
    udot, ok = spart.forward_dynamics_batch(model, x, tau, threads=2)
    assert ok.all()
    back = spart.inverse_dynamics_batch(model, x, udot, threads=2)
    np.testing.assert_allclose(back, tau, rtol=0, atol=1e-9 * np.abs(tau).max())
    for b in range(6):
        R0, r0, qm, u0, um = spart.state_parts(model, x[b])
        spart.update_kinematics(model, data, R0, r0, qm, u0, um)
        single = np.r_[spart.forward_dynamics(model, data, tau[b, :6], tau[b, 6:])]
        np.testing.assert_allclose(udot[b], single, rtol=0, atol=1e-12 * np.abs(single).max())
    bad = x.copy()
    bad[2, 5] = np.inf
    _, ok = spart.forward_dynamics_batch(model, bad, tau)
    assert list(np.flatnonzero(~ok)) == [2]


def tangent_difference(model, xa, xb):
    """xb - xa in the tangent [dtheta (base frame); dr0; dqm; du0; dum]."""
    n = model.num_coordinates
    qa, qb = xa[:4], xb[:4]
    # vector part of conj(qa) * qb, doubled: the small rotation from a to b in a's frame
    w1, v1 = qa[0], -qa[1:]
    w2, v2 = qb[0], qb[1:]
    v = w1 * v2 + w2 * v1 + np.cross(v1, v2)
    return np.r_[2 * v, xb[4:7] - xa[4:7], xb[7 : 7 + n] - xa[7 : 7 + n], xb[7 + n :] - xa[7 + n :]]


def tangent_move(model, x, d):
    n = model.num_coordinates
    w, v = x[0], x[1:4]
    half = d[:3] / 2
    dq = np.r_[1.0, half]
    q = np.r_[w * dq[0] - v @ dq[1:], w * dq[1:] + dq[0] * v + np.cross(v, dq[1:])]
    q /= np.linalg.norm(q)
    return np.r_[q, x[4:7] + d[3:6], x[7 : 7 + n] + d[6 : 6 + n], x[7 + n :] + d[6 + n :]]


@pytest.mark.parametrize("integrator", [spart.StepIntegrator.rk4, spart.StepIntegrator.semi_implicit_euler])
def test_linearize_step_against_finite_differences_of_the_step(rng, integrator):
    model = load("kuka_iiwa")
    n = model.num_coordinates
    data = spart.Data(model)
    plant = spart.Plant(model)
    x = states(model, rng, 1)[0]
    tau = rng.normal(size=6 + n)
    h = 0.01
    x_next, A, B = [a.copy() for a in spart.linearize_step(model, data, x, h, tau[6:], tau0=tau[:6], integrator=integrator)]
    assert np.array_equal(x_next, plant.step(x, h, tau[6:], tau0=tau[:6], integrator=integrator))
    e = 1e-6

    def step(x_, t_):
        return plant.step(x_, h, t_[6:], tau0=t_[:6], integrator=integrator)

    nx = 12 + 2 * n
    fdA = np.zeros((nx, nx))
    for k in range(nx):
        d = np.zeros(nx)
        d[k] = e
        fdA[:, k] = (tangent_difference(model, x_next, step(tangent_move(model, x, d), tau))
                     - tangent_difference(model, x_next, step(tangent_move(model, x, -d), tau))) / (2 * e)
    fdB = np.zeros((nx, 6 + n))
    for k in range(6 + n):
        d = np.zeros(6 + n)
        d[k] = e
        fdB[:, k] = (tangent_difference(model, x_next, step(x, tau + d))
                     - tangent_difference(model, x_next, step(x, tau - d))) / (2 * e)
    # central differences of a step: truncation ~ e^2 = 1e-12, round-off ~ 1e-16 / e = 1e-10 per entry
    errA = np.abs(A - fdA).max() / max(1, np.abs(A).max())
    errB = np.abs(B - fdB).max() / max(1, np.abs(B).max())
    assert errA < 1e-8 and errB < 1e-8, (errA, errB)


def test_rollout_inputs_checked(rng):
    model = spart.nps_arm()
    x0 = states(model, rng, 2)
    with pytest.raises(ValueError, match=r"taum: expected shape \(2, \*, 4\), got \(3, 5, 4\)"):
        spart.rollout(model, x0, np.zeros((3, 5, 4)), 1e-3)
    with pytest.raises(ValueError, match=r"x0: expected shape \(\*, 21\)"):
        spart.rollout(model, x0[:, :5], np.zeros((2, 5, 4)), 1e-3)
    with pytest.raises(ValueError, match="h: expected a positive step"):
        spart.rollout(model, x0, np.zeros((2, 5, 4)), 0.0)
    with pytest.raises(ValueError, match="threads"):
        spart.rollout(model, x0, np.zeros((2, 5, 4)), 1e-3, threads=-1)


def test_closed_loop_rollout_is_the_python_loop_to_the_bit_and_tracks(rng):
    model = load("kuka_iiwa")
    n = model.num_coordinates
    x0 = states(model, rng, 3)
    x0[:, 13 + n : 13 + 2 * n] = 0.0  # joints at rest
    x0[:, 7 + n : 13 + n] = 0.0  # base at rest
    steps, every, h = 400, 5, 1e-3
    target = x0[:, 7 : 7 + n] + 0.2
    q_des = np.repeat(target[:, None, :], steps, axis=1)
    controller = spart.ComputedTorque(model, stiffness=400.0, damping=40.0)
    out, taum, ok, failed = spart.rollout_computed_torque(model, x0, controller, q_des, h, control_every=every, threads=1)
    assert ok.all() and (failed == -1).all()
    assert out.shape == (3, steps + 1, 13 + 2 * n) and taum.shape == (3, steps, n)
    # the same loop in Python with the bound controller and plant
    data, plant = spart.Data(model), spart.Plant(model)
    x = x0[1].copy()
    for t in range(steps):
        if t % every == 0:
            spart.update_kinematics(model, data, *spart.state_parts(model, x))
            tau, _ = controller(model, data, x[7 : 7 + n], q_des[1, t], np.zeros(n), np.zeros(n))
        assert np.array_equal(taum[1, t], tau), t
        x = plant.step(x, h, tau)
        assert np.array_equal(out[1, t + 1], x), t
    # 20 rad/s critically damped: after 0.4 s (8 time constants) the error is below 1e-2 of the 0.2 rad step
    assert np.abs(out[:, -1, 7 : 7 + n] - target).max() < 2e-3
    two = spart.rollout_computed_torque(model, x0, controller, q_des, h, control_every=every, threads=2)
    assert all(np.array_equal(a, b) for a, b in zip((out, taum, ok, failed), two))
    # a row whose reference is not finite fails alone, at its first control step
    bad = q_des.copy()
    bad[2, 100:] = np.nan
    out, taum, ok, failed = spart.rollout_computed_torque(model, x0, controller, bad, h, control_every=every)
    assert list(ok) == [True, True, False] and failed[2] == 100
    assert np.isnan(out[2, 101:]).all() and np.isfinite(out[2, :101]).all() and np.isfinite(out[:2]).all()
    with pytest.raises(ValueError, match="control_every"):
        spart.rollout_computed_torque(model, x0, controller, q_des, h, control_every=0)
    with pytest.raises(ValueError, match="made for a model"):
        spart.rollout_computed_torque(spart.nps_arm(), x0, controller, q_des, h)


def test_malformed_states_and_steps_are_refused(rng):
    model = load("kuka_iiwa")
    n = model.num_coordinates
    plant = spart.Plant(model)
    x = states(model, rng, 1)[0]
    zero_q = x.copy()
    zero_q[:4] = 0.0
    with pytest.raises(ValueError, match=r"x: the quaternion x\[0:4\] has norm 0.000000, not 1"):
        plant.step(zero_q, 1e-3)
    with pytest.raises(ValueError, match="h: expected a positive step"):
        plant.step(x, 0.0)
    with pytest.raises(TypeError):  # tau0 by keyword only: (taum, tau0) cannot be swapped by position
        plant.step(x, 1e-3, np.zeros(n), np.zeros(6))
    with pytest.raises(ValueError, match="R0: not a rotation"):
        spart.state_vector(model, 5 * np.eye(3), np.zeros(3), np.zeros(n))
    with pytest.raises(ValueError, match="R0: not a rotation"):
        spart.state_vector(model, -np.eye(3), np.zeros(3), np.zeros(n))
    # in batches the malformed row is flagged, the others computed
    x0 = np.stack([x, zero_q, x])
    out, ok, failed = spart.rollout(model, x0, np.zeros((3, 5, n)), 1e-3)
    assert list(ok) == [True, False, True] and failed[1] == 0 and np.isnan(out[1, 1:]).all()
    udot, ok = spart.forward_dynamics_batch(model, x0, np.zeros((3, 6 + n)))
    assert list(ok) == [True, False, True] and np.isnan(udot[1]).all()
    assert np.isnan(spart.inverse_dynamics_batch(model, x0, np.zeros((3, 6 + n)))[1]).all()
