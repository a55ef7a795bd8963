"""The controllers from Python (docs/control.md), each checked against an independent route through
the rest of the bound API: twists from spart.jacobian with the base velocity from momentum
conservation (H from spart.generalized_inertia), torques against J^T F built in numpy, accelerations
from spart.forward_dynamics, and the zero-reaction maneuver in a spart.Plant simulation."""

import numpy as np
import pytest

import spart
from conftest import load, random_state

NPS_START = np.array([0.161, -0.694, -0.007, 1.578])  # the NPS plant loop's start (docs/nps_fss.md)


def rotation(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def rotation_vector(R):
    """The rotation vector (axis * angle) of a rotation matrix, angle < pi."""
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * (angle / (2 * np.sin(angle))) if angle > 1e-12 else w / 2


def blocks(model, data):
    """H0, H0m, Hm of spart.generalized_inertia (copies)."""
    H = spart.generalized_inertia(model, data).copy()
    return H[:6, :6], H[:6, 6:], H[6:, 6:]


def point_jacobians(model, data, body, point):
    """The inertial position of `point` (body CoM frame) and (J0, Jm) of spart.jacobian there (copies)."""
    p = spart.point_on_body(model, data, body, point).copy()  # the data's array, overwritten by the next call
    J0, Jm = spart.jacobian(model, data, body, p)
    return p, J0.copy(), Jm.copy()


@pytest.fixture
def iiwa_state(rng):
    """kuka_iiwa in a random moving state (so the generalized momentum is not zero), with its data."""
    model = load("kuka_iiwa")
    data = spart.Data(model)
    state = random_state(model, rng)
    spart.update_kinematics(model, data, *state)
    return model, data, state


# --- resolved motion rate -----------------------------------------------------------------------


def test_resolved_motion_rate_gives_the_twist_with_the_base_reaction_of_momentum_conservation(iiwa_state, rng):
    model, data, (R0, r0, qm, u0, um) = iiwa_state
    body, point = model.num_bodies - 1, np.array([0.03, -0.02, 0.1])
    H0, H0m, _ = blocks(model, data)
    M = H0 @ u0 + H0m @ um  # the generalized momentum, the base rows of H u
    assert np.linalg.norm(M) > 1.0  # a moving system: the drift term J0 H0^-1 M' counts
    _, J0, Jm = point_jacobians(model, data, body, point)
    t_des = rng.normal(size=6) * 0.2

    rmrc = spart.ResolvedMotionRate(model, body=body, point=point, damping=0.0)  # 6 rows, 7 joints: exact
    um_new = rmrc(model, data, t_des, M)
    u0_new = np.linalg.solve(H0, M - H0m @ um_new)  # the base keeps the momentum M'
    twist = J0 @ u0_new + Jm @ um_new
    # Observed error 7e-15 (|t_des| 0.8, |um| 12, cond(J*) 150, |M'| 10): 1e-11 leaves round-off a margin of
    # 1000, while the same rates without the base's reaction miss by 6.9 (asserted > 1e-2): a wrong J*, or
    # a drift term J0 H0^-1 M' left out, cannot pass.
    np.testing.assert_allclose(twist, t_des, rtol=0, atol=1e-11)
    assert np.linalg.norm(Jm @ um_new - t_des) > 1e-2
    # and it is the minimum-norm solution (no null-space motion): observed 8e-14 of |um| 12
    J_star = Jm - J0 @ np.linalg.solve(H0, H0m)
    np.testing.assert_allclose(um_new, np.linalg.pinv(J_star) @ (t_des - J0 @ np.linalg.solve(H0, M)), rtol=0, atol=1e-10)

    # base held: Jm um = t_des, the momentum ignored
    fixed = spart.ResolvedMotionRate(model, body=body, point=point, floating_base=False, damping=0.0)
    np.testing.assert_allclose(Jm @ fixed(model, data, t_des, M), t_des, rtol=0, atol=1e-11)  # observed 3e-14


def test_resolved_motion_rate_damping_rows_and_rate_limits_follow_the_formula(iiwa_state, rng):
    model, data, (R0, r0, qm, u0, um) = iiwa_state
    body, point = model.num_bodies - 1, np.zeros(3)
    H0, H0m, _ = blocks(model, data)
    M = H0 @ u0 + H0m @ um
    _, J0, Jm = point_jacobians(model, data, body, point)
    J_star = Jm - J0 @ np.linalg.solve(H0, H0m)
    t_des = rng.normal(size=6) * 0.2
    rows = np.array([0, 1, 1, 1, 0, 1.0])
    S = np.diag(rows)[rows == 1]
    lam = 0.3  # large enough that the damped solution differs from the exact one by 8 (asserted > 1e-2)
    rmrc = spart.ResolvedMotionRate(model, body=body, point=point, task_rows=rows, damping=lam)
    got = unlimited = rmrc(model, data, t_des, M)
    A = S @ J_star
    e = S @ (t_des - J0 @ np.linalg.solve(H0, M))
    want = A.T @ np.linalg.solve(A @ A.T + lam**2 * np.eye(len(A)), e)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)  # observed 1.6e-15 with |um| 1
    assert np.linalg.norm(got - np.linalg.pinv(A) @ e) > 1e-2

    # rate limits scale the whole vector: the direction is kept, the largest ratio is exactly 1
    limits = np.abs(unlimited) * np.linspace(0.2, 0.9, model.num_coordinates)
    limited = spart.ResolvedMotionRate(model, body=body, point=point, task_rows=rows, damping=lam, max_rate=limits)
    got = limited(model, data, t_des, M)
    ratio = np.max(np.abs(unlimited) / limits)  # 5: the first limit is a fifth of its rate
    np.testing.assert_allclose(got, unlimited / ratio, rtol=1e-14, atol=0)  # one division: a few ulp
    assert np.isclose(np.max(np.abs(got) / limits), 1.0, rtol=1e-14, atol=0)
    np.testing.assert_array_equal(limited.options["max_rate"], limits)


def test_resolved_motion_rate_planar_rows_on_the_nps_arm():
    model = spart.nps_arm()
    data = spart.Data(model)
    _, p_ee = model.end_effector
    spart.update_kinematics(model, data, np.eye(3), np.zeros(3), NPS_START, np.zeros(6), np.zeros(4))
    t_des = np.array([0, 0, 0.02, 0.05, -0.03, 0])  # yaw, x, y of the end-effector
    rmrc = spart.ResolvedMotionRate(model, body=4, point=p_ee, task_rows=[0, 0, 1, 1, 1, 0], damping=0.0)
    um = rmrc(model, data, t_des)  # from rest: momentum None is zero
    fbj = spart.FloatingBaseJacobian(model)
    _, J0, Jm = point_jacobians(model, data, 4, p_ee)
    u0 = -np.linalg.solve(blocks(model, data)[0], blocks(model, data)[1] @ um)
    twist = J0 @ u0 + Jm @ um
    np.testing.assert_allclose(twist[2:5], t_des[2:5], rtol=0, atol=1e-12)  # observed 4e-16 of 0.05
    fbj.update(model, data, 4, spart.point_on_body(model, data, 4, p_ee))
    np.testing.assert_allclose(fbj.base_velocity(np.zeros(6), um), u0, rtol=0, atol=1e-15)  # observed 6e-17 of 0.2


# --- the momentum map ---------------------------------------------------------------------------


def test_floating_base_jacobian_against_the_blocks_of_h(iiwa_state):
    model, data, (R0, r0, qm, u0, um) = iiwa_state
    body, point = model.num_bodies - 2, np.array([0.1, 0, 0])
    H0, H0m, _ = blocks(model, data)
    p, J0, Jm = point_jacobians(model, data, body, point)
    fbj = spart.FloatingBaseJacobian(model)
    np.testing.assert_array_equal(fbj.generalized, np.zeros((6, model.num_coordinates)))  # before update
    fbj.update(model, data, body, p)
    # H0, H0m, J0, Jm observed equal to the bit (the same sums); the solves and products observed 2e-15 at
    # most, with entries of 0.6-6 (H0 up to 17.5): 1e-12 is round-off with a margin of 500
    scale = np.abs(H0).max()
    np.testing.assert_allclose(fbj.H0, H0, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(fbj.H0m, H0m, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(fbj.J0, J0, rtol=0, atol=1e-14)
    np.testing.assert_allclose(fbj.Jm, Jm, rtol=0, atol=1e-14)
    np.testing.assert_allclose(fbj.base_response, np.linalg.solve(H0, H0m), rtol=0, atol=1e-12)
    np.testing.assert_allclose(fbj.generalized, Jm - J0 @ np.linalg.solve(H0, H0m), rtol=0, atol=1e-12)
    M = fbj.momentum(u0, um)
    np.testing.assert_allclose(M, H0 @ u0 + H0m @ um, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(fbj.base_velocity(M, um), u0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fbj.base_drift(M), np.linalg.solve(H0, M), rtol=0, atol=1e-12)
    # the twist of the moving point: J* um + J0 H0^-1 M' equals J0 u0 + Jm um
    np.testing.assert_allclose(fbj.generalized @ um + J0 @ fbj.base_drift(M), J0 @ u0 + Jm @ um, rtol=0, atol=1e-12)
    with pytest.raises(IndexError, match="body: 99 is not a body"):
        fbj.update(model, data, 99, p)


# --- reaction maneuvers ---------------------------------------------------------------------------


def nps_maneuver(**kw):
    model = spart.nps_arm()
    _, p_ee = model.end_effector
    options = dict(body=4, point=p_ee, base_rows=[0, 0, 1, 0, 0, 0], task_rows=[0, 0, 1, 1, 1, 0], max_gain=5e3)
    options.update(kw)
    return model, spart.ReactionManeuver(model, **options)


def test_desired_reaction_maneuver_imposes_the_base_rate_and_the_twist(rng):
    model, drm = nps_maneuver()
    data = spart.Data(model)
    _, p_ee = model.end_effector
    u0 = np.array([0, 0, 0.02, 0.01, -0.02, 0])  # a moving system: M' is not zero
    um = rng.normal(size=4) * 0.1
    spart.update_kinematics(model, data, np.eye(3), np.zeros(3), NPS_START, u0, um)
    H0, H0m, _ = blocks(model, data)
    M = H0 @ u0 + H0m @ um
    base_rate = np.array([0, 0, 0.01, 0, 0, 0])  # rad/s, base yaw
    t_des = np.array([0, 0, -0.02, 0.05, 0.03, 0])
    um_new = drm(model, data, base_rate, t_des, M)
    u0_new = np.linalg.solve(H0, M - H0m @ um_new)
    _, J0, Jm = point_jacobians(model, data, 4, p_ee)
    twist = J0 @ u0_new + Jm @ um_new
    # observed 2e-15 (of 0.05) for both; the maneuver is G^-1 b here (|k det G| = 1), so round-off only
    assert abs(u0_new[2] - 0.01) < 1e-13
    np.testing.assert_allclose(twist[2:5], t_des[2:5], rtol=0, atol=1e-13)
    assert drm.gain * drm.determinant_magnitude == pytest.approx(1.0, rel=1e-12)


def adjugate(G):
    """The adjugate by cofactors (defined, and continuous, where G is singular)."""
    n = len(G)
    C = np.array([[(-1) ** (i + j) * np.linalg.det(np.delete(np.delete(G, i, 0), j, 1)) for j in range(n)] for i in range(n)])
    return C.T


def test_reaction_maneuver_is_the_bounded_adjugate_near_and_at_a_singularity():
    model, drm = nps_maneuver()
    data = spart.Data(model)
    _, p_ee = model.end_effector
    t_des = np.array([0, 0, 0, 0.05, 0.05, 0])
    b = np.array([0, 0, 0.05, 0.05])  # [S0 u0_des; St t_des] at zero momentum

    def G_of(q):
        spart.update_kinematics(model, data, np.eye(3), np.zeros(3), q, np.zeros(6), np.zeros(4))
        H0, H0m, _ = blocks(model, data)
        _, J0, Jm = point_jacobians(model, data, 4, p_ee)
        response = np.linalg.solve(H0, H0m)
        return np.vstack([-response[[2]], (Jm - J0 @ response)[[2, 3, 4]]])

    # near the stretched-out singularity (q2 = 1e-4 rad): |det G| = 1.3e-6 < 1/max_gain, so k = max_gain
    G = G_of(np.array([0, 1e-4, 0, 0]))
    um = drm(model, data, None, t_des, None)
    want = np.sign(np.linalg.det(G)) * 5e3 * adjugate(G) @ b
    # observed 6e-14 of |um| = 22; the plain inverse G^-1 b is 3400 there (asserted > 2200): another answer
    np.testing.assert_allclose(um, want, rtol=0, atol=1e-9)
    assert drm.gain == 5e3 and drm.determinant_magnitude == pytest.approx(abs(np.linalg.det(G)), rel=1e-9)
    assert np.abs(np.linalg.solve(G, b)).max() > 100 * np.abs(um).max()

    # at it (q = 0, det G = 0 to round-off): still finite, max_gain adj(G) b up to the sign of det G (noise here)
    G = G_of(np.zeros(4))
    um = drm(model, data, None, t_des, None)
    assert np.all(np.isfinite(um)) and drm.determinant_magnitude < 1e-20
    np.testing.assert_allclose(np.abs(um), np.abs(5e3 * adjugate(G) @ b), rtol=1e-9, atol=0)


def simulate(model, rates, seconds=1.0, h=1e-3):
    """Velocity-level control in the plant: computed torque (floating base) tracks the joint rates
    rates(data) with K_d = 50 1/s, from a start that already moves with the first rates (and the base
    velocity of zero momentum). Returns the base angular velocities (steps x 3), the end state, and
    the end-effector's displacement."""
    data = spart.Data(model)
    _, p_ee = model.end_effector
    ct = spart.ComputedTorque(model, stiffness=0.0, damping=50.0)
    fbj = spart.FloatingBaseJacobian(model)
    plant = spart.Plant(model)
    spart.update_kinematics(model, data, np.eye(3), np.zeros(3), NPS_START, np.zeros(6), np.zeros(4))
    um0 = rates(data)
    fbj.update(model, data, 0, data.r[0])
    x = spart.state_vector(model, np.eye(3), np.zeros(3), NPS_START, fbj.base_velocity(np.zeros(6), um0), um0)
    start = spart.point_on_body(model, data, 4, p_ee).copy()
    omega = []
    for _ in range(int(round(seconds / h))):
        R0, r0, qm, u0, um = spart.state_parts(model, x)
        spart.update_kinematics(model, data, R0, r0, qm, u0, um)
        taum, _ = ct(model, data, qm, qm, rates(data), np.zeros(4))
        x = plant.step(x, h, taum)
        omega.append(np.array(spart.state_parts(model, x)[3][:3]))
    R0, r0, qm, u0, um = spart.state_parts(model, x)
    spart.forward_kinematics(model, data, R0, r0, qm)
    return np.array(omega), (R0, r0, qm, u0, um), spart.point_on_body(model, data, 4, p_ee) - start


def test_zero_reaction_maneuver_keeps_the_base_still_in_the_plant():
    model, zrm = nps_maneuver()
    _, p_ee = model.end_effector
    t_des = np.array([0, 0, 0, 0.05 * np.cos(np.pi / 6), 0.05 * np.sin(np.pi / 6), 0])  # 5 cm/s at 30 deg
    omega, (R0, r0, qm, u0, um), moved = simulate(model, lambda data: zrm(model, data, None, t_des, None))
    # Observed: |omega0| <= 9.1e-6 rad/s and a yaw of 5.5e-6 rad after 1 s, left by the computed-torque lag
    # (|um - um_des| <= 5e-3 rad/s). The same plant under resolved motion rate of the end-effector's x, y
    # alone (the base free to react) turns the base at 0.068 rad/s, a yaw of 0.066 rad (asserted > 1e-2
    # below): the bounds 1e-4 rad/s and 1e-4 rad sit between the two, 10x above what the ZRM leaves.
    assert np.abs(omega).max() < 1e-4
    assert abs(np.arctan2(R0[1, 0], R0[0, 0])) < 1e-4
    # ... while the arm moves: the end-effector travels the commanded 5 cm (observed within 2.7e-4 m, the
    # lag again) and its joints turn by up to 0.197 rad
    np.testing.assert_allclose(moved[:2], t_des[3:5] * 1.0, rtol=0, atol=2e-3)
    assert np.abs(qm - NPS_START).max() > 0.1
    # the base does translate (zero momentum, not a fixed base): observed 8.8 mm
    assert np.linalg.norm(r0) > 1e-3

    rmrc = spart.ResolvedMotionRate(model, body=4, point=p_ee, task_rows=[0, 0, 0, 1, 1, 0], damping=0.0)
    omega_rmrc, *_ = simulate(model, lambda data: rmrc(model, data, t_des))
    assert np.abs(omega_rmrc[:, 2]).max() > 1e-2


# --- transpose Jacobian ---------------------------------------------------------------------------


@pytest.mark.parametrize("floating_base", [False, True])
def test_transpose_jacobian_torques_are_the_jacobian_transpose_times_the_wrench(iiwa_state, rng, floating_base):
    model, data, (R0, r0, qm, u0, um) = iiwa_state
    body, point = model.num_bodies - 1, np.array([0.0, 0.05, 0.12])
    orientation = rotation([1, 2, 3], 0.4)
    K, D = rng.uniform(1, 50, size=6), rng.uniform(1, 20, size=6)
    tj = spart.TransposeJacobian(model, body=body, point=point, orientation=orientation, stiffness=K, damping=D,
                                 joint_damping=0.3, floating_base=floating_base)
    p, J0, Jm = point_jacobians(model, data, body, point)
    R = data.R[body] @ orientation  # the controlled frame, inertial
    R_des = rotation([0.3, -1, 0.5], 0.25) @ R
    p_des = p + np.array([0.05, -0.02, 0.03])
    t_des = rng.normal(size=6) * 0.1
    tau = tj(model, data, R_des, p_des, t_des)

    e = np.concatenate([rotation_vector(R_des @ R.T), p_des - p])
    np.testing.assert_allclose(e[:3], 0.25 * np.array([0.3, -1, 0.5]) / np.linalg.norm([0.3, -1, 0.5]), atol=1e-14)
    twist = J0 @ u0 + Jm @ um  # the frame's twist from the Jacobians, not from data.twist
    F = K * e + D * (t_des - twist)
    if floating_base:
        H0, H0m, _ = blocks(model, data)
        J = Jm - J0 @ np.linalg.solve(H0, H0m)
    else:
        J = Jm
    want = J.T @ F - 0.3 * um
    # observed 3e-14 with |tau| 12-24; the other base mode's torques differ by 21 (asserted > 1e-3), so J is
    # the one chosen
    np.testing.assert_allclose(tau, want, rtol=0, atol=1e-11 * np.abs(want).max())
    other = (Jm - J0 @ np.linalg.solve(*blocks(model, data)[:2])) if not floating_base else Jm
    assert np.abs(other.T @ F - 0.3 * um - want).max() > 1e-3


def test_transpose_jacobian_with_a_nan_pose_raises(iiwa_state):
    model, data, _ = iiwa_state
    tj = spart.TransposeJacobian(model, body=3, stiffness=np.ones(6))
    with pytest.raises(spart.DynamicsError, match="TransposeJacobian failed"):
        tj(model, data, np.full((3, 3), np.nan), np.zeros(3))


# --- computed torque -----------------------------------------------------------------------------


def test_computed_torque_gives_the_commanded_accelerations_in_forward_dynamics(iiwa_state, rng):
    model, data, (R0, r0, qm, u0, um) = iiwa_state
    n = model.num_coordinates
    Kp, Kd = rng.uniform(10, 400, size=n), 40.0
    ct = spart.ComputedTorque(model, stiffness=Kp, damping=Kd)
    q_des, qdot_des, qddot_des = qm + rng.normal(size=n) * 0.1, rng.normal(size=n) * 0.3, rng.normal(size=n)
    wF0, wFm = rng.normal(size=6), rng.normal(size=(6, model.num_links))
    command = qddot_des + Kd * (qdot_des - um) + Kp * (q_des - qm)  # um: the measured rates of the data

    taum, u0dot = ct(model, data, qm, q_des, qdot_des, qddot_des, wF0, wFm)
    np.testing.assert_allclose(ct.command, command, rtol=1e-14, atol=1e-12)
    a0, am = spart.forward_dynamics(model, data, np.zeros(6), taum, wF0, wFm)
    # |command| 28 rad/s^2; observed 2.2e-13 through the O(n) articulated-body forward dynamics, another
    # algorithm than the inverse dynamics the torques came from: 1e-9 leaves a margin of 4000
    np.testing.assert_allclose(am, command, rtol=0, atol=1e-9)
    np.testing.assert_allclose(a0, u0dot, rtol=0, atol=1e-9)
    # the wrenches are used: without them forward dynamics gives accelerations 800 rad/s^2 off
    assert np.abs(spart.forward_dynamics(model, data, np.zeros(6), taum)[1] - command).max() > 1e-3

    # base-reaction compensation: the base gets exactly the chosen acceleration, the joints the command
    # (observed 5e-13 at most)
    u0dot_des = np.array([0.01, -0.02, 0.0, 0.1, 0.0, -0.05])
    tau0, taum = ct.base_reaction(model, data, u0dot_des, qm, q_des, qdot_des, qddot_des, wF0, wFm)
    a0, am = spart.forward_dynamics(model, data, tau0, taum, wF0, wFm)
    np.testing.assert_allclose(a0, u0dot_des, rtol=0, atol=1e-9)
    np.testing.assert_allclose(am, command, rtol=0, atol=1e-9)
    tau0, taum = ct.base_reaction(model, data, None, qm, q_des, qdot_des, qddot_des)  # no reaction at all
    a0, am = spart.forward_dynamics(model, data, tau0, taum)
    np.testing.assert_allclose(a0, np.zeros(6), rtol=0, atol=1e-9)
    np.testing.assert_allclose(am, command, rtol=0, atol=1e-9)


def test_computed_torque_scalar_gains_and_failures(iiwa_state):
    model, data, (R0, r0, qm, u0, um) = iiwa_state
    n = model.num_coordinates
    ct = spart.ComputedTorque(model, stiffness=100.0, damping=20)
    np.testing.assert_array_equal(ct.options["stiffness"], np.full(n, 100.0))
    np.testing.assert_array_equal(ct.options["damping"], np.full(n, 20.0))
    with pytest.raises(spart.DynamicsError, match="ComputedTorque failed"):
        ct(model, data, qm, np.full(n, np.nan), np.zeros(n), np.zeros(n))
    with pytest.raises(spart.DynamicsError, match="base_reaction failed"):
        ct.base_reaction(model, data, None, qm, np.full(n, np.nan), np.zeros(n), np.zeros(n))
    other = spart.nps_arm()
    with pytest.raises(ValueError, match="ComputedTorque: made for a model of 8 bodies and 7 coordinates"):
        ct(other, spart.Data(other), np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4))


# --- refused options and failed calls --------------------------------------------------------------


def refused(make, message):
    with pytest.raises(ValueError) as e:
        make()
    assert str(e.value) == message


def test_refused_options_raise_the_cpp_message():
    model = spart.nps_arm()
    R = spart.ResolvedMotionRate
    refused(lambda: R(model, body=5), "ResolvedMotionRateOptions::body: not a body of the model")
    refused(lambda: R(model, body=4, point=[np.nan, 0, 0]), "ResolvedMotionRateOptions::point: must be finite")
    refused(lambda: R(model, body=4, task_rows=[0, 0, 0.5, 1, 1, 0]),
            "ResolvedMotionRateOptions::task_rows: each entry must be 0 or 1")
    refused(lambda: R(model, body=4, damping=-1e-3), "ResolvedMotionRateOptions::damping: must be finite and >= 0")
    refused(lambda: R(model, body=4, max_rate=[1, 1, 0, 1]),
            "ResolvedMotionRateOptions::max_rate: limits must be > 0 (infinity: no limit)")
    refused(lambda: R(model, body=4, max_rate=[1, 1, 1]), "max_rate: expected shape (4,), got (3,)")

    M = spart.ReactionManeuver
    refused(lambda: M(model, body=4),
            "ReactionManeuverOptions::base_rows, task_rows: the imposed rows must be as many as the joint coordinates")
    refused(lambda: M(model, body=-1, task_rows=[0, 0, 1, 1, 1, 1]), "ReactionManeuverOptions::body: not a body of the model")
    refused(lambda: M(model, body=4, base_rows=[0, 0, 2, 0, 0, 0], task_rows=[0, 0, 1, 1, 0, 0]),
            "ReactionManeuverOptions::base_rows: each entry must be 0 or 1")
    refused(lambda: M(model, body=4, base_rows=[0, 0, 1, 0, 0, 0], task_rows=[0, 0, 1, 1, 1, 0], max_gain=0),
            "ReactionManeuverOptions::max_gain: must be > 0")

    T = spart.TransposeJacobian
    refused(lambda: T(model, body=4, orientation=np.diag([1.0, 1.0, -1.0])),
            "TransposeJacobianOptions::orientation: not a rotation matrix")
    refused(lambda: T(model, body=4, stiffness=[0, 0, -1, 0, 0, 0]),
            "TransposeJacobianOptions::stiffness: gains must be finite and >= 0")
    refused(lambda: T(model, body=4, damping=[0, 0, np.inf, 0, 0, 0]),
            "TransposeJacobianOptions::damping: gains must be finite and >= 0")
    refused(lambda: T(model, body=4, joint_damping=np.nan), "TransposeJacobianOptions::joint_damping: must be finite and >= 0")

    C = spart.ComputedTorque
    refused(lambda: C(model, stiffness=-1.0), "ComputedTorqueOptions::stiffness: gains must be finite and >= 0")
    refused(lambda: C(model, damping=[1, 1, np.nan, 1]), "ComputedTorqueOptions::damping: gains must be finite and >= 0")
    refused(lambda: C(model, stiffness=[1, 2]), "stiffness: expected shape (4,), got (2,)")


def test_failed_calls_raise_dynamics_error(iiwa_state):
    model, data, _ = iiwa_state
    rmrc = spart.ResolvedMotionRate(model, body=3)
    with pytest.raises(spart.DynamicsError, match="ResolvedMotionRate failed"):
        rmrc(model, data, [np.nan, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"desired_twist: expected shape \(6,\), got \(5,\)"):
        rmrc(model, data, np.zeros(5))
    zrm = spart.ReactionManeuver(model, body=3, task_rows=[1, 1, 1, 1, 1, 1], base_rows=[0, 0, 1, 0, 0, 0])
    with pytest.raises(spart.DynamicsError, match="ReactionManeuver failed"):
        zrm(model, data, None, [0, 0, 0, np.nan, 0, 0])
    # a state the kinematics cannot follow: every controller refuses to command
    spart.update_kinematics(model, data, np.eye(3), np.zeros(3), np.full(7, np.nan), np.zeros(6), np.zeros(7))
    with pytest.raises(spart.DynamicsError):
        rmrc(model, data, np.zeros(6))
    with pytest.raises(spart.DynamicsError):
        spart.FloatingBaseJacobian(model).update(model, data, 3, np.zeros(3))
