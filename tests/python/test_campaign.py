"""spart.campaign: Monte Carlo campaigns of the plant loop (docs/campaigns.md).

Small campaigns (1 s runs) on one local Dask cluster of 2 worker processes shared by the module:
1 and 2 workers and this process give the same dataset to the bit, a killed worker and a stopped
run lose nothing, a diverging case is recorded, each dispersion kind reaches the simulation, bad
specs are refused with the key."""

from __future__ import annotations

import json
import math
import os
import signal
import textwrap

import numpy as np
import pytest

pytest.importorskip("dask.distributed")
pytest.importorskip("pyarrow")
pd = pytest.importorskip("pandas")

import spart  # noqa: E402
from spart import campaign, nps  # noqa: E402
from spart.campaign import __main__ as cli  # noqa: E402
from spart.campaign import engine  # noqa: E402

SPEC = """
[campaign]
name = "test"
cases = 12
seed = 7
chunk_size = 2

[scenario.options]
duration = 1.0
path_time = 1.0
joint_position_noise = 1e-6

[[dispersions]]
name = "base_mass"
kind = "mass"
body = 0
distribution = "normal"
mean = 1.0
std = 0.05
low = 0.8
high = 1.2

[[dispersions]]
name = "stiffness"
kind = "option"
option = "joint_stiffness"
apply = "scale"
distribution = "uniform"
low = 0.5
high = 1.5

[metrics]
path_error_max = { max = 0.004 }
peak_torque = {}
min_determinant = { min = 0.0 }
"""


def _spec(tmp_path, text=SPEC, name="spec.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return campaign.load(path)


def _same(a, b):
    """Two datasets equal case by case, to the bit (wall time aside)."""
    a, b = (d.drop(columns="wall_seconds").sort_values("case").reset_index(drop=True) for d in (a, b))
    pd.testing.assert_frame_equal(a, b, check_exact=True)


_ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
_CONFIG_BEFORE = {}


@pytest.fixture(scope="module")
def client():
    import dask
    from dask.distributed import Client

    _CONFIG_BEFORE.update(tick=dask.config.get("distributed.admin.tick.interval"),
                          profile=dask.config.get("distributed.worker.profile.enabled"))
    cluster = engine._local_cluster(2)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The campaign run in this process: what every engine must reproduce."""
    tmp = tmp_path_factory.mktemp("reference")
    spec = _spec(tmp)
    result = campaign.run(spec, tmp / "out", workers=0, progress=False)
    assert result.complete and result.ran == 12
    return spec, campaign.read(tmp / "out")


def test_dataset_columns_and_statuses(reference):
    spec, df = reference
    assert list(df.columns) == spec.columns
    assert df["case"].tolist() == list(range(12))
    assert set(df["status"]) <= {"pass", "miss"} and len(set(df["status"])) == 2  # the threshold splits them
    missed = df[df["status"] == "miss"]
    assert (missed["missed"] == "path_error_max").all() and (missed["path_error_max"] > 0.004).all()
    assert (df.loc[df["status"] == "pass", "path_error_max"] <= 0.004).all()
    assert df["seed"].tolist() == [campaign.case_seed(7, k) for k in range(12)]
    assert df["seed"].nunique() == 12
    assert df["base_mass"].between(0.8, 1.2).all() and df["stiffness"].between(0.5, 1.5).all()


def test_seeds_derive_from_seedsequence():
    child = np.random.SeedSequence(7).spawn(4)[3]
    assert campaign.case_seed(7, 3) == int(child.generate_state(1, np.uint64)[0] >> np.uint64(1))


def test_one_and_two_workers_and_this_process_agree(tmp_path, reference, client):
    spec, df = reference
    two = campaign.run(spec, tmp_path / "two", client=client, progress=False)
    assert two.complete
    _same(campaign.read(tmp_path / "two"), df)
    one = campaign.run(spec, tmp_path / "one", workers=1, progress=False)  # its own cluster of 1
    assert one.complete
    _same(campaign.read(tmp_path / "one"), df)
    assert len(list((tmp_path / "two").glob("part-*.parquet"))) == 6  # one file per chunk of 2


def test_rerun_reproduces_the_row_bit_for_bit(reference, capsys):
    spec, df = reference
    for k in (0, 5, 11):
        assert cli.main(["rerun", spec.path, "--case", str(k)]) == 0
        row = json.loads(capsys.readouterr().out)
        stored = df.iloc[k]
        for c in spec.columns:
            if c == "wall_seconds":
                continue
            value = stored[c]
            if isinstance(value, float) and math.isnan(value) or value is None:
                assert row[c] is None, c
            else:
                assert row[c] == value, (k, c, row[c], value)


def test_killed_worker_loses_nothing(tmp_path, reference, client):
    spec, df = reference
    killed = []

    def kill_a_busy_worker(chunk, c):
        if killed:
            return
        busy = [w for w, keys in c.processing().items() if keys]
        if busy:
            pid = c.run(os.getpid, workers=[busy[0]])[busy[0]]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    result = campaign.run(spec, tmp_path / "out", client=client, progress=False, on_chunk=kill_a_busy_worker)
    assert killed and result.complete and not result.lost
    _same(campaign.read(tmp_path / "out"), df)
    client.wait_for_workers(2, timeout=30)  # the nanny restarts it for the next tests
    # the restarted worker keeps the engine's worker settings
    assert all(_lightened(c) for c in client.run(_callback_periods).values())


def _callback_periods(dask_worker):
    """A worker's periodic callbacks and their periods, ms."""
    return {name: pc.callback_time for name, pc in dask_worker.periodic_callbacks.items()}


def _lightened(periods):
    """engine.WORKER_CONFIG in effect: no statistical profiler, ticks and monitors slowed down."""
    return ("profile" not in periods and periods["tick"] == 1000 and periods["memory_monitor"] == 1000
            and periods["monitor"] == 2000)


def test_local_cluster_workers_run_without_the_profiler(client):
    periods = client.run(_callback_periods)
    assert len(periods) == 2 and all(_lightened(p) for p in periods.values()), periods
    import dask

    # this process's config is what it was before the module's cluster started
    assert dask.config.get("distributed.admin.tick.interval") == _CONFIG_BEFORE["tick"]
    assert dask.config.get("distributed.worker.profile.enabled") == _CONFIG_BEFORE["profile"]


def test_documented_worker_environment_is_the_engine_s():
    """docs/campaigns.md's export line for the workers of an existing cluster."""
    text = open(os.path.join(_ROOT, "docs", "campaigns.md")).read()
    line = text[text.index("export DASK_"):].split("\n# ")[0].replace("\\\n", " ")
    documented = dict(item.split("=", 1) for item in line.split()[1:])
    assert documented == engine.worker_environment()


def test_existing_cluster_by_its_address(tmp_path, reference):
    """The route of docs/campaigns.md on loopback: `dask scheduler`, `dask worker` started with
    engine.worker_environment(), `run --scheduler ADDR`: the same dataset, the settings in effect."""
    import subprocess
    import sys

    from dask.distributed import Client

    spec, df = reference
    address_file = tmp_path / "scheduler.json"
    env = dict(os.environ, **engine.worker_environment())
    logs = {name: open(tmp_path / f"{name}.log", "w") for name in ("scheduler", "worker")}
    dask_cli = [sys.executable, "-m", "dask"]
    procs = {"scheduler": subprocess.Popen(dask_cli + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                                       "--scheduler-file", str(address_file)],
                                           stdout=logs["scheduler"], stderr=subprocess.STDOUT)}
    try:
        procs["worker"] = subprocess.Popen(dask_cli + ["worker", "--scheduler-file", str(address_file), "--nworkers", "1",
                                                       "--nthreads", "1", "--no-dashboard"],
                                           env=env, stdout=logs["worker"], stderr=subprocess.STDOUT)
        with Client(scheduler_file=str(address_file), timeout=60) as c:  # waits for the file to be whole
            address = c.scheduler.address
            c.wait_for_workers(1, timeout=60)

            def periods_of(dask_worker):  # nested, so pickled by value: that worker cannot import this module
                return {name: pc.callback_time for name, pc in dask_worker.periodic_callbacks.items()}

            periods = c.run(periods_of)
            assert len(periods) == 1 and all(_lightened(p) for p in periods.values()), periods
        out = tmp_path / "out"
        assert cli.main(["run", spec.path, "--out", str(out), "--scheduler", address, "--quiet", "--no-report"]) == 0
        _same(campaign.read(out), df)
    except BaseException:
        for name, f in logs.items():
            f.flush()
            print(f"--- {name} log\n" + (tmp_path / f"{name}.log").read_text()[-3000:])
        raise
    finally:
        for name in ("worker", "scheduler"):  # the worker first, so that it does not outlive its scheduler
            if name in procs:
                procs[name].terminate()
                try:
                    procs[name].wait(timeout=30)
                except subprocess.TimeoutExpired:
                    procs[name].kill()
                    procs[name].wait()
            logs[name].close()


def test_chunks_shrink_towards_the_end(tmp_path):
    """Guided chunking with several workers: about chunk_seconds a chunk, never more than the
    remaining cases over twice the workers, so the workers finish together; one worker keeps
    whole chunks."""
    spec = _spec(tmp_path, SPEC.replace("chunk_size = 2", "chunk_seconds = 1.0")).with_cases(40)
    for workers in (1, 2):
        chunker = engine._Chunker(spec, range(40), workers=workers)
        chunker.measured([dict(wall_seconds=0.25)])  # 4 cases in chunk_seconds
        sizes, left = [], 40
        while (chunk := chunker.next()) is not None:
            if workers > 1:
                assert len(chunk) <= max(1, math.ceil(left / (2 * workers)))
            sizes.append(len(chunk))
            left -= len(chunk)
        assert sum(sizes) == 40 and sizes[0] == 4
        assert sizes == ([4] * 10 if workers == 1 else [4] * 7 + [3, 3, 2, 1, 1, 1, 1])


class _Stop(Exception):
    pass


def test_resume_runs_only_the_missing_cases(tmp_path, reference, client):
    spec, df = reference
    out = tmp_path / "out"

    def stop_after_two(chunk, c, seen=[]):
        seen.append(chunk)
        if len(seen) == 2:
            raise _Stop

    with pytest.raises(_Stop):
        campaign.run(spec, out, client=client, progress=False, on_chunk=stop_after_two)
    partial = campaign.read(out)
    assert 4 <= len(partial) < 12
    with pytest.raises(FileExistsError):  # not without --resume
        campaign.run(spec, out, client=client, progress=False)
    result = campaign.run(spec, out, client=client, progress=False, resume=True)
    assert result.complete and result.ran == 12 - len(partial)
    _same(campaign.read(out), df)
    # the CLI's --resume of a complete campaign runs nothing; another spec is refused
    assert cli.main(["run", spec.path, "--out", str(out), "--resume", "--workers", "0", "--quiet", "--no-plots"]) == 0
    other = _spec(tmp_path, SPEC.replace("seed = 7", "seed = 8"), "other.toml")
    with pytest.raises(ValueError, match="another campaign"):
        campaign.run(other, out, workers=0, progress=False, resume=True)


def test_more_cases_extend_a_campaign(tmp_path, reference):
    spec, df = reference
    campaign.run(spec, tmp_path / "out", cases=5, workers=0, progress=False)
    result = campaign.run(spec, tmp_path / "out", workers=0, progress=False, resume=True)
    assert result.ran == 7
    _same(campaign.read(tmp_path / "out"), df)


def test_diverging_case_is_recorded_not_fatal(tmp_path, client):
    spec = _spec(tmp_path, SPEC.replace("cases = 12", "cases = 6").replace(
        'apply = "scale"\ndistribution = "uniform"\nlow = 0.5\nhigh = 1.5',
        'apply = "set"\ndistribution = "uniform"\nlow = 100.0\nhigh = 6e4'))
    result = campaign.run(spec, tmp_path / "out", client=client, progress=False)
    df = campaign.read(tmp_path / "out")
    assert result.complete and len(df) == 6
    errors = df[df["status"] == "error"]
    assert len(errors) and len(errors) < 6 and result.errors == len(errors)
    assert errors["reason"].str.startswith("DynamicsError").all()
    assert errors["path_error_max"].isna().all()
    assert (errors["stiffness"] > df.loc[df["status"] != "error", "stiffness"].max()).all()


# --- each dispersion kind reaches the simulation -------------------------------------------------

NOMINAL = """
[campaign]
cases = 1
seed = 3
[scenario.options]
duration = 0.5
path_time = 1.0
"""

KIND_CASES = {
    "mass": ("kind = 'mass'\nbody = 2\napply = 'scale'\ndistribution = 'uniform'\nlow = 1.3\nhigh = 1.3", {}),
    "inertia": ("kind = 'inertia'\nbody = 0\ndistribution = 'uniform'\nlow = [0.5, 1.0, 1.5]\nhigh = [0.5, 1.0, 1.5]", {}),
    "com": ("kind = 'com'\nbody = 4\ndistribution = 'uniform'\nlow = [0.02, 0.01, 0.0]\nhigh = [0.02, 0.01, 0.0]", {}),
    "rotation": ("kind = 'rotation'\ndistribution = 'uniform'\nlow = 0.01\nhigh = 0.01", {}),
    "rates": ("kind = 'option'\noption = 'initial_joint_rates'\ndistribution = 'uniform'\nlow = 0.01\nhigh = 0.01", {}),
    "base_rate": ("kind = 'option'\noption = 'initial_base_rate'\ndistribution = 'uniform'\nlow = [0, 0, 0.005]\n"
                  "high = [0, 0, 0.005]", {}),
    "noise": ("kind = 'option'\noption = 'joint_rate_noise'\ndistribution = 'uniform'\nlow = 1e-4\nhigh = 1e-4", {}),
    "actuator_scale": ("kind = 'actuator_scale'\ndistribution = 'uniform'\nlow = 0.9\nhigh = 0.9", {}),
    "actuator_misalignment": ("kind = 'actuator_misalignment'\ndistribution = 'uniform'\nlow = 0.01\nhigh = 0.01", {}),
    "gain": ("kind = 'option'\noption = 'path_gain'\napply = 'scale'\ndistribution = 'uniform'\nlow = 2\nhigh = 2", {}),
}


@pytest.fixture(scope="module")
def nominal_row(tmp_path_factory):
    return campaign.run_case(_spec(tmp_path_factory.mktemp("nominal"), NOMINAL), 0)


@pytest.mark.parametrize("kind", list(KIND_CASES))
def test_each_dispersion_kind_reaches_the_simulation(tmp_path, nominal_row, kind):
    body, _ = KIND_CASES[kind]
    spec = _spec(tmp_path, NOMINAL + f"[[dispersions]]\nname = 'd'\n{body}\n")
    row = campaign.run_case(spec, 0)
    assert row["status"] == "pass", row["reason"]
    changed = [m for m in campaign.NPS_METRICS if row[m] != nominal_row[m]]
    assert "path_error_max" in changed or "peak_torque" in changed, (kind, changed)
    # and the draws are what the options or the model got
    values = campaign.dispersions.draw(spec.dispersions, row["seed"])
    options = campaign.dispersions.nps_options(spec.options, spec.dispersions, values)
    if kind == "rotation":
        assert np.linalg.norm(options.initial_attitude_error) == pytest.approx(0.01, rel=1e-12)
    if kind == "actuator_misalignment":
        assert np.allclose(options.torque_map, np.eye(4) + 0.01 * (1 - np.eye(4)))


def test_mass_properties_stay_physical_and_the_geometry_stays():
    arm = spart.nps_arm()
    d = campaign.Dispersion("c", "com", campaign.Distribution("uniform", (0.03, -0.02, 0.0), (0.03, -0.02, 0.0)),
                            3, "add", body=4)
    model, (R, p) = campaign.dispersions.dispersed_model(arm, [d], {"c": np.array([0.03, -0.02, 0.0])},
                                                         (4, arm.end_effector))
    a, b = spart.Data(arm), spart.Data(model)
    q = np.array([0.3, -0.5, 0.2, 0.9])
    spart.forward_kinematics(arm, a, np.eye(3), np.zeros(3), q)
    spart.forward_kinematics(model, b, np.eye(3), np.zeros(3), q)
    # the end-effector point and the joints did not move; body 4's CoM did
    assert np.allclose(spart.point_on_body(arm, a, 4, arm.end_effector[1]), spart.point_on_body(model, b, 4, p), atol=1e-14)
    assert np.allclose(a.r_joint, b.r_joint, atol=1e-14)
    assert not np.allclose(a.r[4], b.r[4])
    # inertia factors keep it positive definite with the triangle inequality, for any positive draw
    rng = np.random.default_rng(0)
    for _ in range(50):
        f = rng.uniform(0.05, 5.0, 3)
        di = campaign.Dispersion("i", "inertia", campaign.Distribution("uniform", (0.05,) * 3, (5.0,) * 3), 3, "scale",
                                 body=1)
        m, _ = campaign.dispersions.dispersed_model(arm, [di], {"i": f})
        J = np.linalg.eigvalsh(m.body(1)["inertia"])
        assert J.min() > 0 and J[0] + J[1] >= J[2] * (1 - 1e-12)
        spart.Model.from_bodies("strict", [m.body(i) for i in range(m.num_bodies)], strict_inertia=True)


def test_truncated_normal_stays_in_its_bounds():
    dist = campaign.Distribution("normal", (0.9,), (1.0,), (1.0,), (0.5,))
    x = np.concatenate([dist.sample(np.random.default_rng(k), 1) for k in range(2000)])
    assert x.min() >= 0.9 and x.max() <= 1.0 and 0.93 < x.mean() < 0.96  # the upper half's mass is near 1


# --- a user's scenario function -------------------------------------------------------------------

def drift(model, params, seed):
    """A user scenario: the model's total mass, a parameter and a noise draw from the seed."""
    mass = sum(model.body(i)["mass"] for i in range(model.num_bodies))
    noise = np.random.default_rng(seed).normal()
    if params["gain"] > 1.9:
        raise spart.DynamicsError("diverged (gain too high)")
    return {"mass": mass, "gain_times": params["gain"] * params["factor"], "noise": noise}


def test_user_function_scenario(tmp_path):
    spec = _spec(tmp_path, """
        [campaign]
        cases = 8
        seed = 1
        [scenario]
        function = "test_campaign:drift"
        [scenario.options]
        factor = 3.0
        [[dispersions]]
        name = "link_mass"
        kind = "mass"
        body = 1
        apply = "add"
        distribution = "uniform"
        low = 0.0
        high = 1.0
        [[dispersions]]
        name = "gain"
        kind = "option"
        distribution = "uniform"
        low = 1.0
        high = 2.0
        [metrics]
        mass = { max = 140.5 }
        gain_times = {}
        noise = {}
        """)
    campaign.run(spec, tmp_path / "out", workers=0, progress=False)
    df = campaign.read(tmp_path / "out")
    ok = df[df["status"] != "error"]
    assert np.allclose(ok["mass"], 140.0 + ok["link_mass"])
    assert np.allclose(ok["gain_times"], 3.0 * ok["gain"])
    assert (df.loc[df["status"] == "error", "gain"] > 1.9).all()
    assert ((ok["status"] == "miss") == (ok["mass"] > 140.5)).all()
    assert ok["noise"].tolist() == [np.random.default_rng(s).normal() for s in ok["seed"]]


# --- bad specs ---------------------------------------------------------------------------------

BAD = [
    ("[campaign]\ncases = 2\nseed = 1\ncolour = 3", "campaign.colour"),
    ("[campaign]\ncases = 'two'\nseed = 1", "campaign.cases"),
    ("[campaign]\ncases = 2", "campaign.seed"),
    ("[campaign]\ncases = 2\nseed = 1\n[mystery]\nx = 1", "mystery"),
    ("[campaign]\ncases = 2\nseed = 1\n[scenario.options]\ngain_of_doom = 1.0", "scenario.options.gain_of_doom"),
    ("[campaign]\ncases = 2\nseed = 1\n[scenario.options]\nduration = 'long'", "scenario.options.duration"),
    ("[campaign]\ncases = 2\nseed = 1\n[scenario]\nfunction = 'no_such_module:f'", "scenario.function"),
    ("[campaign]\ncases = 2\nseed = 1\n[metrics]\nhappiness = {max = 1}", "metrics.happiness"),
    ("[campaign]\ncases = 2\nseed = 1\n[metrics]\npeak_torque = {most = 1}", "metrics.peak_torque.most"),
    ("[campaign]\ncases = 2\nseed = 1\n[model]\nname = 'no_such_arm'", "model.name"),
]
D = "[campaign]\ncases = 2\nseed = 1\n[[dispersions]]\nname = 'd'\n"
BAD += [
    (D + "kind = 'wobble'\ndistribution = 'uniform'\nlow = 0\nhigh = 1", "dispersions[0].kind"),
    (D + "kind = 'mass'\nbody = 1\ndistribution = 'uniform'\nlow = 1\nhigh = 1\nflavour = 2", "dispersions[0].flavour"),
    (D + "kind = 'mass'\nbody = 9\ndistribution = 'uniform'\nlow = 0.9\nhigh = 1.1", "dispersions[0].body"),
    (D + "kind = 'mass'\nbody = 1\ndistribution = 'uniform'\nlow = 1.1\nhigh = 0.9", "dispersions[0].high"),
    (D + "kind = 'mass'\nbody = 1\ndistribution = 'normal'\nmean = 1\nstd = 0.1", "dispersions[0].low"),
    (D + "kind = 'mass'\nbody = 1\ndistribution = 'normal'\nmean = 1\nstd = -0.1\nlow = 0.5", "dispersions[0].std"),
    (D + "kind = 'mass'\nbody = 1\ndistribution = 'normal'\nmean = 1\nstd = 0.01\nlow = 2\nhigh = 3", "dispersions[0].low"),
    (D + "kind = 'mass'\nbody = 1\ndistribution = 'gamma'\nlow = 1\nhigh = 2", "dispersions[0].distribution"),
    (D + "kind = 'option'\noption = 'path_gain'\ndistribution = 'uniform'\nlow = [1, 2]\nhigh = 3", "dispersions[0].low"),
    (D + "kind = 'option'\noption = 'initial_base_rate'\ndistribution = 'uniform'\nlow = [0, 0]\nhigh = 1",
     "dispersions[0].low"),
    (D + "kind = 'option'\noption = 'warp_drive'\ndistribution = 'uniform'\nlow = 0\nhigh = 1", "dispersions[0].option"),
    (D + "kind = 'inertia'\nbody = 1\napply = 'add'\ndistribution = 'uniform'\nlow = 0.9\nhigh = 1.1",
     "dispersions[0].apply"),
    (D + "kind = 'inertia'\nbody = 1\ndistribution = 'uniform'\nlow = -0.5\nhigh = 1.1", "dispersions[0].low"),
    (D + "kind = 'option'\noption = 'joint_rate_noise'\ndistribution = 'uniform'\nlow = -1e-3\nhigh = 1e-3",
     "dispersions[0].low"),
    (D + "kind = 'com'\nbody = 1\ndistribution = 'uniform'\nlow = 0\nhigh = 0.01\n"
     "[[dispersions]]\nname = 'e'\nkind = 'com'\nbody = 1\ndistribution = 'uniform'\nlow = 0\nhigh = 0.01",
     "dispersions[1].kind"),
]


@pytest.mark.parametrize("text, key", BAD, ids=[k for _, k in BAD])
def test_bad_spec_is_refused_with_the_key(tmp_path, text, key, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(campaign.SpecError) as e:
        campaign.load(path)
    assert e.value.key == key, str(e.value)
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--out", str(out), "--workers", "0"]) == 2
    assert key in capsys.readouterr().err
    assert not out.exists()  # nothing ran, nothing written


def test_example_spec_is_valid():
    here = os.path.dirname(__file__)
    spec = campaign.load(os.path.join(here, "..", "..", "examples", "campaign", "nps.toml"))
    assert spec.scenario == "nps" and spec.cases >= 100 and len(spec.dispersions) >= 10
    assert {d.kind for d in spec.dispersions} == set(campaign.KINDS)


# --- the report --------------------------------------------------------------------------------

def test_wilson_interval():
    assert campaign.wilson(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    lo, hi = campaign.wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)


def test_report(tmp_path, reference):
    spec, df = reference
    out = tmp_path / "out"
    campaign.run(spec, out, workers=0, progress=False)
    path = campaign.report(spec, out)
    text = path.read_text()
    k = int((df["status"] == "pass").sum())
    lo, hi = campaign.wilson(k, 12)
    assert f"[{100 * lo:.1f} %, {100 * hi:.1f} %]" in text and f"{k} pass" in text
    worst = df.sort_values("path_error_max", ascending=False).iloc[0]
    assert f"case {worst.case} (seed {worst.seed})" in text
    for m in spec.metrics:
        assert (path.parent / f"hist_{m}.png").stat().st_size > 1000
    assert (path.parent / "scatter_path_error_max.png").exists()
    assert "stiffness" in text  # the path error's most influential parameter
    assert len(pd.read_parquet(out)) == 12  # the report does not get in the dataset's way


def test_bench_times_every_engine(reference, capsys):
    spec, _ = reference
    assert cli.main(["bench", spec.path, "--cases", "3", "--rounds", "2", "--workers", "1", "--json"]) == 0
    results = json.loads(capsys.readouterr().out)["results"]
    assert [r["engine"] for r in results] == ["plain loop", "engine, this process", "engine, 1 worker"]
    for r in results:
        assert r["cases"] == 3 and r["rounds"] == 2 and r["median_cases_per_s"] > 0 and r["median_cpu_per_case_ms"] > 0
    assert cli.main(["bench", spec.path, "--rounds", "0"]) == 2


def test_bench_summary_pairs_each_round_with_its_loop():
    """Two rounds at different machine speeds: each engine's ratio is taken against the same
    round's loop (1.1 in both), not across rounds."""
    runs = {"plain loop": [(10.0, 9.0, 9.9, 1, 0.0), (20.0, 18.0, 19.8, 1, 0.0)],
            "engine, 2 workers": [(6.0, 11.0, 11.0, 2, 0.5), (12.0, 22.0, 22.0, 2, 1.0)],
            "engine, 1 worker": [(11.0, 9.9, 10.89, 1, 0.45), (22.0, 19.8, 21.78, 1, 0.9)]}
    loop, two, one = cli._summary(runs, cases=10)
    assert loop["median_time_vs_loop"] == 1.0 and loop["median_cases_per_s"] == 0.75
    assert one["median_time_vs_loop"] == pytest.approx(1.1) and one["median_cpu_vs_loop"] == pytest.approx(1.1)
    assert one["median_worker_cpu_vs_loop"] == pytest.approx(1.05)
    assert one["median_this_process_cpu_per_case_ms"] == pytest.approx(67.5)
    assert one["median_outside_cases"] == pytest.approx(1 / 0.99 - 1)
    assert two["median_time_vs_loop"] == pytest.approx(0.6) and two["best_cases_per_s"] == pytest.approx(10 / 6)
    assert two["median_outside_cases"] == pytest.approx(12 / 11 - 1)
