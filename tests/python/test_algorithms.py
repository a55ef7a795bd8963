"""The bound algorithms against independent routes: finite differences of the bound calls,
H u' + C u = tau, FD after ID, H^-1 H = I; inputs checked with a clear message."""

import numpy as np
import pytest

import spart
from conftest import load, random_state

MODELS = ["kuka_iiwa", "ManiSat_2Arm_2_2", "SC_3DoF"]


def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def expm_so3(phi):
    """Rodrigues: exp([phi x])."""
    t = np.linalg.norm(phi)
    if t < 1e-300:
        return np.eye(3)
    k = skew(phi / t)
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


def at_state(model, data, state):
    spart.update_kinematics(model, data, *state)


def moved(state, delta):
    """The configuration moved along the tangent delta = [dtheta (base frame); dr0; dqm]."""
    R0, r0, qm, u0, um = state
    return R0 @ expm_so3(delta[:3]), r0 + delta[3:6], qm + delta[6:], u0, um


@pytest.fixture(params=MODELS)
def system(request, rng):
    model = load(request.param)
    return model, spart.Data(model), random_state(model, rng)


def test_equation_of_motion_holds_across_the_calls(system, rng):
    model, data, state = system
    n = model.num_coordinates
    at_state(model, data, state)
    tau0, taum = rng.normal(size=6), rng.normal(size=n)
    wF0, wFm = rng.normal(size=6), rng.normal(size=(6, model.num_links))
    u0dot, umdot = [a.copy() for a in spart.forward_dynamics(model, data, tau0, taum, wF0, wFm)]
    H = spart.generalized_inertia(model, data).copy()
    C = spart.convective_inertia(model, data).copy()
    N = spart.natural_orthogonal_complement(model, data).copy()
    u = np.r_[state[3], state[4]]
    udot = np.r_[u0dot, umdot]
    # H udot + C u = tau + N^T w (the wrenches at the CoMs, inertial)
    w = np.r_[wF0, wFm.T.ravel()]
    rhs = np.r_[tau0, taum] + N.T @ w
    assert np.abs(H @ udot + C @ u - rhs).max() <= 1e-9 * np.abs(rhs).max()
    # inverse dynamics gives back the forces (FD after ID is the identity)
    t0, tm = spart.inverse_dynamics(model, data, u0dot, umdot, wF0, wFm)
    assert np.abs(np.r_[t0, tm] - np.r_[tau0, taum]).max() <= 1e-9 * np.abs(np.r_[tau0, taum]).max()
    assert np.allclose(H, H.T, rtol=0, atol=1e-12 * np.abs(H).max())
    Hinv = spart.inverse_generalized_inertia(model, data)
    # cond(H) reaches ~3e4 on these states: 1e-10 of the identity leaves room above round-off
    assert np.abs(Hinv @ H - np.eye(6 + n)).max() < 1e-10


def test_floating_inverse_dynamics_is_forward_dynamics_without_base_forces(system, rng):
    model, data, state = system
    n = model.num_coordinates
    at_state(model, data, state)
    taum = rng.normal(size=n)
    u0dot, umdot = [a.copy() for a in spart.forward_dynamics(model, data, np.zeros(6), taum)]
    fu0dot, ftaum = spart.floating_inverse_dynamics(model, data, umdot)
    np.testing.assert_allclose(ftaum, taum, rtol=0, atol=1e-9 * np.abs(taum).max())
    np.testing.assert_allclose(fu0dot, u0dot, rtol=0, atol=1e-9 * np.abs(u0dot).max())


def test_jacobian_against_finite_differences_of_the_point(system):
    model, data, state = system
    body = model.num_bodies - 1
    local = np.array([0.05, -0.02, 0.1])
    at_state(model, data, state)
    J0, Jm = [a.copy() for a in spart.jacobian(model, data, body, spart.point_on_body(model, data, body, local))]
    J = np.hstack([J0, Jm])
    # the point's velocity along u = e_k: central differences along the tangent that u moves
    h = 1e-6
    n = model.num_coordinates
    for k in range(6 + n):
        # u0 = [w (base frame); r0dot (inertial)]: the same tangent as moved() for the base
        delta = np.zeros(6 + n)
        delta[k] = h
        points = []
        for s in (1, -1):
            spart.forward_kinematics(model, data, *moved(state, s * delta)[:3])
            points.append(spart.point_on_body(model, data, body, local).copy())
        v = (points[0] - points[1]) / (2 * h)
        # central differences: error ~ h^2 |p'''| ~ 1e-12 m/s; round-off ~ 1e-16 / 1e-6 = 1e-10
        assert np.abs(J[3:, k] - v).max() < 1e-8, k


def test_twists_are_n_times_u(system):
    model, data, state = system
    at_state(model, data, state)
    N = spart.natural_orthogonal_complement(model, data)
    t = N @ np.r_[state[3], state[4]]
    np.testing.assert_allclose(t.reshape(-1, 6), data.twist, rtol=0, atol=1e-12 * np.abs(t).max())


def test_ndot_against_finite_differences_of_n(system, rng):
    model, data, state = system
    at_state(model, data, state)
    Ndot = spart.natural_orthogonal_complement_derivative(model, data).copy()
    u = np.r_[state[3], state[4]]
    h = 1e-6
    Ns = []
    for s in (1, -1):
        spart.update_kinematics(model, data, *moved(state, s * h * u))
        Ns.append(spart.natural_orthogonal_complement(model, data).copy())
    fd = (Ns[0] - Ns[1]) / (2 * h)
    assert np.abs(Ndot - fd).max() < 1e-7 * max(1, np.abs(Ndot).max())


def test_kinetic_energy_and_momentum_from_h(system):
    model, data, state = system
    at_state(model, data, state)
    H = spart.generalized_inertia(model, data)
    u = np.r_[state[3], state[4]]
    assert spart.kinetic_energy(model, data) == pytest.approx(0.5 * u @ H @ u, rel=1e-12)
    # the base rows of H u: angular momentum about r0 (base frame) and linear momentum
    Hu = H @ u
    np.testing.assert_allclose(spart.linear_momentum(model, data), Hu[3:6], rtol=1e-11, atol=1e-13)
    L = state[0].T @ spart.angular_momentum(model, data, state[1])
    np.testing.assert_allclose(L, Hu[:3], rtol=1e-11, atol=1e-13)


def central(f, x0, h):
    cols = []
    for k in range(len(x0)):
        e = np.zeros(len(x0))
        e[k] = h
        cols.append((f(x0 + e) - f(x0 - e)) / (2 * h))
    return np.array(cols).T


def test_inverse_dynamics_derivatives_against_finite_differences(system, rng):
    model, data, state = system
    n = model.num_coordinates
    u0dot, umdot = rng.normal(size=6), rng.normal(size=n)
    wFm = rng.normal(size=(6, model.num_links))
    at_state(model, data, state)
    dq, du, dudot = [a.copy() for a in spart.inverse_dynamics_derivatives(model, data, u0dot, umdot, None, wFm)]

    def tau_at(delta=None, u=None, udot=None):
        s = moved(state, delta) if delta is not None else state
        if u is not None:
            s = s[:3] + (u[:6], u[6:])
        a = np.r_[u0dot, umdot] if udot is None else udot
        spart.update_kinematics(model, data, *s)
        return np.r_[spart.inverse_dynamics(model, data, a[:6], a[6:], None, wFm)]

    h = 1e-6
    scale = max(1.0, np.abs(dq).max(), np.abs(du).max())
    # central differences: truncation ~ h^2 = 1e-12, round-off ~ 1e-16 |tau| / h ~ 1e-10 of the
    # scale (measured up to 6e-10 relative in the forward-dynamics twin below): 1e-8 leaves ~20 x
    assert np.abs(dq - central(lambda d: tau_at(delta=d), np.zeros(6 + n), h)).max() < 1e-8 * scale
    assert np.abs(du - central(lambda u: tau_at(u=u), np.r_[state[3], state[4]], h)).max() < 1e-8 * scale
    assert np.abs(dudot - central(lambda a: tau_at(udot=a), np.r_[u0dot, umdot], h)).max() < 1e-8 * scale


def test_forward_dynamics_derivatives_against_finite_differences(system, rng):
    model, data, state = system
    n = model.num_coordinates
    tau0, taum = rng.normal(size=6), rng.normal(size=n)
    at_state(model, data, state)
    dq, du, dtau = [a.copy() for a in spart.forward_dynamics_derivatives(model, data, tau0, taum)]

    def udot_at(delta=None, u=None, tau=None):
        s = moved(state, delta) if delta is not None else state
        if u is not None:
            s = s[:3] + (u[:6], u[6:])
        t = np.r_[tau0, taum] if tau is None else tau
        spart.update_kinematics(model, data, *s)
        return np.r_[spart.forward_dynamics(model, data, t[:6], t[6:])]

    h = 1e-6
    scale = max(1.0, np.abs(dq).max(), np.abs(du).max(), np.abs(dtau).max())
    # measured up to 6e-10 of the scale on these models and states: 1e-8 leaves ~17 x
    assert np.abs(dq - central(lambda d: udot_at(delta=d), np.zeros(6 + n), h)).max() < 1e-8 * scale
    assert np.abs(du - central(lambda u: udot_at(u=u), np.r_[state[3], state[4]], h)).max() < 1e-8 * scale
    assert np.abs(dtau - central(lambda t: udot_at(tau=t), np.r_[tau0, taum], h)).max() < 1e-8 * scale


def test_results_are_the_workspaces_arrays_read_only():
    model = spart.nps_arm()
    data = spart.Data(model)
    at_state(model, data, (np.eye(3), np.zeros(3), np.zeros(4), np.zeros(6), np.zeros(4)))
    a = spart.generalized_inertia(model, data)
    assert not a.flags.writeable
    assert a is spart.generalized_inertia(model, data)  # the same array, refreshed
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    kept = a.copy()
    del data  # the arrays stay valid after their workspace is gone
    assert np.array_equal(a, kept)


def test_inputs_any_layout_and_type_same_result(rng):
    model = load("kuka_iiwa")
    data = spart.Data(model)
    R0, r0, qm, u0, um = random_state(model, rng)
    at_state(model, data, (R0, r0, qm, u0, um))
    base = spart.generalized_inertia(model, data).copy()
    variants = [
        (np.asfortranarray(R0), list(r0), qm, u0.reshape(6, 1), um),
        (R0.T.copy().T, r0.reshape(3, 1), np.repeat(qm, 2)[::2], u0, um.tolist()),
    ]
    for v in variants:
        at_state(model, data, v)
        assert np.array_equal(spart.generalized_inertia(model, data), base)
    # float32 and int input convert
    spart.forward_kinematics(model, data, np.eye(3, dtype=np.float32), np.zeros(3, dtype=int), np.zeros(7))


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda m, d: spart.forward_kinematics(m, d, np.eye(3), np.zeros(2), np.zeros(7)), r"r0: expected shape \(3,\), got \(2,\)"),
        (lambda m, d: spart.forward_kinematics(m, d, np.eye(2), np.zeros(3), np.zeros(7)), r"R0: expected shape \(3, 3\), got \(2, 2\)"),
        (lambda m, d: spart.forward_dynamics(m, d, np.zeros(6), np.zeros(6)), r"taum: expected shape \(7,\), got \(6,\)"),
        (lambda m, d: spart.inverse_dynamics(m, d, np.zeros(6), np.zeros(7), None, np.zeros((6, 6))), r"wFm: expected shape \(6, 7\), got \(6, 6\)"),
        (lambda m, d: spart.jacobian(m, d, 9, np.zeros(3)), r"body: 9 is not a body"),
        (lambda m, d: spart.generalized_inertia(spart.nps_arm(), d), r"data: made for a model of 8 bodies and 7 coordinates"),
    ],
)
def test_wrong_shapes_are_refused_with_expected_and_got(call, message, rng):
    model = load("kuka_iiwa")
    data = spart.Data(model)
    spart.update_kinematics(model, data, *random_state(model, rng))
    with pytest.raises((ValueError, IndexError), match=message):
        call(model, data)


def test_wrong_dtypes_are_refused():
    model = spart.nps_arm()
    data = spart.Data(model)
    with pytest.raises(TypeError, match="r0: expected real numbers, got an array of dtype complex128"):
        spart.forward_kinematics(model, data, np.eye(3), np.zeros(3) * 1j, np.zeros(4))
    with pytest.raises(TypeError, match="qm: expected real numbers"):
        spart.forward_kinematics(model, data, np.eye(3), np.zeros(3), ["a", "b", "c", "d"])


def test_non_finite_input_follows_the_cpp_call(rng):
    model = spart.nps_arm()
    data = spart.Data(model)
    at_state(model, data, (np.eye(3), np.zeros(3), np.zeros(4), np.zeros(6), np.zeros(4)))
    # forward dynamics returns false in C++: DynamicsError here
    with pytest.raises(spart.DynamicsError, match="forward_dynamics failed"):
        spart.forward_dynamics(model, data, np.full(6, np.nan), np.zeros(4))
    assert issubclass(spart.DynamicsError, ArithmeticError)
    # inverse dynamics has no failure: non-finite in, non-finite out
    t0, tm = spart.inverse_dynamics(model, data, np.full(6, np.inf), np.zeros(4))
    assert not np.isfinite(t0).all()


def test_unaligned_and_record_field_inputs_are_converted(rng):
    model = load("kuka_iiwa")
    data = spart.Data(model)
    state = random_state(model, rng)
    spart.update_kinematics(model, data, *state)
    H = spart.generalized_inertia(model, data).copy()
    qm = state[2]
    buffer = np.zeros(8 * qm.size + 1, dtype=np.uint8)
    unaligned = np.frombuffer(buffer.data, dtype=np.float64, count=qm.size, offset=1)  # a packet's payload
    assert not unaligned.flags.aligned
    buffer[1:] = np.frombuffer(qm.tobytes(), dtype=np.uint8)
    record = np.zeros(qm.size, dtype=[("t", np.float32), ("q", np.float64)])  # stride 12 bytes
    record["q"] = qm
    for q in (unaligned, record["q"]):
        spart.update_kinematics(model, data, state[0], state[1], q, state[3], state[4])
        assert np.array_equal(spart.generalized_inertia(model, data), H)


def test_calls_refuse_a_workspace_without_the_kinematics_they_need(rng):
    model = load("kuka_iiwa")
    data = spart.Data(model)
    with pytest.raises(ValueError, match="generalized_inertia: the workspace holds no poses .* call spart.update_kinematics"):
        spart.generalized_inertia(model, data)
    R0, r0, qm, u0, um = random_state(model, rng)
    spart.forward_kinematics(model, data, R0, r0, qm)
    spart.jacobian(model, data, 1, np.zeros(3))  # poses suffice
    with pytest.raises(ValueError, match="forward_dynamics: the workspace holds no inertias .*, twists"):
        spart.forward_dynamics(model, data, np.zeros(6), np.zeros(7))
    spart.update_kinematics(model, data, R0, r0, qm, u0, um)
    spart.forward_dynamics(model, data, np.zeros(6), np.zeros(7))
    spart.forward_kinematics(model, data, R0, r0, qm)  # a new pose: the twists are stale again
    with pytest.raises(ValueError, match="convective_inertia: the workspace holds no inertias"):
        spart.convective_inertia(model, data)


def test_models_load_from_path_objects_and_warn_at_the_callers_line():
    import pathlib
    import warnings

    from conftest import MODELS

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spart.Model.from_urdf(pathlib.Path(MODELS) / "SC_3DoF.urdf")
    assert caught and all(w.filename == __file__ for w in caught)
