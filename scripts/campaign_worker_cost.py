#!/usr/bin/env python3
"""What a Dask worker costs a campaign's case (docs/performance.md, Campaigns): the same cases
timed in pairs, alone in a process of their own, then inside the one worker of a local cluster
(a task that times its own loop, so that scheduling is left out), and the median over the pairs
of the worker's time over the alone time. Run with the Python that has spart installed:

    build/python-venv/bin/python scripts/campaign_worker_cost.py examples/campaign/nps.toml
    ... --dask-defaults        the cluster with Dask's default worker settings
    ... --stop-callbacks       and every periodic callback of the worker stopped
    ... --engine               instead, the whole engine case by case (below)

With --engine, each round runs N cases (--cases, e.g. 24) as a plain loop in a new process and
through engine.run on a new local cluster of one worker (each warmed by one case first), and
pairs each case's wall time in the worker with the same case's alone: the median of those
ratios over every case of every round is what the engine costs per case, and with the share of
time outside the cases in each run, the engine's time over the loop's follows.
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
    p.add_argument("--engine", action="store_true")
    p.add_argument("--rounds", type=int, default=4, help="--engine: rounds (default 4)")
    a = p.parse_args()
    spec = load(a.spec).with_cases(a.cases)
    if a.engine:
        return _engine_case_by_case(spec, a.rounds, {} if a.dask_defaults else engine.WORKER_CONFIG)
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


def _engine_case_by_case(spec, rounds, settings):
    import tempfile
    import time

    from dask.distributed import Client
    from spart.campaign import engine

    spawn = multiprocessing.get_context("spawn")
    ratios, outside_loop, outside_engine = [], [], []
    for _ in range(rounds):
        with concurrent.futures.ProcessPoolExecutor(1, mp_context=spawn) as alone:
            alone.submit(engine.time_cases, spec.with_cases(1), None).result()
            time.sleep(1.0)
            seconds, _, rows = alone.submit(engine.time_cases, spec, None).result()
        alone_case = [r["wall_seconds"] for r in rows]
        outside_loop.append(seconds / sum(alone_case) - 1)
        with tempfile.TemporaryDirectory() as out:
            with engine._local_cluster(1, settings) as cluster, Client(cluster) as client:
                client.run(engine.time_cases, spec.with_cases(1), None)
                time.sleep(1.0)
                start = time.perf_counter()
                engine.run(spec, out, client=client, progress=False)
                seconds = time.perf_counter() - start
            worker_case = [r["wall_seconds"] for r in engine.read(out).to_dict("records")]
        outside_engine.append(seconds / sum(worker_case) - 1)
        ratios += [w / a for w, a in zip(worker_case, alone_case)]
    per_case = statistics.median(ratios)
    q = statistics.quantiles(ratios, n=4)
    o_loop, o_engine = statistics.median(outside_loop), statistics.median(outside_engine)
    print(f"{spec.name}, {rounds} rounds of {spec.cases} cases, 1 worker: a case in the engine's worker over "
          f"the same case alone, median {per_case:.3f} (quartiles {q[0]:.3f}, {q[2]:.3f}) of {len(ratios)} pairs; "
          f"time outside the cases {100 * o_engine:.1f} % (engine), {100 * o_loop:.1f} % (loop); so the "
          f"engine's time over the loop's {per_case * (1 + o_engine) / (1 + o_loop):.3f}")


if __name__ == "__main__":
    main()
