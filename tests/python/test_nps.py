"""spart.nps: the main job's loop with the options a campaign disperses; each changes the run, and
a run is reproducible from its rng."""

import dataclasses

import numpy as np
import pytest

import spart
from spart import nps

SHORT = dict(duration=1.0, path_time=1.0)


def summary(**changes):
    rng = np.random.default_rng(7)
    return nps.run(nps.Options(**SHORT, **changes), rng=rng)


@pytest.fixture(scope="module")
def nominal():
    return summary()


def heavier_link():
    arm = spart.nps_arm()
    bodies = [arm.body(i) for i in range(arm.num_bodies)]
    bodies[2]["mass"] *= 1.2
    bodies[2]["inertia"] = bodies[2]["inertia"] * 1.2
    return spart.Model.from_bodies("heavier", bodies)


@pytest.mark.parametrize("changes", [
    dict(path_gain=3.0), dict(pointing_gain=2.0), dict(joint_stiffness=300.0, joint_damping=35.0),
    dict(initial_attitude_error=(0.0, 0.0, 0.01)), dict(initial_base_rate=(0.0, 0.0, 0.01)),
    dict(initial_joint_rates=(0.01, 0.0, 0.0, 0.0)), dict(joint_position_noise=1e-4), dict(joint_rate_noise=1e-4),
    dict(base_attitude_noise=1e-4), dict(base_rate_noise=1e-4), dict(base_position_noise=1e-4),
    dict(torque_map=np.diag([1.05, 1.0, 1.0, 1.0])), dict(model="heavier"),
], ids=lambda c: next(iter(c)))
def test_each_option_changes_the_run(nominal, changes):
    if changes.get("model") == "heavier":
        changes = dict(model=heavier_link())
    s = summary(**changes)
    assert s["path_error_max"] != nominal["path_error_max"] or s["pointing_error_after"] != nominal["pointing_error_after"]


def test_a_run_is_reproducible_from_its_rng():
    a = summary(joint_position_noise=1e-4, base_rate_noise=1e-4)
    b = summary(joint_position_noise=1e-4, base_rate_noise=1e-4)
    assert {k: v for k, v in a.items() if k != "seconds"}.keys() == {k: v for k, v in b.items() if k != "seconds"}.keys()
    for k in a:
        if k != "seconds":
            assert np.array_equal(a[k], b[k]), k


def test_noise_needs_an_rng_and_the_torque_map_its_shape():
    with pytest.raises(ValueError, match="rng"):
        nps.run(nps.Options(**SHORT, joint_rate_noise=1e-3))
    with pytest.raises(ValueError, match="torque_map must be 4 x 4"):
        nps.run(nps.Options(**SHORT, torque_map=np.eye(3)))
    assert dataclasses.fields(nps.Options)
