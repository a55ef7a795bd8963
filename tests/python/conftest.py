"""Shared fixtures of the Python tests: the shipped models and SPART's reference files."""

import json
import pathlib

import numpy as np
import pytest

import spart

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"
MODELS = DATA / "models"
REFERENCE = DATA / "spart_reference"


def model_path(name):
    return str(MODELS / f"{name}.urdf")


def load(name):
    """A shipped URDF model, its loader warnings (SPART's planar bodies) silenced."""
    with _quiet():
        return spart.Model.from_urdf(model_path(name))


class _quiet:
    def __enter__(self):
        import warnings

        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("ignore", spart.ModelWarning)

    def __exit__(self, *exc):
        return self._w.__exit__(*exc)


def reference(name):
    """SPART's reference file of a model: {'meta', 'robot', 'states'}."""
    with open(REFERENCE / f"{name}.json") as f:
        return json.load(f)


def random_state(model, rng):
    """A random state (R0, r0, qm, u0, um) of the model."""
    n = model.num_coordinates
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    R0 = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    return R0, rng.normal(size=3), rng.uniform(-1, 1, n), rng.normal(size=6) * 0.3, rng.normal(size=n) * 0.5


@pytest.fixture
def rng():
    return np.random.default_rng(20261225)
