"""Running cases: one case from its seed, chunks of cases on Dask workers (or in this process),
and the Parquet dataset the client streams the results to, one file per chunk."""

from __future__ import annotations

import collections
import dataclasses
import functools
import json
import math
import os
import pathlib
import sys
import time
import uuid

import numpy as np

from . import dispersions as disp
from .spec import Spec, load_model, resolve_function

META_FILE = "_campaign.json"  # "_" and "." prefixed files are not read by pandas.read_parquet(DIR)
REPORT_DIR = "_report"


def case_seed(master, case):
    """The case's seed: 63 bits from SeedSequence(master, spawn_key=(case,)), i.e. the case-th
    child of SeedSequence(master). Draws and sensor noise derive from it alone."""
    state = np.random.SeedSequence(master, spawn_key=(case,)).generate_state(1, np.uint64)[0]
    return int(state >> np.uint64(1))


@functools.lru_cache(maxsize=8)
def _nominal(model_json):
    return load_model(json.loads(model_json))


@functools.lru_cache(maxsize=8)
def _function(ref):
    return resolve_function(ref)


def _failures():
    """What a failing case raises (recorded, the campaign goes on); anything else is a bug and fails
    the chunk's task."""
    import spart

    return (spart.DynamicsError, spart.ModelError, ArithmeticError, np.linalg.LinAlgError)


def _simulate(spec, values, seed, log_path=None):
    """The scenario's metrics for a case's draws (may raise: the case then fails)."""
    if spec.scenario == "nps":
        from spart import nps

        options = disp.nps_options(spec.options, spec.dispersions, values)
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0,)))
        return nps.run(options, log_path=log_path, rng=rng)
    model, _ = disp.dispersed_model(_nominal(json.dumps(spec.model)), spec.dispersions, values)
    params = dict(spec.options)
    for d in spec.dispersions:
        params[d.name] = float(values[d.name][0]) if d.size == 1 else values[d.name]
    return _function(spec.scenario)(model, params, seed)


def run_case(spec: Spec, case: int, log_path=None) -> dict:
    """The dataset's row of a case: status pass, miss (a requirement missed, named in `missed`)
    or error (the run failed or diverged: spart.DynamicsError, spart.ModelError, ArithmeticError,
    LinAlgError or a non-finite metric; `reason` says which). Other exceptions are bugs: raised."""
    seed = case_seed(spec.seed, case)
    values = disp.draw(spec.dispersions, seed)
    row = dict(case=case, seed=seed, status="error", reason=None, missed=None, wall_seconds=0.0)
    row.update(disp.flatten(spec.dispersions, values))
    row.update({m: math.nan for m in spec.metrics})
    start = time.perf_counter()
    try:
        with np.errstate(all="ignore"):  # a diverging run is recorded, not warned about
            result = _simulate(spec, values, seed, log_path)
    except _failures() as e:  # a failed case is data, the campaign goes on
        row["reason"] = f"{type(e).__name__}: {e}"
        return row
    finally:
        row["wall_seconds"] = time.perf_counter() - start
    for m in spec.metrics:
        if m not in result:
            row["reason"] = f"the scenario returned no metric {m!r}"
            return row
        try:
            row[m] = float(result[m])
        except (TypeError, ValueError):
            row["reason"] = f"metric {m!r} is not a number: {result[m]!r}"
            return row
    bad = [m for m in spec.metrics if not math.isfinite(row[m])]
    if bad:
        row["reason"] = f"diverged: non-finite {', '.join(bad)}"
        return row
    missed = [r.metric for r in spec.requirements if not r.met(row[r.metric])]
    row["status"] = "miss" if missed else "pass"
    row["missed"] = ",".join(missed) if missed else None
    return row


def run_chunk(spec: Spec, cases) -> list:
    """Rows of a chunk of cases (what a Dask task runs)."""
    return [run_case(spec, k) for k in cases]


# --- the dataset -------------------------------------------------------------------------------

def schema(spec):
    import pyarrow as pa

    types = dict(case=pa.int64(), seed=pa.int64(), status=pa.string(), reason=pa.string(), missed=pa.string(),
                 wall_seconds=pa.float64())
    fields = [pa.field(c, types.get(c, pa.float64())) for c in spec.columns]
    meta = dict(name=spec.name, fingerprint=spec.fingerprint(), parameters=spec.parameter_columns,
                metrics=list(spec.metrics), requirements=[dataclasses.asdict(r) for r in spec.requirements])
    return pa.schema(fields, metadata={"spart.campaign": json.dumps(meta)})


def write_chunk(spec, out, rows):
    """One Parquet file per chunk, written whole then renamed (a stopped run leaves no half file)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = sorted(rows, key=lambda r: r["case"])
    table = pa.Table.from_pylist(rows, schema=schema(spec))
    name = f"part-{rows[0]['case']:07d}-{len(rows):05d}.parquet"
    tmp = pathlib.Path(out) / f".{name}.{uuid.uuid4().hex[:8]}.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, pathlib.Path(out) / name)


def done_cases(out):
    """Cases already in the dataset at `out`."""
    import pyarrow.parquet as pq

    parts = sorted(pathlib.Path(out).glob("part-*.parquet"))
    if not parts:
        return set()
    cases = pq.read_table(parts, columns=["case"]).column("case").to_pylist()
    return set(cases)


def read(out):
    """The dataset as a DataFrame, sorted by case."""
    import pandas as pd

    return pd.read_parquet(out).sort_values("case", kind="stable").reset_index(drop=True)


def _prepare(spec, out, resume):
    out = pathlib.Path(out)
    meta_path = out / META_FILE
    if meta_path.exists():
        meta = json.loads(meta_path.read_text())
        if not resume:
            raise FileExistsError(f"{out} already holds a campaign: --resume it or choose another --out")
        if meta["fingerprint"] != spec.fingerprint():
            raise ValueError(f"{out} holds another campaign (its spec differs from this one beyond the number of "
                             f"cases; stored spec in {meta_path}): refusing to resume")
        return done_cases(out)
    if out.exists() and any(out.glob("part-*.parquet")):
        raise FileExistsError(f"{out} holds Parquet parts but no {META_FILE}: refusing to mix campaigns")
    out.mkdir(parents=True, exist_ok=True)
    meta = dict(name=spec.name, fingerprint=spec.fingerprint(), spec_path=spec.path, spec=spec.text,
                columns=spec.columns)
    tmp = out / f".{META_FILE}.tmp"
    tmp.write_text(json.dumps(meta, indent=1))
    os.replace(tmp, meta_path)
    return set()


# --- progress ----------------------------------------------------------------------------------

class Progress:
    """cases done / total, failures, misses, rate and ETA on one line of stderr."""

    def __init__(self, total, already, stream=None, enabled=True):
        self.total, self.done, self.errors, self.misses = total, already, 0, 0
        self.already, self.start, self.stream, self.enabled = already, time.perf_counter(), stream or sys.stderr, enabled
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.last, self.last_done = 0.0, None

    def update(self, rows, final=False):
        self.done += len(rows)
        self.errors += sum(r["status"] == "error" for r in rows)
        self.misses += sum(r["status"] == "miss" for r in rows)
        now = time.perf_counter()
        if not self.enabled or (final and self.last_done == self.done):
            return
        if not (final or self.tty or now - self.last > 2.0 or self.done == self.total):
            return
        self.last, self.last_done = now, self.done
        elapsed = now - self.start
        ran = self.done - self.already
        rate = ran / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        width = 30
        bar = "#" * int(width * self.done / max(self.total, 1))
        eta_text = time.strftime("%H:%M:%S", time.gmtime(eta)) if math.isfinite(eta) else "--:--:--"
        line = (f"[{bar:<{width}}] {self.done}/{self.total} cases, {self.errors} errors, {self.misses} misses, "
                f"{rate:.1f} cases/s, ETA {eta_text}")
        self.stream.write(("\r" + line) if self.tty else line + "\n")
        if self.tty and (final or self.done == self.total):
            self.stream.write("\n")
        self.stream.flush()


# --- the engine --------------------------------------------------------------------------------

@dataclasses.dataclass
class Result:
    out: str
    total: int  #: cases of the campaign
    done: int  #: cases in the dataset
    ran: int  #: cases run now
    errors: int
    misses: int
    seconds: float
    lost: list  #: (cases, error) of chunks that failed as tasks (rerun them with resume)

    @property
    def complete(self):
        return self.done == self.total and not self.lost


class _Chunker:
    """Chunks sized to last about chunk_seconds from the measured time per case (or fixed). With
    several workers, guided towards the end: at most the remaining cases over twice the workers,
    so that the last chunks are single cases and the workers finish together."""

    def __init__(self, spec, todo, workers):
        self.todo, self.workers, self.spec = collections.deque(todo), max(workers, 1), spec
        self.seconds, self.count = 0.0, 0
        if spec.scenario == "nps":  # a first guess: ~0.1 s of wall time per simulated second
            self.guess = 0.1 * float(spec.options.get("duration", 10.0))
        else:
            self.guess = spec.chunk_seconds  # one case per chunk until measured

    def measured(self, rows):
        self.seconds += sum(r["wall_seconds"] for r in rows)
        self.count += len(rows)

    def next(self):
        if not self.todo:
            return None
        if self.spec.chunk_size:
            size = self.spec.chunk_size
        else:
            per_case = self.seconds / self.count if self.count else self.guess
            size = max(1, round(self.spec.chunk_seconds / max(per_case, 1e-6)))
            if self.workers > 1:
                size = min(size, max(1, math.ceil(len(self.todo) / (2 * self.workers))))
        return [self.todo.popleft() for _ in range(min(size, len(self.todo)))]


# A case holds the GIL for most of its run (the plant loop is Python calling spart), and each
# wake-up of a worker's event loop takes the GIL from it. With Dask's defaults (the statistical
# profiler every 10 ms, event-loop ticks every 20 ms, memory and system monitors) a case took
# 1.1 to 1.6 times as long in a worker as alone; with these, about 1 % longer (docs/performance.md,
# Campaigns). What is given up: the dashboard's profiles, and memory limits checked each second
# rather than ten times. Workers of an existing cluster take the same settings from their
# environment (worker_environment(), docs/campaigns.md).
WORKER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
}


def worker_environment():
    """WORKER_CONFIG as the environment variables a `dask worker` reads when it starts."""
    return {"DASK_" + key.upper().replace(".", "__").replace("-", "_"): str(value)
            for key, value in WORKER_CONFIG.items()}


def _local_cluster(workers, settings=WORKER_CONFIG):
    """A LocalCluster of `workers` single-threaded processes on loopback, with `settings` ({} for
    Dask's defaults: the bench compares them)."""
    import copy
    import logging

    import dask
    from dask.distributed import LocalCluster

    # The scheduler (in this process) reads the settings as it starts. Each nanny hands the worker
    # it starts, a restarted one too, the config it was given merged over the top level of its own:
    # so a copy of the whole "distributed" section, as set here.
    with dask.config.set(settings):
        distributed = copy.deepcopy(dask.config.get("distributed"))
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                            dashboard_address=":0", silence_logs=logging.ERROR, config={"distributed": distributed})


def run(spec: Spec, out, cases=None, workers=None, scheduler=None, client=None, resume=False, progress=True,
        on_chunk=None) -> Result:
    """Run the campaign's missing cases into the dataset at `out`.

    workers=0 runs in this process; otherwise on `client` (a dask.distributed.Client), on the
    cluster at `scheduler` ("tcp://host:port"), or on a LocalCluster of `workers` processes
    (default: the cores). `cases` overrides spec.cases. `on_chunk(cases, client)` is called after
    each chunk is written (tests stop or disturb a campaign with it)."""
    spec = spec.with_cases(cases) if cases is not None else spec
    done = _prepare(spec, out, resume)
    todo = [k for k in range(spec.cases) if k not in done]
    bar = Progress(spec.cases, len(done & set(range(spec.cases))), enabled=progress)
    start = time.perf_counter()
    lost, ran = [], []

    def record(rows):
        write_chunk(spec, out, rows)
        ran.extend(rows)
        bar.update(rows)

    if workers == 0 and client is None and scheduler is None:
        chunker = _Chunker(spec, todo, 1)
        while (chunk := chunker.next()) is not None:
            rows = run_chunk(spec, chunk)
            chunker.measured(rows)
            record(rows)
            if on_chunk:
                on_chunk(chunk, None)
    elif todo:
        lost = _run_dask(spec, todo, record, workers, scheduler, client, on_chunk)
    bar.update([], final=True)
    total_done = len(done_cases(out) & set(range(spec.cases)))
    return Result(str(out), spec.cases, total_done, len(ran), sum(r["status"] == "error" for r in ran),
                  sum(r["status"] == "miss" for r in ran), time.perf_counter() - start, lost)


def _run_dask(spec, todo, record, workers, scheduler, client, on_chunk):
    from dask.distributed import Client, as_completed

    owned = []
    if client is None:
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = _local_cluster(workers or os.cpu_count() or 1)
            owned.append(cluster)
            client = Client(cluster)
        owned.insert(0, client)
    lost, pending = [], {}  # future key -> (future, chunk)
    try:
        n_workers = max(len(client.scheduler_info(n_workers=-1)["workers"]), 1)
        chunker = _Chunker(spec, todo, n_workers)
        queue = as_completed()

        def submit():
            chunk = chunker.next()
            if chunk is not None:
                future = client.submit(run_chunk, spec, chunk, retries=spec.retries, pure=False,
                                       key=f"spart-campaign-{chunk[0]}-{uuid.uuid4().hex[:8]}")
                pending[future.key] = (future, chunk)
                queue.add(future)

        for _ in range(2 * n_workers):  # two in flight per worker: no idle gaps between chunks
            submit()
        for future in queue:
            _, chunk = pending.pop(future.key)
            try:
                rows = future.result()
            except Exception as e:  # noqa: BLE001 - the task itself failed past its retries
                lost.append((chunk, f"{type(e).__name__}: {e}"))
                submit()
                continue
            chunker.measured(rows)
            submit()  # before writing: the workers stay busy while the client writes
            record(rows)
            if on_chunk:
                on_chunk(chunk, client)
    finally:
        if pending:  # stopped early: drop what is still queued (resume runs it)
            client.cancel([f for f, _ in pending.values()])
        for thing in owned:
            thing.close()
    return lost


def time_cases(spec: Spec, out=None):
    """(wall s, CPU s of this process, rows) of the spec's cases: a plain loop of run_case with out
    None, else the engine in this process writing its dataset to out (what the bench times)."""
    cpu, start = time.process_time(), time.perf_counter()
    if out is None:
        rows = [run_case(spec, k) for k in range(spec.cases)]
    else:
        run(spec, out, workers=0, progress=False)
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    return seconds, cpu, rows if out is None else read(out).to_dict("records")


def rerun(spec: Spec, case: int, log_path=None) -> dict:
    """One case alone, in this process: the same row as the dataset's (bit for bit, wall time aside)."""
    if not 0 <= case:
        raise ValueError(f"--case must be >= 0, got {case}")
    return run_case(spec, case, log_path)
