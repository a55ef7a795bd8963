"""Analysis from Python (docs/analysis.md): the manipulability ellipsoids against numpy's SVD of
Jacobians built from spart.jacobian and spart.generalized_inertia (and against forward dynamics),
the planar 2R arm's closed forms, the workspace sweep against forward kinematics and its occupancy
grid against numpy binning, and straight paths checked with independent kinematics (on the line,
zero momentum from finite differences of the recorded states)."""

import threading
import time

import numpy as np
import pytest

import spart
from conftest import load, random_state

NPS_START = np.array([0.161, -0.694, -0.007, 1.578])
PLANAR = [0, 0, 0, 1, 1, 0]  # v_x, v_y of the twist [omega; v]


def planar_arm(links, limits=True):
    """The SPART paper's planar arm of `links` links (Table 2, as spart::planar_arm): 0.5 m, 10 kg links on a
    100 kg base, joint 1 on the base's +x face, limits +-90 deg (joint 1) and +-115 deg (the others)."""
    l, w, mass = 0.5, 0.05, 10.0
    inertia = np.diag([mass * 2 * w * w / 12, mass * (l * l + w * w) / 12, mass * (l * l + w * w) / 12])
    rows = []
    for i in range(links):
        row = dict(type="revolute", a=l, com_to_next=[l / 2, 0, 0], mass=mass, inertia=inertia)
        if limits:
            limit = np.radians(90 if i == 0 else 115)
            row.update(lower=-limit, upper=limit)
        rows.append(row)
    return spart.Model.from_dh(rows, base_mass=100.0, base_inertia=np.eye(3) * 100 * 0.75**2 * 2 / 12,
                               base_to_first_joint_p=[0.375, 0, 0])


def jacobians(model, data, body, point, rows, floating_base):
    """S Jm or S J* (J* = Jm - J0 H0^-1 H0m from the full H), and M = Hm or H* = Hm - H0m^T H0^-1 H0m."""
    p = spart.point_on_body(model, data, body, point).copy()  # the data's array, overwritten by the next call
    J0, Jm = (a.copy() for a in spart.jacobian(model, data, body, p))
    H = spart.generalized_inertia(model, data).copy()
    H0, H0m, Hm = H[:6, :6], H[:6, 6:], H[6:, 6:]
    S = np.diag(np.asarray(rows, float))[np.asarray(rows) == 1]
    if floating_base:
        return S @ (Jm - J0 @ np.linalg.solve(H0, H0m)), Hm - H0m.T @ np.linalg.solve(H0, H0m)
    return S @ Jm, Hm


def rotation_vector(R):
    """The rotation vector (axis * angle) of a rotation matrix, angle < pi."""
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * (angle / (2 * np.sin(angle))) if angle > 1e-12 else w / 2


def same_axes(axes, U):
    """Columns equal up to sign: |axes^T U| is the identity (distinct semi-axes)."""
    np.testing.assert_allclose(np.abs(axes.T @ U), np.eye(len(U)), rtol=0, atol=1e-9)


CASES = [
    ("nps", PLANAR, False),
    ("nps", PLANAR, True),
    ("nps", [0, 0, 1, 1, 1, 0], True),
    ("kuka_iiwa", [1, 1, 1, 1, 1, 1], False),
    ("kuka_iiwa", [0, 0, 0, 1, 1, 1], True),
]


@pytest.mark.parametrize("name, rows, floating_base", CASES)
def test_ellipsoids_against_numpy_svd(name, rows, floating_base, rng):
    model = spart.nps_arm() if name == "nps" else load(name)
    data = spart.Data(model)
    body = model.num_bodies - 1
    point = model.end_effector[1] if name == "nps" else np.array([0.0, 0.02, 0.1])
    analysis = spart.Manipulability(model, body=body, point=point, rows=rows, floating_base=floating_base)
    assert analysis.dimension == sum(rows)
    for _ in range(5):
        spart.update_kinematics(model, data, *random_state(model, rng))
        J, M = jacobians(model, data, body, point, rows, floating_base)
        U, s, _ = np.linalg.svd(J)
        # The same singular values by two SVDs (numpy's LAPACK, the header's Householder QR + Jacobi) with s[0]
        # up to 2: observed 5e-15, so 1e-12 s[0] leaves round-off a margin of 400; the measure observed 5e-13
        # relative (of sqrt(det), which loses digits when det is small), the axes 1e-13.
        kin = analysis.kinematic(model, data)
        np.testing.assert_allclose(kin["semi_axes"], s, rtol=0, atol=1e-12 * s[0])
        assert kin["measure"] == pytest.approx(np.sqrt(np.linalg.det(J @ J.T)), rel=1e-10)
        same_axes(kin["axes"], U)

        static = analysis.static_force(model, data)
        np.testing.assert_allclose(static["semi_axes"], 1 / s[::-1], rtol=1e-10, atol=0)  # observed 2e-14
        assert static["measure"] == pytest.approx(1 / np.prod(s), rel=1e-10)
        same_axes(static["axes"], U[:, ::-1])

        B = J @ np.linalg.inv(M)  # accelerations per unit joint torque from rest
        Ub, sb, _ = np.linalg.svd(B)
        dyn = analysis.dynamic(model, data)
        # B through a numpy inverse of M: observed 1e-14 relative (2e-12 of semi-axes up to 1e3 for the light
        # iiwa links), the measure 4e-14 relative
        np.testing.assert_allclose(dyn["semi_axes"], sb, rtol=0, atol=1e-10 * sb[0])
        assert dyn["measure"] == pytest.approx(np.prod(sb), rel=1e-9)
        same_axes(dyn["axes"], Ub)


def test_floating_dynamic_ellipsoid_is_that_of_forward_dynamics_from_rest(rng):
    """B's columns as the accelerations the point gets from unit joint torques from rest (spart.forward_dynamics,
    the base free): no H* involved."""
    model = spart.nps_arm()
    data = spart.Data(model)
    _, p_ee = model.end_effector
    analysis = spart.Manipulability(model, body=4, point=p_ee, rows=PLANAR, floating_base=True)
    spart.update_kinematics(model, data, np.eye(3), np.zeros(3), NPS_START, np.zeros(6), np.zeros(4))
    p = spart.point_on_body(model, data, 4, p_ee).copy()
    J0, Jm = (a.copy() for a in spart.jacobian(model, data, 4, p))
    columns = []
    for i in range(4):
        u0dot, umdot = spart.forward_dynamics(model, data, np.zeros(6), np.eye(4)[i])
        columns.append((J0 @ u0dot + Jm @ umdot)[3:5])  # at rest the point's acceleration is J udot
    sb = np.linalg.svd(np.array(columns).T, compute_uv=False)
    dyn = analysis.dynamic(model, data)
    np.testing.assert_allclose(dyn["semi_axes"], sb, rtol=1e-10, atol=0)  # observed 4e-15 relative
    # with the base held the ellipsoid is another one: its small semi-axis 1.4 % (3e-3) off, 1e7 times the
    # tolerance above
    held = spart.Manipulability(model, body=4, point=p_ee, rows=PLANAR).dynamic(model, data)
    assert np.abs(held["semi_axes"] - sb).max() > 1e-3


def test_planar_2r_closed_forms():
    model = planar_arm(2)
    data = spart.Data(model)
    _, p_ee = model.end_effector
    analysis = spart.Manipulability(model, body=2, point=p_ee, rows=PLANAR)
    for q1, q2 in [(0.3, 0.7), (-1.0, 1.5), (0.2, -2.0), (1.4, 0.05), (0.0, np.pi / 2)]:
        spart.forward_kinematics(model, data, np.eye(3), np.zeros(3), [q1, q2])
        spart.link_inertias(model, data)
        # km = l1 l2 |sin q2| (SPART paper Eq. 51 for a 2R arm); observed 2e-16 of 0.25
        assert analysis.kinematic(model, data)["measure"] == pytest.approx(0.25 * abs(np.sin(q2)), rel=1e-12, abs=1e-15)
    # stretched out: the lost semi-axis is round-off (eps |J|, not sqrt(eps) |J| = 1e-8; observed exactly 0),
    # the other the norm of J's columns (l1 + l2, l2) = sqrt(1.25); the static ellipse is unbounded along the
    # lost one (observed inf)
    spart.forward_kinematics(model, data, np.eye(3), np.zeros(3), [0.4, 0.0])
    kin = analysis.kinematic(model, data)
    assert kin["semi_axes"][1] < 1e-15 and kin["measure"] < 1e-15
    assert kin["semi_axes"][0] == pytest.approx(np.sqrt(1.25), rel=1e-14)
    static = analysis.static_force(model, data)
    assert static["semi_axes"][0] > 1e14 and static["semi_axes"][1] == pytest.approx(1 / np.sqrt(1.25), rel=1e-14)


def test_manipulability_refusals_and_failures():
    model = spart.nps_arm()

    def refused(message, **kw):
        with pytest.raises(ValueError) as e:
            spart.Manipulability(model, **kw)
        assert str(e.value) == message

    refused("ManipulabilityOptions::body: not a body of the model", body=5)
    refused("ManipulabilityOptions::point: must be finite", body=4, point=[0, np.inf, 0])
    refused("ManipulabilityOptions::rows: each entry must be 0 or 1", body=4, rows=[0, 0, 0, 1, 0.5, 0])
    refused("ManipulabilityOptions::rows: select at least one row", body=4, rows=np.zeros(6))
    refused("rows: expected shape (6,), got (3,)", body=4, rows=[1, 1, 0])
    analysis = spart.Manipulability(model, body=4)
    np.testing.assert_array_equal(analysis.options["rows"], [0, 0, 0, 1, 1, 1])  # the C++ default
    data = spart.Data(model)
    spart.update_kinematics(model, data, np.eye(3), np.zeros(3), [0, np.nan, 0, 0], np.zeros(6), np.zeros(4))
    for method in (analysis.kinematic, analysis.static_force, analysis.dynamic):
        with pytest.raises(spart.DynamicsError, match="Manipulability"):
            method(model, data)
    other = load("kuka_iiwa")
    with pytest.raises(ValueError, match="Manipulability: made for a model of 5 bodies and 4 coordinates"):
        analysis.kinematic(other, spart.Data(other))


# --- fixed-vehicle workspace ----------------------------------------------------------------------


def test_joint_space_grid_order_and_limits():
    model = spart.nps_arm()
    grid = spart.JointSpaceGrid(model, 4)
    assert grid.size == 4**4 and grid.samples_per_joint == 4
    lower, upper = model.limits["lower"], model.limits["upper"]
    values = [np.linspace(lower[j], upper[j], 4) for j in range(4)]
    for k in (0, 1, 5, 77, 255):
        digits = [(k // 4**j) % 4 for j in range(4)]  # joint 1 the fastest digit
        np.testing.assert_allclose(grid.sample(k), [values[j][digits[j]] for j in range(4)], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(grid.sample(0), lower)
    np.testing.assert_allclose(grid.sample(255), upper, rtol=0, atol=1e-15)
    # a joint without limits sweeps [-pi, pi), the end left out
    free = spart.JointSpaceGrid(planar_arm(2, limits=False), 4)
    np.testing.assert_allclose([free.sample(k)[0] for k in range(4)], [-np.pi, -np.pi / 2, 0, np.pi / 2], atol=1e-15)
    with pytest.raises(IndexError, match="k: 256 is not a sample"):
        grid.sample(256)
    with pytest.raises(ValueError, match="samples: expected 2 or more per joint, got 1"):
        spart.JointSpaceGrid(model, 1)


def test_sweep_workspace_points_are_forward_kinematics_of_the_samples():
    model = spart.nps_arm()
    data = spart.Data(model)
    _, p_ee = model.end_effector
    grid = spart.JointSpaceGrid(model, 4)
    R0 = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])  # the base turned by 90 deg and moved
    r0 = np.array([1.0, 2.0, 0.5])
    points, qm = spart.sweep_workspace(model, grid, 4, p_ee, R0, r0, return_joints=True)
    assert points.shape == (256, 3) and qm.shape == (256, 4)
    for k in range(grid.size):
        np.testing.assert_array_equal(qm[k], grid.sample(k))
        spart.forward_kinematics(model, data, R0, r0, qm[k])
        # the same forward kinematics through another entry point: observed equal to the bit
        np.testing.assert_allclose(points[k], spart.point_on_body(model, data, 4, p_ee), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(spart.sweep_workspace(model, grid, 4, p_ee, R0, r0), points)
    assert np.allclose(points[:, 2], 0.5)  # the plane of the arm, lifted with the base
    with pytest.raises(ValueError, match="grid: 256 samples, more than max_samples = 100"):
        spart.sweep_workspace(model, grid, 4, p_ee, max_samples=100)
    with pytest.raises(IndexError, match="body: 5 is not a body"):
        spart.sweep_workspace(model, grid, 5, p_ee)
    with pytest.raises(ValueError, match="JointSpaceGrid: made for a model of 5 bodies"):
        spart.sweep_workspace(planar_arm(2), grid, 2, p_ee)


def test_workspace_occupancy_against_numpy_binning_and_manipulability():
    model = planar_arm(3)
    data = spart.Data(model)
    _, p_ee = model.end_effector
    grid = spart.JointSpaceGrid(model, 13)  # 2197 samples
    x0, y0, cell, nx, ny = -0.5, -1.0, 0.1, 22, 16  # covers part of the reach (1.875 m): some samples fall out
    analysis = spart.Manipulability(model, body=3, point=p_ee, rows=PLANAR)
    out = spart.workspace_occupancy(model, grid, 3, p_ee, x0, y0, cell, nx, ny, manipulability=analysis)
    points, qm = spart.sweep_workspace(model, grid, 3, p_ee, return_joints=True)
    i = np.floor((points[:, 0] - x0) / cell)
    j = np.floor((points[:, 1] - y0) / cell)
    inside = (i >= 0) & (j >= 0) & (i < nx) & (j < ny)
    assert out["samples"] == grid.size and out["inside"] == inside.sum()
    assert 0 < inside.sum() < grid.size
    occupied = np.zeros((ny, nx), bool)
    occupied[j[inside].astype(int), i[inside].astype(int)] = True
    np.testing.assert_array_equal(out["occupied"], occupied)
    padded = np.pad(occupied, 1)
    neighbours = padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    np.testing.assert_array_equal(out["boundary"], occupied & ~neighbours)
    assert 0 < out["boundary"].sum() < occupied.sum()  # an outline, not every cell
    np.testing.assert_allclose(out["x"], x0 + (np.arange(nx) + 0.5) * cell, rtol=0, atol=1e-15)
    np.testing.assert_allclose(out["y"], y0 + (np.arange(ny) + 0.5) * cell, rtol=0, atol=1e-15)

    # km per cell: the largest sqrt(det(J J^T)) of its samples, J from spart.jacobian (base held)
    km = np.zeros((ny, nx))
    for k in np.flatnonzero(inside):
        spart.forward_kinematics(model, data, np.eye(3), np.zeros(3), qm[k])
        spart.link_inertias(model, data)  # jacobians() forms H too
        J, _ = jacobians(model, data, 3, p_ee, PLANAR, False)
        km[int(j[k]), int(i[k])] = max(km[int(j[k]), int(i[k])], np.sqrt(max(np.linalg.det(J @ J.T), 0)))
    # det(J J^T) against the product of singular values: observed 1e-15 absolute (km up to 0.65 m^2); the
    # sqrt of a det near 0 loses half the digits, hence 1e-7 absolute
    np.testing.assert_allclose(out["km"], km, rtol=1e-10, atol=1e-7)
    assert "km" not in spart.workspace_occupancy(model, grid, 3, p_ee, x0, y0, cell, nx, ny)
    with pytest.raises(ValueError, match="cell: expected a positive cell size"):
        spart.workspace_occupancy(model, grid, 3, p_ee, x0, y0, 0.0, nx, ny)
    with pytest.raises(ValueError, match="nx, ny: expected 1 or more cells"):
        spart.workspace_occupancy(model, grid, 3, p_ee, x0, y0, cell, 0, ny)


def test_workspace_sweep_releases_the_gil():
    model = spart.nps_arm()
    _, p_ee = model.end_effector
    grid = spart.JointSpaceGrid(model, 36)  # 1.7 M samples, 0.23 s here (14 ns per sample)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    begin = time.perf_counter()
    spart.workspace_occupancy(model, grid, 4, p_ee, -3, -3, 0.05, 120, 120)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [k for k in ticks if begin < k < end]
    # with the GIL held the counter would not tick at all during the call; released, it ticks every ~1 ms
    assert end - begin > 0.05 and len(during) >= 5, (end - begin, len(during))


# --- straight paths --------------------------------------------------------------------------------


def check_on_line(model, result, path_tolerance):
    """Each recorded state's point by forward kinematics: equal to the recorded point and on the line."""
    data = spart.Data(model)
    body = model.num_bodies - 1
    _, p_ee = model.end_effector
    d = (result["end"] - result["start"]) / np.linalg.norm(result["end"] - result["start"])
    worst = 0.0
    for s, p, x in zip(result["s"], result["points"], result["states"]):
        R0, r0, qm, u0, um = spart.state_parts(model, x)
        assert not u0.any() and not um.any()  # configurations at rest
        spart.forward_kinematics(model, data, R0, r0, qm)
        here = spart.point_on_body(model, data, body, p_ee).copy()
        np.testing.assert_allclose(here, p, rtol=0, atol=1e-14)
        e = here - result["start"]
        worst = max(worst, np.linalg.norm(e - e.dot(d) * d))
    assert worst <= path_tolerance
    return worst


def test_straight_paths_of_the_2r_arm_base_held_closed_forms():
    model = planar_arm(2)
    path = spart.StraightPath(model, body=2, point=model.end_effector[1], floating_base=False, rows=[1, 1, 0])
    joint1 = np.array([0.375, 0, 0])
    data = spart.Data(model)
    q = np.array([0.0, np.pi / 2])
    spart.forward_kinematics(model, data, np.eye(3), np.zeros(3), q)
    start = spart.point_on_body(model, data, 2, model.end_effector[1]).copy()
    radial = (start - joint1) / np.linalg.norm(start - joint1)

    out = path.run(model, np.eye(3), np.zeros(3), q, radial, record=True)
    # outward: the stretched-out singularity. The rate bound (100 rad/m) is crossed where
    # |sin q2| < r / (l1 l2 100) = 0.04, so |q2| ends between 0.03 and 0.05 rad, short of the full
    # reach 1 m by l (1 - cos(q2 / 2)) < 3e-4 m (observed: q2 = 0.0383 rad, 1.8e-4 m short)
    assert out["stop"] == spart.PathStop.singularity
    assert 0.03 < abs(out["qm"][1]) < 0.05
    reach = np.linalg.norm(out["end"] - joint1)
    assert 1 - 3e-4 < reach <= 1.0
    assert out["distance"] == pytest.approx(reach - np.linalg.norm(start - joint1), abs=1e-9)
    # the base held: no base motion at all
    np.testing.assert_array_equal(out["R0"], np.eye(3))
    np.testing.assert_array_equal(out["r0"], np.zeros(3))
    assert check_on_line(model, out, 1e-4) < 1e-4  # observed 4e-16 m (a radial line: the feedback is exact)

    out = path.run(model, np.eye(3), np.zeros(3), q, -radial)
    # inward: the elbow's limit, q2 = 115 deg (bisection to 1e-3 * 2^-30 m of path: 1e-12), at the reach
    # sqrt(2 l^2 (1 + cos 115 deg)) of the closed form; observed 2.6e-13 rad and 1.1e-13 m
    assert out["stop"] == spart.PathStop.joint_limit and out["joint"] == 1
    assert out["qm"][1] == pytest.approx(np.radians(115), abs=1e-9)
    assert np.linalg.norm(out["end"] - joint1) == pytest.approx(np.sqrt(2 * 0.25 * (1 + np.cos(np.radians(115)))), abs=1e-9)
    assert "s" not in out


def test_straight_path_floating_base_keeps_zero_momentum():
    model = spart.nps_arm()
    data = spart.Data(model)
    _, p_ee = model.end_effector
    h = 1e-3
    path = spart.StraightPath(model, body=4, point=p_ee, rows=[1, 1, 0], step=h)
    direction = [np.cos(np.radians(120)), np.sin(np.radians(120)), 0]
    out = path.run(model, np.eye(3), np.zeros(3), NPS_START, direction, record=True)
    assert out["stop"] in (spart.PathStop.singularity, spart.PathStop.joint_limit)
    assert out["distance"] > 0.1 and out["steps"] == len(out["s"]) - 1
    assert 0 <= out["distance"] - out["s"][-1] < h  # and the part of a step the bisection located
    assert check_on_line(model, out, 1e-4) < 1e-4  # observed 2.8e-10 m over the 0.84 m to a joint limit
    np.testing.assert_allclose(np.diff(out["s"]), h, rtol=0, atol=1e-15)
    assert np.linalg.norm(out["r0"]) > 1e-3  # the base moved (it floats): observed 0.11 m

    # The configuration's rate per metre of path from the recorded states (the algorithm's own rates are not
    # returned): central differences over +-h and +-2h, Richardson-combined to fourth order, of qm, r0 and
    # of the base attitude (the rotation vectors of R0(s+h) R0(s-h)^T). With these rates the system's linear
    # momentum and its angular momentum about its centre of mass (per metre of path) must vanish.
    parts = [tuple(np.array(a) for a in spart.state_parts(model, x)) for x in out["states"]]  # copies: kept

    def rates(k, j):  # [omega (base frame); r0'] and qm' from the states k - j, k + j
        (Ra, ra, qa, _, _), (Rb, rb, qb, _, _) = parts[k - j], parts[k + j]
        omega = rotation_vector(Rb @ Ra.T) / (2 * j * h)
        return np.concatenate([parts[k][0].T @ omega, (rb - ra) / (2 * j * h)]), (qb - qa) / (2 * j * h)

    def momentum(k, u0, um):
        R, r, q = parts[k][:3]
        spart.update_kinematics(model, data, R, r, q, u0, um)
        c = spart.center_of_mass(model, data).copy()
        return np.concatenate([spart.linear_momentum(model, data), spart.angular_momentum(model, data, c)])

    worst, second_order, held = 0.0, 0.0, np.inf
    for k in range(2, len(parts) - 2, 5):
        (u0_h, um_h), (u0_2h, um_2h) = rates(k, 1), rates(k, 2)
        u0, um = (4 * u0_h - u0_2h) / 3, (4 * um_h - um_2h) / 3
        worst = max(worst, np.abs(momentum(k, u0, um)).max())
        second_order = max(second_order, np.abs(momentum(k, u0_h, um_h)).max())
        held = min(held, np.abs(momentum(k, np.zeros(6), um)).max())  # the same joint rates, base held
    # Observed: 2.1e-8 (kg m or kg m^2 per m of path) with the fourth-order rates, against 3.1e-4 for the
    # plain +-h differences (their h^2 truncation: it quarters when h halves, checked by hand) and at least
    # 53 for the same joint rates with the base held. The bound 1e-6 is 50 times the observed: a base
    # velocity 1e-7 off (scaled by 1 + 1e-7) already gives 1.5e-5 and fails, one that does not respond 53.
    assert worst < 1e-6 and held > 10, (worst, second_order, held)

    fixed = spart.StraightPath(model, body=4, point=p_ee, rows=[1, 1, 0], floating_base=False)
    other = fixed.run(model, np.eye(3), np.zeros(3), NPS_START, direction)
    assert np.linalg.norm(other["end"] - out["end"]) > 1e-2  # the base held: the line ends 1.4 m away


def test_straight_path_options_and_special_starts():
    model = spart.nps_arm()
    _, p_ee = model.end_effector

    def refused(message, **kw):
        with pytest.raises(ValueError) as e:
            spart.StraightPath(model, **kw)
        assert str(e.value) == message

    refused("StraightPathOptions::body: not a body of the model", body=7)
    refused("StraightPathOptions::point: must be finite", body=4, point=[np.nan, 0, 0])
    refused("StraightPathOptions::rows: each entry must be 0 or 1", body=4, rows=[1, 2, 0])
    refused("StraightPathOptions::rows: follow at least one row", body=4, rows=[0, 0, 0])
    refused("StraightPathOptions::step: must be finite and > 0", body=4, step=0.0)
    refused("StraightPathOptions::max_distance: must be finite and >= 0", body=4, max_distance=np.inf)
    refused("StraightPathOptions::max_joint_rate: must be > 0", body=4, max_joint_rate=0.0)
    refused("StraightPathOptions::path_tolerance: must be > 0", body=4, path_tolerance=-1e-4)
    refused("StraightPathOptions::feedback: must be finite and >= 0", body=4, feedback=np.nan)
    refused("StraightPathOptions::refinements: must be >= 0", body=4, refinements=-1)
    path = spart.StraightPath(model, body=4, point=p_ee, rows=[1, 1, 0], max_distance=0.05)
    assert path.options["max_distance"] == 0.05 and path.options["refinements"] == 30
    with pytest.raises(ValueError, match="direction: expected a finite direction"):
        path.run(model, np.eye(3), np.zeros(3), NPS_START, [0, 0, 1])  # z is not followed
    # the whole max_distance travelled: 5 cm, in 50 steps of 1 mm
    out = path.run(model, np.eye(3), np.zeros(3), NPS_START, [0, 1, 0])
    assert out["stop"] == spart.PathStop.distance and out["steps"] == 50
    assert out["distance"] == pytest.approx(0.05, abs=1e-9)  # the point's travel: observed 2e-11 short
    # a start outside the joint limits stops at once
    out = path.run(model, np.eye(3), np.zeros(3), [2.0, 0, 0, 0], [0, 1, 0])
    assert out["stop"] == spart.PathStop.joint_limit and out["distance"] == 0 and out["joint"] == 0
