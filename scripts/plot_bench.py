#!/usr/bin/env python3
"""Time per call against n for each algorithm, from `spart bench --csv` or `--json` output
(docs/performance.md).

    scripts/plot_bench.py bench.csv docs/images/bench.png
    scripts/plot_bench.py bench.json docs/images/bench_derivatives.png id_derivatives,fd_derivatives,inverse_inertia

Needs matplotlib (scripts/bench's venv: build/pin-venv/bin/pip install matplotlib).
Plots the chain sweep of the given algorithms (default: the nine of the main table): spart at fixed sizes (double and float) and Pinocchio (double), log-log,
the fastest round of each case (min_ns: the statistic docs/performance.md compares, as the
least disturbed by a shared machine).
"""
import csv
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ALGOS = ["kinematics", "velocities", "jacobian", "H", "C", "id", "id_floating", "fd", "fd_hsolve"]
SERIES = [("spart", "fixed", "double", "-o", "spart double"), ("spart", "fixed", "float", "--s", "spart float"),
          ("pinocchio", "dynamic", "double", ":^", "Pinocchio double")]


def main(source: str, target: str, algos: list) -> None:
    points = defaultdict(list)
    with open(source, newline="") as f:
        rows = json.load(f)["results"] if source.endswith(".json") else list(csv.DictReader(f))
        for row in rows:
            if not row["model"].startswith("chain"):
                continue
            key = (row["algo"], row["library"], row["path"], row["scalar"])
            points[key].append((int(row["n"]), float(row["min_ns"])))
    cols = min(3, len(algos))
    rows_of_plots = (len(algos) + cols - 1) // cols
    fig, axes = plt.subplots(rows_of_plots, cols, figsize=(4 * cols, 3.7 * rows_of_plots), sharex=True, squeeze=False)
    for ax, algo in zip(axes.flat, algos):
        for library, path, scalar, style, label in SERIES:
            data = sorted(points.get((algo, library, path, scalar), []))
            if data:
                ax.plot([n for n, _ in data], [t / 1000.0 for _, t in data], style, label=label, markersize=4)
        ax.set_title(algo)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("joints n")
        ax.set_ylabel("µs per call")
    axes.flat[0].legend()
    fig.suptitle("spart bench: serial chains on a floating base (fastest of the rounds)")
    fig.tight_layout()
    fig.savefig(target, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3].split(",") if len(sys.argv) == 4 else ALGOS)
