#!/usr/bin/env python3
"""What a Dask worker costs a campaign's case (docs/performance.md, Campaigns): the same cases
timed in pairs, alone in a process of their own, then inside the one worker of a local cluster
(a task that times its own loop, so that scheduling is left out), and the median over the pairs
of the worker's time over the alone time. Run with the Python that has spart installed:

    build/python-venv/bin/python scripts/campaign_worker_cost.py examples/campaign/nps.toml
    ... --dask-defaults        the cluster with Dask's default worker settings
    ... --stop-callbacks       and every periodic callback of the worker stopped
"""

import argparse
import concurrent.futures
import multiprocessing
import statistics


def _stop_callbacks(dask_worker):
    for callback in dask_worker.periodic_callbacks.values():
        callback.stop()
    return sorted(dask_worker.periodic_callbacks)


def main():
    from dask.distributed import Client
    from spart.campaign import engine, load

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("spec")
    p.add_argument("--pairs", type=int, default=20)
    p.add_argument("--cases", type=int, default=2, help="cases per timing (default 2)")
    p.add_argument("--dask-defaults", action="store_true")
    p.add_argument("--stop-callbacks", action="store_true")
    a = p.parse_args()
    spec = load(a.spec).with_cases(a.cases)
    alone = concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn"))
    settings = {} if a.dask_defaults else engine.WORKER_CONFIG
    with engine._local_cluster(1, settings) as cluster, Client(cluster) as client:
        alone.submit(engine.time_cases, spec.with_cases(1), None).result()  # imports, before the clock
        client.submit(engine.time_cases, spec.with_cases(1), None, pure=False).result()
        if a.stop_callbacks:
            client.run(_stop_callbacks)
        wall, cpu = [], []
        for _ in range(a.pairs):
            s0, c0, _ = alone.submit(engine.time_cases, spec, None).result()
            s1, c1, _ = client.submit(engine.time_cases, spec, None, pure=False).result()
            wall.append(s1 / s0)
            cpu.append(c1 / c0)
    alone.shutdown()
    q = statistics.quantiles(wall, n=4)
    label = "Dask defaults" if a.dask_defaults else "the engine's settings"
    label += ", every periodic callback stopped" if a.stop_callbacks else ""
    print(f"{spec.name}, {a.pairs} pairs of {a.cases} cases, {label}: worker / alone, wall time median "
          f"{statistics.median(wall):.3f} (quartiles {q[0]:.3f}, {q[2]:.3f}), CPU time median {statistics.median(cpu):.3f}")


if __name__ == "__main__":
    main()
