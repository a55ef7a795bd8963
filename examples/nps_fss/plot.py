#!/usr/bin/env python3
"""Plot a spart-nps-fss log: snapshots of the base and arm along the path (like Fig. 4 of the
SPART paper) and time series of the errors, joints, torques and momentum.

    build/release/examples/spart-nps-fss -o nps_fss.csv
    python3 examples/nps_fss/plot.py nps_fss.csv -o nps_fss.png

Needs matplotlib (Debian: python3-matplotlib); nothing else of spart depends on it.
"""
import argparse
import csv
import math
import sys

BASE_SIDE = 0.75  # m, the simulator's base (SPART paper Table 2)
JOINT_LIMITS_DEG = (90, 115, 115, 115)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot.py: {path} has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def base_outline(x, y, yaw):
    h = BASE_SIDE / 2
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(h, h), (-h, h), (-h, -h), (h, -h), (h, h)]
    return [x + c * a - s * b for a, b in corners], [y + s * a + c * b for a, b in corners]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", help="CSV written by spart-nps-fss")
    ap.add_argument("-o", "--output", default="nps_fss.png", help="image to write (png, pdf, svg)")
    ap.add_argument("--snapshots", type=int, default=6, help="arm snapshots drawn along the maneuver")
    args = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot.py: matplotlib is missing (Debian: apt-get install python3-matplotlib)")

    d = read(args.log)
    t = d["time"]
    n = len(t)
    yaw = [2 * math.atan2(z, w) for z, w in zip(d["base_qz"], d["base_qw"])]

    fig = plt.figure(figsize=(13, 8.5))
    grid = fig.add_gridspec(5, 2, width_ratios=(1.25, 1), hspace=0.65, wspace=0.22)
    ax = fig.add_subplot(grid[:, 0])
    picks = sorted({round(i * (n - 1) / max(1, args.snapshots - 1)) for i in range(args.snapshots)})
    cmap = plt.get_cmap("viridis")
    for j, i in enumerate(picks):
        colour = cmap(j / max(1, len(picks) - 1))
        bx, by = base_outline(d["base_x"][i], d["base_y"][i], yaw[i])
        ax.fill(bx, by, color=colour, alpha=0.15)
        ax.plot(bx, by, color=colour, lw=1)
        xs = [d[f"j{k}_x"][i] for k in range(1, 5)] + [d["ee_x"][i]]
        ys = [d[f"j{k}_y"][i] for k in range(1, 5)] + [d["ee_y"][i]]
        ax.plot(xs, ys, "-o", color=colour, lw=2.5, ms=4, label=f"arm at t = {t[i]:.1f} s")
        # the base's pointing axis, towards the end-effector
        ax.plot([d["base_x"][i], d["ee_x"][i]], [d["base_y"][i], d["ee_y"][i]], ":", color=colour, lw=0.8,
                label="base pointing axis (base CoM to end-effector)" if j == 0 else None)
    first = picks[0]
    ax.annotate(f"base ({BASE_SIDE} m square,\nits outline at each time)", (d["base_x"][first], d["base_y"][first]),
                xytext=(d["base_x"][first] + 0.75 * BASE_SIDE, d["base_y"][first] + 0.4 * BASE_SIDE), textcoords="data",
                ha="left", fontsize=8,
                arrowprops=dict(arrowstyle="->", lw=0.6))
    ax.plot(d["ref_x"], d["ref_y"], "k--", lw=1, label="path")
    ax.plot(d["ee_x"], d["ee_y"], "r-", lw=1, label="end-effector")
    ax.plot(d["base_x"], d["base_y"], "b-", lw=1, label="base CoM")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Desired-reaction maneuver: straight path at 0 deg, base pointing at the end-effector")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)

    deg = 180 / math.pi
    panels = [
        ("end-effector distance from the path [mm]", [("path error", [e * 1e3 for e in d["path_error"]])]),
        ("angle errors [mdeg]", [("end-effector orientation", [e * deg * 1e3 for e in d["orientation_error"]]),
                                 ("base pointing", [e * deg * 1e3 for e in d["pointing_error"]])]),
        ("joint angles [deg] (limits dashed)", [(f"q{k}", [q * deg for q in d[f"q{k}"]]) for k in range(1, 5)]),
        ("joint torques [N m]", [(f"tau{k}", d[f"tau{k}"]) for k in range(1, 5)]),
        ("momentum (stays zero)", [("|p| [kg m/s]", [math.hypot(a, b) for a, b in zip(d["momentum_x"], d["momentum_y"])]),
                                   ("L_z [kg m^2/s]", d["angular_momentum_z"])]),
    ]
    for row, (title, series) in enumerate(panels):
        a = fig.add_subplot(grid[row, 1])
        for label, values in series:
            a.plot(t, values, lw=1.2, label=label)
        if row == 2:
            for k, lim in enumerate(JOINT_LIMITS_DEG):
                colour = a.lines[k].get_color()
                a.axhline(lim, color=colour, ls="--", lw=0.6)
                a.axhline(-lim, color=colour, ls="--", lw=0.6)
        a.set_title(title, fontsize=10)
        a.legend(fontsize=7, loc="upper right", ncol=len(series))
        a.grid(alpha=0.3)
        if row == len(panels) - 1:
            a.set_xlabel("time [s]")
    fig.savefig(args.output, dpi=110, bbox_inches="tight")
    print(f"plot.py: wrote {args.output}")


if __name__ == "__main__":
    main()
