"""examples/python/nps_maneuver.py: the main job from Python meets the C++ program's requirements
(tests/examples/nps_fss_test.cpp) and, when the C++ program is built beside (build/release, as
scripts/test builds it first), logs the same run."""

import csv
import importlib.util
import math
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEG = math.pi / 180


def load_example():
    spec = importlib.util.spec_from_file_location("nps_maneuver", ROOT / "examples" / "python" / "nps_maneuver.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_nps_maneuver_from_python(tmp_path):
    example = load_example()
    log = tmp_path / "python.csv"
    s = example.run(str(log))
    # the requirements of the C++ program's test
    assert s["path_error_max"] < 0.5e-3 and s["path_error_rms"] < 0.25e-3
    assert s["orientation_error_max"] < 0.01 * DEG and s["pointing_error_after"] < 0.01 * DEG
    assert s["linear_momentum_drift"] < 1e-10 and s["angular_momentum_drift"] < 1e-10
    ours = read(log)
    assert len(ours["time"]) == 1001 and ours["time"][-1] == pytest.approx(10.0)

    program = ROOT / "build" / "release" / "examples" / "spart-nps-fss"
    if not program.exists():
        pytest.skip("the C++ program is not built (build/release): compared with the requirements only")
    theirs_path = tmp_path / "cpp.csv"
    subprocess.run([str(program), "-o", str(theirs_path)], check=True, capture_output=True)
    theirs = read(theirs_path)
    assert list(theirs) == list(ours)
    for key in ours:
        # both print 10 significant digits: the same run differs by the last printed digit at most
        scale = max(1.0, np.abs(theirs[key]).max())
        assert np.abs(ours[key] - theirs[key]).max() <= 1e-9 * scale, key
