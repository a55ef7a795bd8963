"""python -m spart.campaign {run,rerun,report,bench} (docs/campaigns.md)."""

from __future__ import annotations

import argparse
import json
import math
import os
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


def _bench(a):
    """Cases per second: this process's loop, then local clusters of 1..W workers."""
    spec = load(a.spec)
    print(f"{spec.name}: {a.cases} cases per engine, {os.cpu_count()} cores")
    rates = {}
    for workers in [0] + list(range(1, a.workers + 1)):
        with tempfile.TemporaryDirectory() as out:
            client = cluster = None
            if workers:
                from dask.distributed import Client

                cluster = engine._local_cluster(workers)
                client = Client(cluster)
            start = time.perf_counter()
            result = engine.run(spec, out, cases=a.cases, client=client, workers=workers, progress=False)
            seconds = time.perf_counter() - start
            if client is not None:
                client.close()
                cluster.close()
        rate = result.ran / seconds
        rates[workers] = rate
        label = "single process loop" if workers == 0 else f"local cluster, {workers} worker{'s' * (workers > 1)}"
        print(f"  {label:28s} {rate:7.2f} cases/s  ({seconds:.2f} s, x{rate / rates[0]:.2f})")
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
    b.add_argument("--cases", type=int, default=40)
    b.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="up to this many workers")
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
