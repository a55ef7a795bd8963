"""spart.Model: loading, the tree's description, errors and warnings, pickling."""

import pickle
import warnings

import numpy as np
import pytest

import spart
from conftest import MODELS, REFERENCE, load, model_path

SHIPPED = ["kuka_iiwa", "kuka_lwr", "SC_3DoF", "Simple_Spacecraft", "ManiSat_2Arm_2_2", "ManiSat_2Arm_2_2_Fixed", "2_iiwa_base"]


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_models_load_with_their_tree(name):
    m = load(name)
    assert m.num_bodies == m.num_links + 1 == len(m.body_names) == len(m.joint_names) == len(m.parents)
    assert m.parents[0] == -1 and all(0 <= p < i for i, p in enumerate(m.parents) if i)
    moving = [t != "fixed" for t in m.joint_types]
    assert sum(moving) == m.num_coordinates == len(m.coordinate_names)
    assert sorted(c for c in m.coordinates if c >= 0) == list(range(m.num_coordinates))
    assert m.masses.shape == (m.num_bodies,) and m.inertias.shape == (m.num_bodies, 3, 3)
    assert m.total_mass == pytest.approx(m.masses.sum(), rel=1e-15)
    limits = m.limits
    assert all(limits[k].shape == (m.num_coordinates,) for k in ("lower", "upper", "velocity", "effort"))


def test_kuka_iiwa_as_the_reference_file_names_it():
    m = load("kuka_iiwa")
    import json

    meta = json.load(open(REFERENCE / "kuka_iiwa.json"))["meta"]
    assert m.body_names == [meta["base_link_name"]] + meta["link_names"]
    assert m.coordinate_names == meta["joint_names"]
    assert m.name == "lbr_iiwa"
    assert m.limits["upper"][0] == pytest.approx(2.96705972839)


def test_point_masses_warn_with_the_package_category_and_strict_refuses():
    # SC_3DoF: planar bodies with only I_zz, revolute joints without <limit>: accepted, each warned
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spart.Model.from_urdf(model_path("SC_3DoF"))
    ours = [w for w in caught if issubclass(w.category, spart.ModelWarning)]
    assert ours, "SC_3DoF loads with warnings"
    assert all(str(w.message).startswith(("link '", "joint '")) for w in ours)
    assert issubclass(spart.ModelWarning, UserWarning)
    # ManiSat's base inertia is only semi-definite: a warning by default, an error when strict
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        spart.Model.from_urdf(model_path("ManiSat_2Arm_2_2"))
    assert any("base link 'Base-Spacecraft'" in str(w.message) for w in caught)
    with pytest.raises(spart.ModelError, match="base link 'Base-Spacecraft' .*not positive definite"):
        spart.Model.from_urdf(model_path("ManiSat_2Arm_2_2"), strict_inertia=True)
    # a warnings filter that turns them into errors is obeyed
    with warnings.catch_warnings():
        warnings.simplefilter("error", spart.ModelWarning)
        with pytest.raises(spart.ModelWarning):
            spart.Model.from_urdf(model_path("SC_3DoF"))


URDF_HEAD = '<?xml version="1.0"?>\n<robot name="r">\n'


@pytest.mark.parametrize(
    "body, message",
    [
        ('<link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>\n<link name="b">\n<inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>\n'
         '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>\n',
         "'b'"),
        ('<link name="a"/>\n<link name="b"/>\n<joint name="j" type="planar"><parent link="a"/><child link="b"/></joint>\n', "'j'"),
        ('<link name="a"/>\n<link name="b"/>\n<joint name="j" type="revolute"><parent link="a"/><child link="b"/>\n', "line"),
    ],
    ids=["negative mass", "unsupported joint", "malformed XML"],
)
def test_bad_urdf_raises_model_error_naming_the_element(body, message):
    with pytest.raises(spart.ModelError, match=message) as e:
        spart.Model.from_urdf_string(URDF_HEAD + body + "</robot>\n")
    assert isinstance(e.value, ValueError)


def test_missing_file_and_json_errors():
    with pytest.raises(spart.ModelError, match="no_such.urdf"):
        spart.Model.from_urdf(str(MODELS / "no_such.urdf"))
    with pytest.raises(spart.ModelError):
        spart.Model.from_json_string("{ not json")


def test_json_robot_struct_loads_the_same_system_as_the_urdf():
    a = load("kuka_iiwa")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", spart.ModelWarning)
        b = spart.Model.from_json(str(REFERENCE / "kuka_iiwa.json"))
    assert b.num_coordinates == a.num_coordinates and b.num_links == a.num_links
    np.testing.assert_allclose(b.masses, a.masses, rtol=1e-12)
    np.testing.assert_allclose(b.inertias, a.inertias, rtol=1e-12, atol=1e-15)


def test_dh_table_gives_the_nps_arm():
    arm = spart.nps_arm()
    rows = []
    for i in range(1, arm.num_bodies):
        b = arm.body(i)
        rows.append(b)
    # the NPS arm's own table (docs/nps_fss.md): 4 planar links of 0.5 m, 10 kg, on a 100 kg base
    width, length = 0.05, 0.5
    izz = 10 * (length**2 + width**2) / 12
    table = [
        {"type": "revolute", "d": 0, "theta": 0, "a": length, "alpha": 0, "com_to_next": [length / 2, 0, 0], "mass": 10,
         "inertia": np.diag([10 * 2 * width**2 / 12, izz, izz])}
        for _ in range(4)
    ]
    base_inertia = np.eye(3) * 100 * 0.75**2 * 2 / 12
    built = spart.Model.from_dh(table, 100.0, base_inertia, base_to_first_joint_p=[0.375, 0, 0])
    assert built.num_coordinates == 4 and built.num_links == 4
    assert built.total_mass == pytest.approx(arm.total_mass)
    with pytest.raises(spart.ModelError, match="DH row 1: unknown key 'mas'"):
        spart.Model.from_dh([{"mas": 1}], 1.0, np.eye(3))
    with pytest.raises(spart.ModelError, match="DH row 1: joint type 'ball'"):
        spart.Model.from_dh([{"type": "ball"}], 1.0, np.eye(3))


@pytest.mark.parametrize("name", ["kuka_iiwa", "ManiSat_2Arm_2_2"])
def test_pickle_round_trips_exactly(name, rng):
    from conftest import random_state

    m = load(name)
    again = pickle.loads(pickle.dumps(m))
    assert again.body_names == m.body_names and again.joint_names == m.joint_names and again.name == m.name
    for i in range(m.num_bodies):
        a, b = m.body(i), again.body(i)
        assert a.keys() == b.keys()
        for k in a:
            assert np.array_equal(a[k], b[k]), (i, k)
    # and computes the same, to the bit
    R0, r0, qm, u0, um = random_state(m, rng)
    out = []
    for model in (m, again):
        d = spart.Data(model)
        spart.update_kinematics(model, d, R0, r0, qm, u0, um)
        out.append(np.array(spart.forward_dynamics(model, d, np.ones(6), np.ones(m.num_coordinates))[1]))
    assert np.array_equal(out[0], out[1])


def test_from_bodies_refuses_what_the_loaders_refuse():
    arm = spart.nps_arm()
    bodies = [arm.body(i) for i in range(arm.num_bodies)]
    bodies[2]["mass"] = -1.0
    with pytest.raises(spart.ModelError, match="link_2"):
        spart.Model.from_bodies("bad", bodies)
    bodies[2]["mass"] = "heavy"
    with pytest.raises(spart.ModelError, match="body 2: 'mass' is not a number"):
        spart.Model.from_bodies("bad", bodies)


def test_from_bodies_refuses_unknown_keys():
    arm = spart.nps_arm()
    bodies = [arm.body(i) for i in range(arm.num_bodies)]
    bodies[1]["mas"] = 1.0
    with pytest.raises(spart.ModelError, match="body 1: unknown key 'mas'"):
        spart.Model.from_bodies("typo", bodies)
