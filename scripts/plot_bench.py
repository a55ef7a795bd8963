#!/usr/bin/env python3
"""Time per call against n for each algorithm, from `spart bench --csv` or `--json` output
(docs/performance.md).

    scripts/plot_bench.py bench.json docs/images/bench.png --title "core algorithms"
    scripts/plot_bench.py bench.json docs/images/bench_derivatives.png \\
        --algos id_derivatives,fd_derivatives,inverse_inertia,fd,id --title "derivatives"

Needs matplotlib (scripts/bench's venv: build/pin-venv/bin/pip install matplotlib).
Plots the chain sweep of the given algorithms (default: the nine of the main table): spart at
fixed sizes (double and float) and Pinocchio (double), log-log, the fastest round of each case
(min_ns: the statistic docs/performance.md compares, as the least disturbed by a shared
machine). A JSON source names the machine, compiler, flags and libraries under the title; a
panel without a Pinocchio curve says why.
"""
import argparse
import csv
import json
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter  # noqa: E402

ALGOS = ["kinematics", "velocities", "jacobian", "H", "C", "id", "id_floating", "fd", "fd_hsolve"]
SERIES = [("spart", "fixed", "double", "-o", "spart double"), ("spart", "fixed", "float", "--s", "spart float"),
          ("pinocchio", "dynamic", "double", ":^", "Pinocchio double")]
# spart's algorithms that Pinocchio has no function for (docs/performance.md)
NO_PINOCCHIO = {"id_floating": "no Pinocchio counterpart\n(floating-base inverse dynamics)",
                "fd_hsolve": "no Pinocchio counterpart\n(forward dynamics through H and Cholesky)",
                "linearize_rk4": "no Pinocchio counterpart\n(a plant step with its A and B)"}


def machine_line(machine: dict) -> str:
    parts = [f"{machine.get('cpu', '?')}, {machine.get('num_cpus', '?')} CPUs at {machine.get('mhz_per_cpu', '?')} MHz",
             # __VERSION__: GCC's is the bare number, clang's names itself
             (f"GCC {machine['compiler']}" if machine["compiler"][:1].isdigit() else machine["compiler"])
             if machine.get("compiler") else None,
             machine.get("flags"), f"Eigen {machine['eigen']}" if "eigen" in machine else None,
             f"Pinocchio {machine['pinocchio']}" if machine.get("pinocchio") else None,
             f"spart {machine['spart']}" if "spart" in machine else None, machine.get("date", "")[:10] or None]
    return "; ".join(p for p in parts if p)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source", help="spart bench --json or --csv output")
    ap.add_argument("target", help="image to write")
    ap.add_argument("--algos", default=",".join(ALGOS), help="comma-separated algorithms, one panel each")
    ap.add_argument("--title", default="", help="what the figure shows (beside the fixed part of the title)")
    args = ap.parse_args()
    algos = args.algos.split(",")

    points = defaultdict(list)
    machine = {}
    with open(args.source, newline="") as f:
        if args.source.endswith(".json"):
            data = json.load(f)
            rows, machine = data["results"], data.get("machine", {})
        else:
            rows = list(csv.DictReader(f))
        for row in rows:
            if not row["model"].startswith("chain"):
                continue
            key = (row["algo"], row["library"], row["path"], row["scalar"])
            points[key].append((int(row["n"]), float(row["min_ns"])))
    cols = min(3, len(algos))
    rows_of_plots = (len(algos) + cols - 1) // cols
    fig, axes = plt.subplots(rows_of_plots, cols, figsize=(4 * cols, 3.7 * rows_of_plots + 0.4), sharex=True,
                             squeeze=False)
    for ax, algo in zip(axes.flat, algos):
        for library, path, scalar, style, label in SERIES:
            data = sorted(points.get((algo, library, path, scalar), []))
            if data:
                ax.plot([n for n, _ in data], [t / 1000.0 for _, t in data], style, label=label, markersize=4)
        if not points.get((algo, "pinocchio", "dynamic", "double")):
            ax.text(0.04, 0.96, NO_PINOCCHIO.get(algo, "no Pinocchio in this run"), transform=ax.transAxes,
                    va="top", fontsize=8, color="0.35")
        ax.set_title(algo)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        # labels at 1, 2, 5 of each decade, as plain numbers; none at the minor ticks
        ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylabel("µs per call")
    for i, ax in enumerate(list(axes.flat)[:len(algos)]):
        if i + cols < len(algos):  # a panel below it carries the x axis's labels
            ax.tick_params(labelbottom=False)
        else:
            ax.tick_params(labelbottom=True)
            ax.set_xlabel("joints n")
    for ax in list(axes.flat)[len(algos):]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=8, loc="lower right")
    title = "spart bench" + (f": {args.title}" if args.title else "") + \
            ", serial chains on a floating base (fastest of the rounds)"
    fig.suptitle(title + ("\n" + machine_line(machine) if machine else ""), fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.96 if machine else 0.98))
    fig.savefig(args.target, dpi=110)
    print(f"plot_bench.py: wrote {args.target}")


if __name__ == "__main__":
    main()
