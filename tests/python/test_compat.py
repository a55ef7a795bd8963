"""spart.compat: SPART's MATLAB functions, run as a SPART script, against SPART's own numbers."""

import gc
import warnings

import numpy as np
import pytest

import spart
from spart import compat
from conftest import REFERENCE, _quiet, load, model_path, random_state, reference

FILES = ["kuka_iiwa", "SC_3DoF", "ManiSat_2Arm_2_2", "DH_planar_4R"]
URDF_FILES = FILES[:3]

# The C++ reference tests' bounds: max|actual - expected| <= rel * max|expected|.
KINEMATICS_REL = 1e-10
DYNAMICS_REL = 1e-9
KINEMATIC_OUTPUTS = {
    "RJ", "RL", "rJ", "rL", "e", "g", "Bij", "Bi0", "P0", "pm", "t0", "tL", "t0dot", "tLdot",
    "I0", "Im", "N", "Ndot", "r_com", "J0", "Jm", "J0dot", "Jmdot",
}  # fmt: skip
STACKS = {"RJ", "RL", "Im", "Mm_tilde"}  # (3, 3, n) here, (n, 3, 3) in the files: per link


def near_relative(actual, expected, rel):
    actual, expected = np.asarray(actual, dtype=float), np.asarray(expected, dtype=float)
    assert actual.shape == expected.shape, f"shape {actual.shape} vs expected {expected.shape}"
    scale = np.max(np.abs(expected), initial=0.0)
    err = np.max(np.abs(actual - expected), initial=0.0)
    return err <= rel * scale + 1e-300, f"max abs error {err:.3g} > {rel} * max|expected| ({scale:.3g})"


def robot_of(name, builder):
    """The robot of a reference file: by SPART's own builder, or from the file's robot member."""
    ref = reference(name)
    if builder == "member":
        with _quiet():
            return compat.robot_from_json(ref["robot"])
    if name == "DH_planar_4R":
        return compat.DH_Serial2robot(ref["meta"]["DH_data"])[0]
    with _quiet():
        return compat.urdf2robot(model_path(name))[0]


def spart_script(robot, R0, r0, qm, u0, um, u0dot, umdot, wF0, wFm, tau0, taum):
    """SPART's calls in a script's order; returns every output by the reference file's name."""
    RJ, RL, rJ, rL, e, g = compat.Kinematics(R0, r0, qm, robot)
    Bij, Bi0, P0, pm = compat.DiffKinematics(R0, r0, rL, e, g, robot)
    t0, tL = compat.Velocities(Bij, Bi0, P0, pm, u0, um, robot)
    I0, Im = compat.I_I(R0, RL, robot)
    M0_tilde, Mm_tilde = compat.MCB(I0, Im, Bij, Bi0, robot)
    H0, H0m, Hm = compat.GIM(M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot)
    C0, C0m, Cm0, Cm = compat.CIM(t0, tL, I0, Im, M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot)
    t0dot, tLdot = compat.Accelerations(t0, tL, P0, pm, Bi0, Bij, u0, um, u0dot, umdot, robot)
    tau0_ID, taum_ID = compat.ID(wF0, wFm, t0, tL, t0dot, tLdot, P0, pm, I0, Im, Bij, Bi0, robot)
    u0dot_FD, umdot_FD = compat.FD(tau0, taum, wF0, wFm, t0, tL, P0, pm, I0, Im, Bij, Bi0, u0, um, robot)
    taum_FID, u0dot_FID = compat.Floating_ID(wF0, wFm, Mm_tilde, H0, t0, tL, P0, pm, I0, Im, Bij, Bi0, u0, um, umdot, robot)
    n = robot.n_links_joints
    J0, Jm = compat.Jacob(rL[:, n - 1], r0, rL, P0, pm, n, robot)
    J0dot, Jmdot = compat.Jacobdot(rL[:, n - 1], tL[:, n - 1], r0, t0, rL, tL, P0, pm, n, robot)
    N = compat.NOC(r0, rL, P0, pm, robot)
    Ndot = compat.NOCdot(r0, t0, rL, tL, P0, pm, robot)
    r_com = compat.Center_of_Mass(r0, rL, robot)
    H_NOC = compat.GIM_NOC(N, I0, Im, robot)
    C_NOC = compat.CIM_NOC(N, Ndot, t0, tL, I0, Im, robot)
    inputs = ("robot", "R0", "r0", "qm", "u0", "um", "u0dot", "umdot", "wF0", "wFm", "tau0", "taum", "n")
    return {k: v for k, v in locals().items() if k not in inputs and k != "inputs"}


def inputs_of(state):
    i = state["inputs"]
    return {k: np.array(i[k], dtype=float) for k in ("R0", "r0", "qm", "u0", "um", "u0dot", "umdot", "wF0", "wFm", "tau0", "taum")}


@pytest.mark.parametrize("builder", ["own", "member"])
@pytest.mark.parametrize("k", range(3))
@pytest.mark.parametrize("name", FILES)
def test_spart_script_reproduces_spart(name, k, builder):
    state = reference(name)["states"][k]
    robot = robot_of(name, builder)
    got = spart_script(robot, **inputs_of(state))
    expected = state["outputs"]
    assert set(expected) <= set(got)
    failures = []
    for key, value in expected.items():
        rel = KINEMATICS_REL if key in KINEMATIC_OUTPUTS else DYNAMICS_REL
        if key in STACKS:
            stack = np.moveaxis(got[key], 2, 0)
            checks = [(f"{key}[{j + 1}]", *near_relative(stack[j], value[j], rel)) for j in range(len(value))]
            checks.insert(0, (key, stack.shape[0] == len(value), f"{stack.shape[0]} links, expected {len(value)}"))
        else:
            checks = [(key, *near_relative(got[key], value, rel))]
        failures += [f"{what}: {why}" for what, ok, why in checks if not ok]
    assert not failures, f"{name} state {k + 1} ({builder}): " + "; ".join(failures)


def test_outputs_have_matlab_layouts():
    robot = robot_of("SC_3DoF", "own")
    n, nq = robot.n_links_joints, robot.n_q
    i = inputs_of(reference("SC_3DoF")["states"][0])
    o = spart_script(robot, **i)
    shapes = dict(
        RJ=(3, 3, n), RL=(3, 3, n), rJ=(3, n), rL=(3, n), e=(3, n), g=(3, n), Bij=(n, n, 6, 6), Bi0=(n, 6, 6),
        P0=(6, 6), pm=(6, n), t0=(6, 1), tL=(6, n), I0=(3, 3), Im=(3, 3, n), M0_tilde=(6, 6), Mm_tilde=(6, 6, n),
        H0=(6, 6), H0m=(6, nq), Hm=(nq, nq), C0=(6, 6), C0m=(6, nq), Cm0=(nq, 6), Cm=(nq, nq), t0dot=(6, 1),
        tLdot=(6, n), tau0_ID=(6, 1), taum_ID=(nq, 1), u0dot_FD=(6, 1), umdot_FD=(nq, 1), taum_FID=(nq, 1),
        u0dot_FID=(6, 1), J0=(6, 6), Jm=(6, nq), N=(6 + 6 * n, 6 + nq), Ndot=(6 + 6 * n, 6 + nq), r_com=(3, 1),
    )  # fmt: skip
    assert {k: o[k].shape for k in shapes} == shapes
    # RJ[:, :, j] is MATLAB's RJ(:,:,j+1); Bij[i, j] is Bij(:,:,i+1,j+1).
    ref = reference("SC_3DoF")["states"][0]["outputs"]
    assert np.allclose(o["RJ"][:, :, 2], ref["RJ"][2], rtol=0, atol=1e-12)
    assert np.allclose(o["Bij"][3, 1], ref["Bij"][3][1], rtol=0, atol=1e-12)


# ----------------------------------------------------------------------------------------------
# Robots
# ----------------------------------------------------------------------------------------------


def assert_struct_matches(robot, expected, where):
    """Every field of SPART's struct `expected` (a JSON dict) is in `robot`, equal."""
    for key, value in expected.items():
        assert hasattr(robot, key), f"{where}.{key} missing"
        got = getattr(robot, key)
        if isinstance(value, dict):
            assert_struct_matches(got, value, f"{where}.{key}")
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            assert len(got) == len(value), f"{where}.{key}: {len(got)} entries, expected {len(value)}"
            for j, (g, v) in enumerate(zip(got, value)):
                assert_struct_matches(g, v, f"{where}.{key}[{j}]")
        elif isinstance(value, str):
            assert got == value, f"{where}.{key}"
        else:
            ok, why = near_relative(got, value, 1e-12)
            assert ok, f"{where}.{key}: {why}"


@pytest.mark.parametrize("name", URDF_FILES)
def test_urdf2robot_builds_spart_struct(name):
    ref = reference(name)
    with _quiet():
        robot, keys = compat.urdf2robot(model_path(name))
    expected = ref["robot"]
    assert robot.n_q == expected["n_q"] and robot.n_links_joints == expected["n_links_joints"]
    assert [link.mass for link in robot.links] == [link["mass"] for link in expected["links"]]
    assert robot.base_link.mass == expected["base_link"]["mass"]
    assert np.array_equal(robot.con.branch, expected["con"]["branch"])
    assert_struct_matches(robot, expected, "robot")  # every other field too
    assert isinstance(robot.model, spart.Model) and robot.origin == "urdf"
    meta = ref["meta"]
    assert keys.link_id == {meta["base_link_name"]: 0, **{s: k + 1 for k, s in enumerate(meta["link_names"])}}
    assert keys.joint_id == {s: k + 1 for k, s in enumerate(meta["joint_names"])}
    assert keys.q_id == {meta["joint_names"][j["id"] - 1]: j["q_id"] for j in expected["joints"] if j["q_id"] > 0}
    assert keys["link_id"] is keys.link_id and robot["con"] is robot.con


def test_dh_serial2robot_builds_spart_struct():
    ref = reference("DH_planar_4R")
    robot, T_Ln_EE = compat.DH_Serial2robot(ref["meta"]["DH_data"])
    assert_struct_matches(robot, ref["robot"], "robot")
    assert np.array_equal(T_Ln_EE, ref["meta"]["T_Ln_EE"])
    from_file = compat.robot_from_json(REFERENCE / "DH_planar_4R.json")
    assert_struct_matches(from_file, ref["robot"], "robot_from_json")


def test_connectivity_map_is_the_struct_con():
    ref = reference("ManiSat_2Arm_2_2")  # two arms on the base
    robot = robot_of("ManiSat_2Arm_2_2", "own")
    branch, child, child_base = compat.ConnectivityMap(robot)
    assert np.array_equal(branch, ref["robot"]["con"]["branch"])
    assert np.array_equal(child, ref["robot"]["con"]["child"])
    assert np.array_equal(child_base, ref["robot"]["con"]["child_base"])
    assert np.array_equal(compat.ConnectivityMap(robot.model)[0], branch)  # a spart.Model is a robot too


def test_skew_sym():
    x, y = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.2, -4.0])
    assert np.array_equal(compat.SkewSym(x) @ y, np.cross(x, y))
    assert np.array_equal(compat.SkewSym(x.reshape(3, 1)), compat.SkewSym(list(x)))


# ----------------------------------------------------------------------------------------------
# The registry: intermediates must be compat's own, unchanged, from one state
# ----------------------------------------------------------------------------------------------


@pytest.fixture
def kuka():
    robot = robot_of("kuka_iiwa", "own")
    i = inputs_of(reference("kuka_iiwa")["states"][0])
    return robot, i, spart_script(robot, **i)


def test_array_not_from_compat_is_refused(kuka):
    robot, i, o = kuka
    args = [o[k] for k in ("M0_tilde", "Mm_tilde", "Bij", "Bi0", "P0", "pm")]
    args[4] = np.zeros((6, 6))
    with pytest.raises(ValueError, match=r"^GIM: P0 was not returned by spart\.compat\.DiffKinematics \(or was changed since\)"):
        compat.GIM(*args, robot)
    args[4] = o["P0"].copy()  # equal values, but not the array compat returned
    with pytest.raises(ValueError, match=r"^GIM: P0 was not returned by spart\.compat\.DiffKinematics"):
        compat.GIM(*args, robot)
    with pytest.raises(ValueError, match=r"^DiffKinematics: rL was not returned by spart\.compat\.Kinematics"):
        compat.DiffKinematics(i["R0"], i["r0"], o["rL"].tolist(), o["e"], o["g"], robot)
    with pytest.raises(ValueError, match=r"^Velocities: Bij was not returned"):
        compat.Velocities(o["Bij"][:], o["Bi0"], o["P0"], o["pm"], i["u0"], i["um"], robot)  # a view


def test_array_changed_in_place_is_refused(kuka):
    robot, i, o = kuka
    o["Mm_tilde"][0, 0, 3] += 1e-3
    with pytest.raises(ValueError, match=r"^GIM: Mm_tilde was not returned by spart\.compat\.MCB \(or was changed since\).*changed in place"):
        compat.GIM(o["M0_tilde"], o["Mm_tilde"], o["Bij"], o["Bi0"], o["P0"], o["pm"], robot)
    o["Mm_tilde"][0, 0, 3] -= 1e-3  # restored exactly: accepted again
    compat.GIM(o["M0_tilde"], o["Mm_tilde"], o["Bij"], o["Bi0"], o["P0"], o["pm"], robot)
    o["t0"][5, 0] = 7.0
    with pytest.raises(ValueError, match=r"^FD: t0 was not returned by spart\.compat\.Velocities"):
        compat.FD(i["tau0"], i["taum"], i["wF0"], i["wFm"], o["t0"], o["tL"], o["P0"], o["pm"], o["I0"], o["Im"], o["Bij"], o["Bi0"], i["u0"], i["um"], robot)


def test_wrong_output_is_refused(kuka):
    robot, i, o = kuka
    with pytest.raises(ValueError, match=r"^Center_of_Mass: rL is the rJ that Kinematics returned, not its rL"):
        compat.Center_of_Mass(i["r0"], o["rJ"], robot)
    with pytest.raises(ValueError, match=r"^I_I: RL is the RJ that Kinematics returned"):
        compat.I_I(i["R0"], o["RJ"], robot)


def test_mixed_states_are_refused(kuka):
    robot, i, o = kuka
    other = inputs_of(reference("kuka_iiwa")["states"][1])
    p = spart_script(robot, **other)
    with pytest.raises(ValueError, match=r"^GIM: P0 and M0_tilde come from different states"):
        compat.GIM(o["M0_tilde"], o["Mm_tilde"], o["Bij"], o["Bi0"], p["P0"], o["pm"], robot)
    # Same configuration, other velocities.
    t0, tL = compat.Velocities(o["Bij"], o["Bi0"], o["P0"], o["pm"], other["u0"], i["um"], robot)
    with pytest.raises(ValueError, match=r"^CIM: tL and t0 come from different velocities"):
        compat.CIM(t0, o["tL"], o["I0"], o["Im"], o["M0_tilde"], o["Mm_tilde"], o["Bij"], o["Bi0"], o["P0"], o["pm"], robot)
    with pytest.raises(ValueError, match=r"^FD: u0 differs from the u0 of the state that t0 came from"):
        compat.FD(i["tau0"], i["taum"], i["wF0"], i["wFm"], t0, tL, o["P0"], o["pm"], o["I0"], o["Im"], o["Bij"], o["Bi0"], i["u0"], i["um"], robot)
    with pytest.raises(ValueError, match=r"^Accelerations: um differs"):
        compat.Accelerations(o["t0"], o["tL"], o["P0"], o["pm"], o["Bi0"], o["Bij"], i["u0"], other["um"], i["u0dot"], i["umdot"], robot)
    with pytest.raises(ValueError, match=r"^DiffKinematics: R0 differs from the R0 of the state that rL came from"):
        compat.DiffKinematics(other["R0"], i["r0"], o["rL"], o["e"], o["g"], robot)
    with pytest.raises(ValueError, match=r"^DiffKinematics: r0 differs"):
        compat.DiffKinematics(i["R0"], other["r0"], o["rL"], o["e"], o["g"], robot)
    with pytest.raises(ValueError, match=r"^I_I: R0 differs"):
        compat.I_I(other["R0"], o["RL"], robot)
    with pytest.raises(ValueError, match=r"^NOC: r0 differs"):
        compat.NOC(other["r0"], o["rL"], o["P0"], o["pm"], robot)
    # The accelerations of ID's two twist rates must agree.
    t0dot, _ = compat.Accelerations(o["t0"], o["tL"], o["P0"], o["pm"], o["Bi0"], o["Bij"], i["u0"], i["um"], other["u0dot"], i["umdot"], robot)
    with pytest.raises(ValueError, match=r"^ID: tLdot and t0dot come from different accelerations"):
        compat.ID(i["wF0"], i["wFm"], o["t0"], o["tL"], t0dot, o["tLdot"], o["P0"], o["pm"], o["I0"], o["Im"], o["Bij"], o["Bi0"], robot)


def test_other_robot_is_refused(kuka):
    robot, i, o = kuka
    twin = robot_of("kuka_iiwa", "own")  # the same file, another model object
    with pytest.raises(ValueError, match=r"^NOC: rL was computed for another robot"):
        compat.NOC(i["r0"], o["rL"], o["P0"], o["pm"], twin)
    with pytest.raises(ValueError, match=r"^Kinematics: robot must be a robot from spart\.compat\.urdf2robot"):
        compat.Kinematics(i["R0"], i["r0"], i["qm"], reference("kuka_iiwa")["robot"])
    # A spart.Model is a robot, the same as the robot wrapping it.
    RJ, RL, rJ, rL, e, g = compat.Kinematics(i["R0"], i["r0"], i["qm"], robot.model)
    assert np.array_equal(compat.Center_of_Mass(i["r0"], rL, robot), o["r_com"])
    assert np.array_equal(compat.Center_of_Mass(i["r0"], o["rL"], robot.model), o["r_com"])


def test_bad_shapes_and_ids_are_refused(kuka):
    robot, i, o = kuka
    with pytest.raises(ValueError, match=r"^Kinematics: qm must have 7 entries"):
        compat.Kinematics(i["R0"], i["r0"], i["qm"][:6], robot)
    with pytest.raises(ValueError, match=r"^Kinematics: R0 must have shape \(3, 3\)"):
        compat.Kinematics(i["R0"].ravel(), i["r0"], i["qm"], robot)
    with pytest.raises(ValueError, match=r"^ID: wFm must have shape \(6, 7\)"):
        compat.ID(i["wF0"], i["wFm"].T, o["t0"], o["tL"], o["t0dot"], o["tLdot"], o["P0"], o["pm"], o["I0"], o["Im"], o["Bij"], o["Bi0"], robot)
    with pytest.raises(ValueError, match=r"^Jacob: i = 8 is not a link id of this robot \(1\.\.7, 0 the base\)"):
        compat.Jacob(i["r0"], i["r0"], o["rL"], o["P0"], o["pm"], 8, robot)
    with pytest.raises(ValueError, match=r"^Jacob: i must be a link id"):
        compat.Jacob(i["r0"], i["r0"], o["rL"], o["P0"], o["pm"], 2.5, robot)


def test_jacobdot_refuses_a_point_twist_of_another_motion(kuka):
    robot, i, o = kuka
    tp = o["tL"][:, 6].copy()
    tp[3] += 1e-3
    with pytest.raises(ValueError, match=r"^Jacobdot: tp's velocity"):
        compat.Jacobdot(o["rL"][:, 6], tp, i["r0"], o["t0"], o["rL"], o["tL"], o["P0"], o["pm"], 7, robot)
    tp = o["tL"][:, 6].copy()
    tp[0] += 1.0  # SPART reads only the velocity part of tp
    compat.Jacobdot(o["rL"][:, 6], tp, i["r0"], o["t0"], o["rL"], o["tL"], o["P0"], o["pm"], 7, robot)


def test_jacob_of_the_base_and_a_point(kuka):
    robot, i, o = kuka
    rp = np.array([0.3, -0.2, 0.9])
    J0, Jm = compat.Jacob(rp, i["r0"], o["rL"], o["P0"], o["pm"], 0, robot)  # SPART's i = 0: the base
    assert not Jm.any()
    u = np.concatenate([i["u0"].ravel(), i["um"].ravel()])
    t0 = o["t0"].ravel()
    assert np.allclose((J0 @ i["u0"]).ravel(), np.concatenate([t0[:3], t0[3:] + np.cross(t0[:3], rp - i["r0"].ravel())]), rtol=0, atol=1e-12)
    J0, Jm = compat.Jacob(rp, i["r0"], o["rL"], o["P0"], o["pm"], 4, robot)  # a point moving with link 4
    t4 = o["tL"][:, 3]
    assert np.allclose(np.hstack([J0, Jm]) @ u, np.concatenate([t4[:3], t4[3:] + np.cross(t4[:3], rp - o["rL"][:, 3])]), rtol=0, atol=1e-12)


def test_forward_dynamics_failure_raises(kuka):
    robot, i, o = kuka
    tau0 = np.full(6, np.nan)
    with pytest.raises(spart.DynamicsError, match=r"^FD: "):
        compat.FD(tau0, i["taum"], i["wF0"], i["wFm"], o["t0"], o["tL"], o["P0"], o["pm"], o["I0"], o["Im"], o["Bij"], o["Bi0"], i["u0"], i["um"], robot)


def test_registry_forgets_arrays_no_longer_used(kuka):
    robot, i, _ = kuka
    gc.collect()
    before = len(compat._registry)
    outputs = compat.Kinematics(i["R0"], i["r0"], i["qm"], robot)
    assert len(compat._registry) == before + 6
    del outputs
    gc.collect()
    assert len(compat._registry) == before


# ----------------------------------------------------------------------------------------------
# Inputs: flat, columns, lists
# ----------------------------------------------------------------------------------------------


def test_flat_and_column_inputs_give_the_same_results(rng):
    robot = robot_of("ManiSat_2Arm_2_2", "own")
    model = robot.model
    R0, r0, qm, u0, um = random_state(model, rng)
    n = model.num_coordinates
    rates = dict(
        u0dot=rng.normal(size=6), umdot=rng.normal(size=n), wF0=rng.normal(size=6),
        wFm=rng.normal(size=(6, model.num_links)), tau0=rng.normal(size=6), taum=rng.normal(size=n),
    )  # fmt: skip
    flat = spart_script(robot, R0, r0, qm, u0, um, **rates)
    columns = spart_script(
        robot, R0.tolist(), r0.reshape(3, 1), qm.reshape(n, 1), u0.reshape(6, 1).tolist(), list(um),
        **{k: (v.reshape(-1, 1) if v.ndim == 1 else v.tolist()) for k, v in rates.items()},
    )  # fmt: skip
    assert flat.keys() == columns.keys()
    for key in flat:
        if isinstance(flat[key], np.ndarray):
            assert np.array_equal(flat[key], columns[key]), key


# ----------------------------------------------------------------------------------------------
# compat is the bound API: the same numbers on every shipped model, a branch on a link included
# ----------------------------------------------------------------------------------------------

BRANCH_ON_A_LINK = """<robot name="branchy">
  <link name="base"><inertial><mass value="50"/><inertia ixx="4" iyy="5" izz="6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="a1"><inertial><origin xyz="0.2 0 0"/><mass value="3"/><inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="a2"><inertial><origin xyz="0.1 0.1 0"/><mass value="2"/><inertia ixx="0.1" iyy="0.1" izz="0.2" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b1"><inertial><origin xyz="0 0 0.15"/><mass value="1.5"/><inertia ixx="0.05" iyy="0.06" izz="0.07" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b2"><inertial><origin xyz="0 0.1 0"/><mass value="1"/><inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a1"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a1"/><child link="a2"/><origin xyz="0.4 0 0" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="a1"/><child link="b1"/><origin xyz="0.1 0 0.2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="b1"/><child link="b2"/><origin xyz="0 0 0.3" rpy="0 0.2 0.1"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
</robot>"""


def shipped_and_branchy():
    yield from ("kuka_iiwa", "kuka_lwr", "SC_3DoF", "Simple_Spacecraft", "ManiSat_2Arm_2_2", "ManiSat_2Arm_2_2_Fixed", "2_iiwa_base")
    yield "branchy"


@pytest.mark.parametrize("name", list(shipped_and_branchy()))
def test_compat_gives_the_bound_api_numbers(name, rng):
    if name == "branchy":
        model = spart.Model.from_urdf_string(BRANCH_ON_A_LINK)
        assert model.parents == [-1, 0, 1, 1, 3]  # b1 hangs from link a1, not from the base
    else:
        model = load(name)
    robot = compat.robot_from_model(model)
    R0, r0, qm, u0, um = random_state(model, rng)
    n, nl = model.num_coordinates, model.num_links
    u0dot, umdot = rng.normal(size=6), rng.normal(size=n)
    wF0, wFm, tau0, taum = rng.normal(size=6), rng.normal(size=(6, nl)), rng.normal(size=6), rng.normal(size=n)
    o = spart_script(robot, R0, r0, qm, u0, um, u0dot, umdot, wF0, wFm, tau0, taum)

    data = spart.Data(model)
    spart.update_kinematics(model, data, R0, r0, qm, u0, um)
    spart.accelerations(model, data, u0dot, umdot)
    # The workspace's arrays are overwritten by later calls: keep copies.
    same = {
        "RL": np.moveaxis(data.R[1:], 0, 2), "RJ": np.moveaxis(data.R_joint[1:], 0, 2), "rL": data.r[1:].T,
        "rJ": data.r_joint[1:].T, "e": data.axis[1:].T, "g": data.joint_to_com[1:].T, "Im": np.moveaxis(data.inertia[1:], 0, 2),
        "I0": data.inertia[0], "t0": data.twist[0][:, None], "tL": data.twist[1:].T, "t0dot": data.twist_rate[0][:, None],
        "tLdot": data.twist_rate[1:].T, "r_com": spart.center_of_mass(model, data)[:, None],
        "N": spart.natural_orthogonal_complement(model, data), "Ndot": spart.natural_orthogonal_complement_derivative(model, data),
    }  # fmt: skip
    same = {k: np.array(v) for k, v in same.items()}
    H = np.array(spart.generalized_inertia(model, data))
    C = np.array(spart.convective_inertia(model, data))
    same.update(H0=H[:6, :6], H0m=H[:6, 6:], Hm=H[6:, 6:], C0=C[:6, :6], C0m=C[:6, 6:], Cm0=C[6:, :6], Cm=C[6:, 6:], H_NOC=H, C_NOC=C)
    tau = [np.array(v) for v in spart.inverse_dynamics(model, data, u0dot, umdot, wF0, wFm)]
    udot = [np.array(v) for v in spart.forward_dynamics(model, data, tau0, taum, wF0, wFm)]
    fid = [np.array(v) for v in spart.floating_inverse_dynamics(model, data, umdot, wF0, wFm)]
    same.update(
        tau0_ID=tau[0][:, None], taum_ID=tau[1][:, None], u0dot_FD=udot[0][:, None], umdot_FD=udot[1][:, None],
        u0dot_FID=fid[0][:, None], taum_FID=fid[1][:, None],
    )  # fmt: skip
    J = [np.array(v) for v in spart.jacobian(model, data, nl, data.r[nl].copy())]
    Jdot = [np.array(v) for v in spart.jacobian_derivative(model, data, nl, data.r[nl].copy())]
    same.update(J0=J[0], Jm=J[1], J0dot=Jdot[0], Jmdot=Jdot[1])
    for key, value in same.items():
        ok, why = near_relative(o[key], value, 1e-13)
        assert ok, f"{name} {key}: {why}"
    # Bij and Bi0 from their definition; the twists they propagate are Velocities'.
    t0, tL = o["t0"].ravel(), o["tL"]
    for i in range(nl):
        parent = model.parents[i + 1]
        parent_twist = t0 if parent == 0 else tL[:, parent - 1]
        B = o["Bi0"][i] if parent == 0 else o["Bij"][i, parent - 1]
        joint = o["pm"][:, i] * (um[model.coordinates[i + 1]] if model.coordinates[i + 1] >= 0 else 0.0)
        assert np.allclose(B @ parent_twist + joint, tL[:, i], rtol=0, atol=1e-12), f"{name} link {i + 1}"
    assert np.allclose(o["Bi0"][:, :3, :3], np.eye(3)) and np.allclose(o["Bij"][0, 0], np.eye(6))
    assert np.array_equal(o["Bij"].any(axis=(2, 3)), robot.con.branch.astype(bool))


def test_warnings_and_errors_of_the_loader():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        compat.urdf2robot(model_path("SC_3DoF"))
    assert all(issubclass(w.category, spart.ModelWarning) for w in caught)
    with pytest.raises(spart.ModelError):
        compat.urdf2robot(str(REFERENCE / "no_such_file.urdf"))


def test_attitude_conversions_follow_spart_conventions(rng):
    """SPART's DCMs are the transpose of the rotation (docs/conventions.md): Euler_DCM(e, a) is
    exp([e x] a)^T, quat_DCM of [e sin(a/2); cos(a/2)] is the same, and each inverse returns
    what it was given."""
    from spart import compat

    for _ in range(5):
        e = rng.normal(size=3)
        e /= np.linalg.norm(e)
        a = rng.uniform(0.1, 3.0)
        K = compat.SkewSym(e)
        R = np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
        C = compat.Euler_DCM(e, a)
        np.testing.assert_allclose(C, R.T, rtol=0, atol=1e-14)
        q = np.r_[e * np.sin(a / 2), np.cos(a / 2)]
        np.testing.assert_allclose(compat.quat_DCM(q), C, rtol=0, atol=1e-14)
        back = compat.DCM_quat(C)
        assert back.shape == (4, 1)
        np.testing.assert_allclose(back.ravel() * np.sign(back[3, 0]), q * np.sign(q[3]), rtol=0, atol=1e-14)
        angles = rng.uniform(-1, 1, 3)
        for forward, inverse in ((compat.Angles321_DCM, compat.DCM_Angles321), (compat.Angles123_DCM, compat.DCM_Angles123)):
            D = forward(angles)
            np.testing.assert_allclose(D @ D.T, np.eye(3), rtol=0, atol=1e-14)
            np.testing.assert_allclose(inverse(D).ravel(), angles, rtol=0, atol=1e-13)
    # 3-2-1 with angles [phi (x); theta (y); psi (z)]: psi about z alone is the z turn's transpose
    psi = 0.3
    Rz = np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
    np.testing.assert_allclose(compat.Angles321_DCM([0, 0, psi]), Rz.T, rtol=0, atol=1e-15)
