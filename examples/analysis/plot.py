#!/usr/bin/env python3
"""Draw figures like the SPART paper's Fig. 5, 6 and 7 for the planar exemplary arms: runs
spart-analysis into a temporary directory, then writes three pictures.

    python3 examples/analysis/plot.py --program build/release/examples/spart-analysis -o docs/images

  analysis_workspace.png       Fig. 5: fixed-vehicle workspace and km, 2 links vs 3 links
  analysis_straight_paths.png  Fig. 6: straight-path workspace of the NPS arm, base floating
  analysis_ellipse.png         Fig. 7: fixed-base manipulability ellipses of a 3-link arm

Needs matplotlib and numpy (Debian: python3-matplotlib); nothing else of spart depends on it.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

BASE_SIDE = 0.75  # m (SPART paper Table 2)
PATH_START = (0.161, -0.694, -0.007, 1.578)  # spart-analysis straight-paths' default start
ELLIPSE_JOINTS = (0.3, 1.2, 0.9)  # spart-analysis manipulability's default for 3 links [rad]


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run(program, *args):
    done = subprocess.run([program, *args], capture_output=True, text=True)
    sys.stdout.write(done.stdout)
    if done.returncode != 0:
        sys.exit(f"plot.py: {program} {' '.join(args)} failed ({done.returncode}): {done.stderr}")


def base_outline(ax, x=0.0, y=0.0, yaw=0.0, **style):
    """The base's outline, labelled in the legend (style may override the label)."""
    h = BASE_SIDE / 2
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(h, h), (-h, h), (-h, -h), (h, -h), (h, h)]
    style.setdefault("label", f"base ({BASE_SIDE} m square)")
    ax.plot([x + c * a - s * b for a, b in corners], [y + s * a + c * b for a, b in corners], **style)


def arm(ax, rows, **style):
    points = [(float(r["x"]), float(r["y"])) for r in rows if r["kind"] == "arm"]
    ax.plot([p[0] for p in points], [p[1] for p in points], "o-", **style)
    return points


def label(ax, title, legend=None):
    ax.set_title(title)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    if legend:
        ax.legend(loc=legend, fontsize=8)


def save(fig, out):
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def workspace_figure(plt, np, tmp, program, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), constrained_layout=True)
    for ax, links in zip(axes, (2, 3)):
        path = os.path.join(tmp, f"workspace{links}.csv")
        run(program, "workspace", "--links", str(links), "-o", path)
        rows = read(path)
        xs = [float(r["x"]) for r in rows]
        ys = [float(r["y"]) for r in rows]
        cell = min(b - a for a, b in zip(sorted(set(xs)), sorted(set(xs))[1:]))
        x0, y0 = min(xs), min(ys)
        nx, ny = round((max(xs) - x0) / cell) + 1, round((max(ys) - y0) / cell) + 1
        km = np.full((ny, nx), np.nan)
        edge = np.zeros((ny, nx))
        for r, x, y in zip(rows, xs, ys):
            i, j = round((x - x0) / cell), round((y - y0) / cell)
            km[j, i] = float(r["km"])
            edge[j, i] = float(r["boundary"])
        extent = (x0 - cell / 2, x0 + (nx - 0.5) * cell, y0 - cell / 2, y0 + (ny - 0.5) * cell)
        cells = ax.imshow(km, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
        ax.imshow(np.where(edge > 0, 1.0, np.nan), origin="lower", extent=extent, cmap="gray_r", vmin=0, vmax=1,
                  interpolation="nearest")
        base_outline(ax, color="0.3", lw=1.5)
        ax.plot([], [], "s", color="0.1", ms=6, label="workspace boundary")
        fig.colorbar(cells, ax=ax, label="km = sqrt(det(J J^T)) [m^2]", shrink=0.8)
        label(ax, f"{links} links: reachable workspace, base held", "lower left")
    save(fig, out)


def straight_paths_figure(plt, tmp, program, out):
    paths_csv, ends_csv, start_csv = (os.path.join(tmp, n) for n in ("paths.csv", "ends.csv", "start.csv"))
    run(program, "straight-paths", "-o", paths_csv, "--ends", ends_csv)
    run(program, "manipulability", "--links", "4", "--joints", *map(str, PATH_START), "-o", start_csv)
    paths, ends = read(paths_csv), read(ends_csv)
    fig, ax = plt.subplots(figsize=(7, 6.5), constrained_layout=True)
    by_direction = {}
    for r in paths:
        by_direction.setdefault(r["direction"], []).append((float(r["x"]), float(r["y"])))
    for k, points in enumerate(by_direction.values()):
        ax.plot([p[0] for p in points], [p[1] for p in points], color="0.75", lw=0.6,
                label=f"end-effector paths, one per direction ({len(by_direction)})" if k == 0 else None)
    outline = [(float(r["x"]), float(r["y"])) for r in ends]
    outline.append(outline[0])
    ax.plot([p[0] for p in outline], [p[1] for p in outline], color="C0", lw=1.5, label="straight-path boundary")
    for stop, marker, color in (("joint_limit", "s", "C3"), ("singularity", "o", "C1"), ("off_path", "x", "C4")):
        chosen = [r for r in ends if r["stop"] == stop]
        if chosen:
            ax.scatter([float(r["x"]) for r in chosen], [float(r["y"]) for r in chosen], marker=marker, s=14,
                       color=color, zorder=3, label=f"stopped: {stop.replace('_', ' ')} ({len(chosen)})")
    arm(ax, read(start_csv), color="k", lw=2, ms=4, label="arm at the start")
    base_outline(ax, color="k", lw=1.5)
    label(ax, "Straight-path workspace, NPS arm, base floating (zero momentum)", "lower left")
    save(fig, out)


def ellipse_figure(plt, tmp, program, out):
    path = os.path.join(tmp, "ellipse.csv")
    run(program, "manipulability", "--links", "3", "--joints", *map(str, ELLIPSE_JOINTS), "-o", path)
    rows = read(path)
    fig, ax = plt.subplots(figsize=(6.5, 6.3), constrained_layout=True)
    q = ", ".join(f"{math.degrees(a):.0f}" for a in ELLIPSE_JOINTS)
    points = arm(ax, rows, color="k", lw=2, ms=4, label=f"arm, 3 links, q = ({q}) deg")
    ex, ey = points[-1]
    scale = 0.25  # m of the drawing per unit of the ellipse
    for kind, style, what in (("kinematic", "C0-", f"end-effector velocity for |qdot| = 1 rad/s, {scale} m per m/s"),
                              ("static", "C3--", f"end-effector force for |tau| = 1 N m, {scale} m per N")):
        e = [r for r in rows if r["kind"] == kind]
        ax.plot([ex + scale * float(r["x"]) for r in e], [ey + scale * float(r["y"]) for r in e], style,
                label=f"{kind}: {what}")
    base_outline(ax, color="0.3", lw=1.5, label=f"base, held ({BASE_SIDE} m square)")
    label(ax, "Fixed-base manipulability ellipses of the end-effector", "upper left")
    save(fig, out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--program", default="build/release/examples/spart-analysis", help="the spart-analysis executable")
    ap.add_argument("-o", "--output", default=".", help="directory for the pictures")
    args = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        sys.exit("plot.py: needs matplotlib (Debian: apt-get install python3-matplotlib)")
    if not os.access(args.program, os.X_OK):
        sys.exit(f"plot.py: {args.program} is not an executable (build the release preset first)")
    os.makedirs(args.output, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        workspace_figure(plt, np, tmp, args.program, os.path.join(args.output, "analysis_workspace.png"))
        straight_paths_figure(plt, tmp, args.program, os.path.join(args.output, "analysis_straight_paths.png"))
        ellipse_figure(plt, tmp, args.program, os.path.join(args.output, "analysis_ellipse.png"))


if __name__ == "__main__":
    main()
