#!/usr/bin/env python3
"""The main job from Python: the SPART paper's desired-reaction maneuver (Sec. 4.1, Fig. 4) on
the NPS Floating Spacecraft Simulator arm, as examples/nps_fss runs it in C++ (docs/nps_fss.md).

The end-effector follows a straight path at 0 deg while the arm's redundant degree of freedom
keeps the base pointing at it; the base position is free. The plant runs at 1 kHz (RK4 on the
O(n) forward dynamics), the controller at 100 Hz: the desired-reaction maneuver gives joint
rates, computed torque tracks them. The same loop, the same numbers as the C++ program. The loop
itself is spart.nps (python/spart/nps.py), which Monte Carlo campaigns run with dispersions.

    build/python-venv/bin/python examples/python/nps_maneuver.py [-o log.csv] [--plot fig.png]

The log has the columns of spart-nps-fss's, so examples/nps_fss/plot.py draws it (--plot calls
it; it needs matplotlib: build/python-venv/bin/pip install matplotlib).
"""

import argparse
import math
import pathlib
import subprocess
import sys

from spart import nps

PATH_TIME, POINTING_GAIN = nps.Options.path_time, nps.Options.pointing_gain


def run(log_path=None):
    """The maneuver with the default options (spart.nps, where the loop lives): its summary."""
    return nps.run(nps.Options(), log_path)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", default="nps_maneuver.csv", help="the log (CSV, spart-nps-fss's columns)")
    parser.add_argument("--plot", metavar="PNG", help="draw the log with examples/nps_fss/plot.py (needs matplotlib)")
    args = parser.parse_args(argv)
    s = run(args.output)
    deg = 180 / math.pi
    (x0, y0), (x1, y1) = s["path_start"], s["path_end"]
    print("NPS floating spacecraft simulator arm: desired-reaction maneuver, from Python")
    print(f"  path            ({x0:.3f}, {y0:.3f}) -> ({x1:.3f}, {y1:.3f}) m in {PATH_TIME:.1f} s")
    print(f"  path error      max {s['path_error_max'] * 1e3:.3f} mm, RMS {s['path_error_rms'] * 1e3:.4f} mm")
    print(f"  orientation     max error {s['orientation_error_max'] * deg:.4f} deg")
    print(f"  base pointing   max {s['pointing_error_after'] * deg:.5f} deg after {5 / POINTING_GAIN:.1f} s")
    print(f"  momentum drift  linear {s['linear_momentum_drift']:.2e} kg m/s, angular {s['angular_momentum_drift']:.2e} kg m^2/s")
    print(f"  base            drifted {s['base_travel']:.3f} m, turned {s['base_rotation'] * deg:.1f} deg")
    print(f"  maneuver        min |det G| {s['min_determinant']:.2e}, peak joint torque {s['peak_torque']:.2f} N m")
    print(f"  wall time       {s['seconds']:.2f} s for 10 s simulated")
    print(f"  log             {args.output}")
    if args.plot:
        plot = pathlib.Path(__file__).resolve().parents[1] / "nps_fss" / "plot.py"
        return subprocess.call([sys.executable, str(plot), args.output, "-o", args.plot])
    return 0


if __name__ == "__main__":
    sys.exit(main())
