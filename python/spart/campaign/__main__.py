"""python -m spart.campaign {run,rerun,report,bench} (docs/campaigns.md)."""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import math
import multiprocessing
import os
import statistics
import sys
import tempfile
import time

from . import engine
from .report import report
from .spec import SpecError, load


def _json_value(v):
    if hasattr(v, "item"):
        v = v.item()
    return None if isinstance(v, float) and math.isnan(v) else v


def _run(a):
    spec = load(a.spec)
    result = engine.run(spec, a.out, cases=a.cases, workers=a.workers, scheduler=a.scheduler, resume=a.resume,
                        progress=not a.quiet)
    for chunk, error in result.lost:
        print(f"lost chunk of cases {chunk[0]}..{chunk[-1]}: {error}", file=sys.stderr)
    print(f"{result.ran} cases run in {result.seconds:.1f} s ({result.errors} errors, {result.misses} misses); "
          f"{result.done}/{result.total} in {a.out}")
    if not a.no_report and result.done:
        print(f"report: {report(spec.with_cases(result.total), a.out, plots=not a.no_plots)}")
    if not result.complete:
        print("incomplete: run again with --resume to run the missing cases", file=sys.stderr)
        return 1
    return 0


def _rerun(a):
    spec = load(a.spec)
    row = engine.rerun(spec, a.case, log_path=a.log)
    print(json.dumps({k: _json_value(v) for k, v in row.items()}))
    return 0


def _report(a):
    spec = load(a.spec)
    cases = a.cases or max(spec.cases, len(engine.done_cases(a.out)))
    print(report(spec.with_cases(cases), a.out, plots=not a.no_plots))
    return 0


def _processes():
    """This process and its children (the local cluster's scheduler and client live here; nannies
    and workers are children), to be sampled before and after a run."""
    import psutil  # a dependency of dask.distributed

    me = psutil.Process()
    return [me] + me.children(recursive=True)


def _cpu_seconds(processes):
    """CPU time of each of `processes` (user + system); a process that has gone raises: its time
    would be missing from the difference."""
    import psutil

    try:
        return [sum(p.cpu_times()[:2]) for p in processes]
    except psutil.NoSuchProcess as e:
        raise RuntimeError(f"a process of the run ended during it ({e}): its CPU time cannot be counted") from e


def _summary(runs, cases):
    """Per engine, medians over the rounds from runs[engine] = [(wall s, CPU s, summed case wall s,
    workers, CPU s of this process) per round], each against the same round's plain loop (the
    first engine), so that the machine's drift cancels: time_vs_loop (above 1: slower than the
    loop), cpu_vs_loop (every process), worker_cpu_vs_loop (the processes that ran the cases),
    this process's CPU per case (a local cluster's client and scheduler), and outside_cases, the
    workers' time not spent in a case (scheduling, transfers, the idle end)."""
    med = statistics.median
    loop = next(iter(runs.values()))
    return [dict(engine=name, cases=cases, rounds=len(r),
                 best_cases_per_s=max(cases / x[0] for x in r),
                 median_cases_per_s=med([cases / x[0] for x in r]),
                 median_time_vs_loop=med([x[0] / lx[0] for x, lx in zip(r, loop)]),
                 median_cpu_per_case_ms=med([1e3 * x[1] / cases for x in r]),
                 median_cpu_vs_loop=med([x[1] / lx[1] for x, lx in zip(r, loop)]),
                 median_worker_cpu_vs_loop=med([(x[1] - x[4]) / lx[1] for x, lx in zip(r, loop)]),
                 median_this_process_cpu_per_case_ms=med([1e3 * x[4] / cases for x in r]),
                 median_outside_cases=med([x[3] * x[0] / x[2] - 1 for x in r]))
            for name, r in runs.items()]


def _bench(a):
    """Cases per second in interleaved rounds (docs/campaigns.md, Speed): a plain loop of the cases
    (the scenario alone, nothing written), the engine in one process, then local clusters of 1..W
    workers (started anew each round, before the clock), each engine writing its Parquet dataset;
    besides wall time, the CPU time of every process of the run."""
    from dask.distributed import Client

    if a.cases < 1 or a.rounds < 1 or a.workers < 1:
        raise ValueError("bench: --cases, --rounds and --workers must be >= 1")
    spec = load(a.spec).with_cases(a.cases)
    settings = {} if a.dask_defaults else engine.WORKER_CONFIG
    engines = ["plain loop", "engine, this process"] + [f"engine, {w} worker{'s' * (w > 1)}"
                                                         for w in range(1, a.workers + 1)]
    # The loop and the in-process engine run in a process of their own, as a user's script would
    # (in this one, a local cluster's scheduler shares the interpreter); every engine's processes
    # are new each round and have run one case before the clock, so that none is warmer than the
    # others; only the cluster being timed exists (an idle one still takes CPU from the other vCPU).
    spawn = multiprocessing.get_context("spawn")
    runs = {e: [] for e in engines}
    for k in range(a.rounds):
        for i in [(j + k) % len(engines) for j in range(len(engines))]:  # each round's order rotated
            name = engines[i]
            with tempfile.TemporaryDirectory() as out:
                if i < 2:
                    with concurrent.futures.ProcessPoolExecutor(1, mp_context=spawn) as alone, \
                            tempfile.TemporaryDirectory() as warm:
                        alone.submit(engine.time_cases, spec.with_cases(1), warm if i else None).result()  # off the clock
                        time.sleep(1.0)
                        seconds, cpu, rows = alone.submit(engine.time_cases, spec, out if i else None).result()
                        client_cpu = 0.0
                else:
                    with engine._local_cluster(i - 1, settings) as cluster, Client(cluster) as client:
                        client.run(engine.time_cases, spec.with_cases(1), None)  # each worker, off the clock
                        time.sleep(1.0)  # the processes' start settles
                        processes = _processes()
                        before, start = _cpu_seconds(processes), time.perf_counter()
                        engine.run(spec, out, client=client, progress=False)
                        seconds = time.perf_counter() - start
                        after = _cpu_seconds(processes)
                        cpu, client_cpu = sum(after) - sum(before), after[0] - before[0]
                    rows = engine.read(out).to_dict("records")
            if len(rows) != spec.cases:
                raise RuntimeError(f"{name}: {len(rows)} of {spec.cases} cases in the dataset")
            runs[name].append((seconds, cpu, sum(r["wall_seconds"] for r in rows), max(i - 1, 1), client_cpu))
    results = _summary(runs, spec.cases)
    if a.json:
        print(json.dumps(dict(spec=spec.name, cores=os.cpu_count(), dask_defaults=a.dask_defaults, results=results),
                         indent=1))
        return 0
    print(f"{spec.name}: {spec.cases} cases per engine and round, {a.rounds} interleaved rounds, "
          f"{os.cpu_count()} cores{', Dask defaults' if a.dask_defaults else ''}. Medians over the rounds of: "
          "cases/s; time, CPU time of all processes and of the workers against the same round's plain "
          "loop; this process's CPU per case (client, scheduler); the workers' time outside the cases.")
    print(f"  {'':22s} {'best/s':>7s} {'cases/s':>7s} {'time':>7s} {'CPU':>7s} {'workers':>7s} {'here ms':>7s} "
          f"{'outside':>8s}")
    for r in results:
        print(f"  {r['engine']:22s} {r['best_cases_per_s']:7.2f} {r['median_cases_per_s']:7.2f} "
              f"{r['median_time_vs_loop']:7.3f} {r['median_cpu_vs_loop']:7.3f} {r['median_worker_cpu_vs_loop']:7.3f} "
              f"{r['median_this_process_cpu_per_case_ms']:7.1f} {100 * r['median_outside_cases']:7.1f}%")
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m spart.campaign", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a campaign into a Parquet dataset")
    r.add_argument("spec")
    r.add_argument("--out", required=True, help="the dataset's directory")
    r.add_argument("--cases", type=int, help="number of cases (default: the spec's campaign.cases)")
    r.add_argument("--workers", type=int, help="local worker processes (default: the cores; 0: this process)")
    r.add_argument("--scheduler", help="an existing Dask scheduler, tcp://HOST:PORT")
    r.add_argument("--resume", action="store_true", help="run only the cases missing from --out")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--no-report", action="store_true")
    r.add_argument("--no-plots", action="store_true")
    r.set_defaults(func=_run)
    q = sub.add_parser("rerun", help="rerun one case alone; prints its row as JSON")
    q.add_argument("spec")
    q.add_argument("--case", type=int, required=True)
    q.add_argument("--log", help="nps scenario: write the run's CSV log here")
    q.set_defaults(func=_rerun)
    t = sub.add_parser("report", help="(re)write DIR/_report/report.md and its plots")
    t.add_argument("spec")
    t.add_argument("--out", required=True)
    t.add_argument("--cases", type=int)
    t.add_argument("--no-plots", action="store_true")
    t.set_defaults(func=_report)
    b = sub.add_parser("bench", help="cases per second: one process vs local clusters")
    b.add_argument("spec")
    b.add_argument("--cases", type=int, default=20, help="cases per engine and round (default 20)")
    b.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    b.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="up to this many workers")
    b.add_argument("--json", action="store_true", help="print the results as JSON")
    b.add_argument("--dask-defaults", action="store_true",
                   help="the clusters with Dask's default worker settings, not the engine's (WORKER_CONFIG)")
    b.set_defaults(func=_bench)
    a = p.parse_args(argv)
    if getattr(a, "scheduler", None) and a.workers is not None:
        p.error("--workers and --scheduler exclude each other")
    try:
        return a.func(a)
    except SpecError as e:
        print(f"bad spec {a.spec}: {e}", file=sys.stderr)
        return 2
    except (FileExistsError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
