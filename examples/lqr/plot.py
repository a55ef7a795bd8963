#!/usr/bin/env python3
"""Plot a spart-lqr log: the end-effector's and the base's excursions in the plane after the
push, and the time series of the errors and of the actuators, LQR against computed torque.

    build/release/examples/spart-lqr -o lqr.csv
    python3 examples/lqr/plot.py lqr.csv -o lqr.png

Needs matplotlib (Debian: python3-matplotlib); nothing else of spart depends on it.
"""
import argparse
import csv
import math
import sys

LABELS = {"lqr": "LQR", "computed_torque": "computed torque"}
COLOURS = {"lqr": "tab:blue", "computed_torque": "tab:orange"}


def read(path):
    """The log's columns, one dict of lists per controller."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot.py: {path} has no rows")
    runs = {}
    for r in rows:
        run = runs.setdefault(r["controller"], {k: [] for k in r if k != "controller"})
        for k, v in r.items():
            if k != "controller":
                run[k].append(float(v))
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", help="CSV written by spart-lqr")
    ap.add_argument("-o", "--output", default="lqr.png", help="image to write (png, pdf, svg)")
    args = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot.py: matplotlib is missing (Debian: apt-get install python3-matplotlib)")

    runs = read(args.log)
    deg = 180 / math.pi
    fig = plt.figure(figsize=(13, 7.5))
    grid = fig.add_gridspec(4, 2, width_ratios=(1, 1.25), hspace=0.55, wspace=0.22)
    ax = fig.add_subplot(grid[:, 0])
    for name, d in runs.items():
        c = COLOURS.get(name, None)
        ax.plot([e * 1e3 for e in d["ee_error_x"]], [e * 1e3 for e in d["ee_error_y"]], "-", color=c, lw=1.5,
                label=f"end-effector, {LABELS.get(name, name)}")
        ax.plot([e * 1e3 for e in d["base_x"]], [e * 1e3 for e in d["base_y"]], "--", color=c, lw=2.2,
                label=f"base CoM, {LABELS.get(name, name)} (inset, in um)")
    ax.plot([0], [0], "k+", ms=12, label="hold position")
    # The base moves a hundredth of the end-effector: its paths again, magnified, in an inset.
    inset = ax.inset_axes([0.6, 0.04, 0.37, 0.3])
    for name, d in runs.items():
        inset.plot([e * 1e6 for e in d["base_x"]], [e * 1e6 for e in d["base_y"]], "-", color=COLOURS.get(name, None),
                   lw=1.6)
    inset.plot([0], [0], "k+", ms=8)
    inset.set_title("base CoM [um]", fontsize=8)
    inset.tick_params(labelsize=7)
    inset.set_aspect("equal", adjustable="datalim")
    inset.grid(alpha=0.3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x from hold [mm]")
    ax.set_ylabel("y from hold [mm]")
    ax.set_title("Excursions after a push on the end-effector")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)

    panels = [
        ("end-effector error [mm]", lambda d: [math.hypot(a, b) * 1e3 for a, b in zip(d["ee_error_x"], d["ee_error_y"])]),
        ("base yaw (solid) and largest joint (dashed) error [mdeg]", None),
        ("thruster force [N] (solid), wheel torque [N m] (dashed)", None),
        ("largest joint torque [N m]", lambda d: [max(abs(d[f"tau{k}"][i]) for k in range(1, 5)) for i in range(len(d["time"]))]),
    ]
    for row, (title, series) in enumerate(panels):
        a = fig.add_subplot(grid[row, 1])
        for name, d in runs.items():
            c, label, t = COLOURS.get(name, None), LABELS.get(name, name), d["time"]
            if row == 1:
                a.plot(t, [abs(e) * deg * 1e3 for e in d["yaw_error"]], "-", color=c, lw=1.2, label=label)
                a.plot(t, [max(abs(d[f"joint_error{k}"][i]) for k in range(1, 5)) * deg * 1e3 for i in range(len(t))],
                       "--", color=c, lw=1.0)
            elif row == 2:
                a.plot(t, [math.hypot(a_, b) for a_, b in zip(d["force_x"], d["force_y"])], "-", color=c, lw=1.2,
                       label=label)
                a.plot(t, [abs(w) for w in d["wheel_torque"]], "--", color=c, lw=1.0)
            else:
                a.plot(t, series(d), "-", color=c, lw=1.2, label=label)
            pushed = [ti for ti, px, py in zip(t, d["push_x"], d["push_y"]) if px or py]
            if pushed and name == next(iter(runs)):
                a.axvspan(min(pushed), max(pushed) + (t[1] - t[0]), color="grey", alpha=0.3, lw=0)
        a.set_title(title, fontsize=10)
        a.legend(fontsize=7, loc="upper right")
        a.grid(alpha=0.3)
        if row == len(panels) - 1:
            a.set_xlabel("time [s] (grey: the push)")
    fig.savefig(args.output, dpi=110, bbox_inches="tight")
    print(f"plot.py: wrote {args.output}")


if __name__ == "__main__":
    main()
