#!/usr/bin/env python3
"""The main job from Python: the SPART paper's desired-reaction maneuver (Sec. 4.1, Fig. 4) on
the NPS Floating Spacecraft Simulator arm, as examples/nps_fss runs it in C++ (docs/nps_fss.md).

The end-effector follows a straight path at 0 deg while the arm's redundant degree of freedom
keeps the base pointing at it; the base position is free. The plant runs at 1 kHz (RK4 on the
O(n) forward dynamics), the controller at 100 Hz: the desired-reaction maneuver gives joint
rates, computed torque tracks them. The same loop, the same numbers as the C++ program.

    build/python-venv/bin/python examples/python/nps_maneuver.py [-o log.csv] [--plot fig.png]

The log has the columns of spart-nps-fss's, so examples/nps_fss/plot.py draws it (--plot calls
it; it needs matplotlib: build/python-venv/bin/pip install matplotlib).
"""

import argparse
import csv
import math
import pathlib
import subprocess
import sys
import time

import numpy as np

import spart

DURATION, PATH_TIME = 10.0, 8.0  # s
PLANT_RATE, CONTROL_RATE = 1000.0, 100.0  # Hz
PATH_END = np.array([1.12, -1.30])  # m, inertial x, y
INITIAL_JOINTS = np.array([0.161, -0.694, -0.007, 1.578])  # rad
PATH_GAIN = ORIENTATION_GAIN = POINTING_GAIN = 5.0  # 1/s
JOINT_STIFFNESS, JOINT_DAMPING = 400.0, 40.0  # 1/s^2, 1/s (20 rad/s, critically damped)
MAX_GAIN = 5e3  # bound of k in the adjugate form (Eq. 48)


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def yaw(R):
    return math.atan2(R[1, 0], R[0, 0])


def rotation_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Path:
    """The straight path with minimum-jerk timing: zero velocity and acceleration at both ends."""

    def __init__(self, start, end, duration):
        self.start, self.end, self.duration = start, end, duration

    def at(self, t):
        s = min(max(t / self.duration, 0.0), 1.0)
        f = s**3 * (10 - 15 * s + 6 * s * s)
        df = 30 * s * s * (1 - s) ** 2 / self.duration
        return self.start + f * (self.end - self.start), df * (self.end - self.start)


class Controller:
    """Base yaw rate and end-effector twist through the desired-reaction maneuver (Eq. 46-49),
    then joint torques from computed torque on the integrated joint reference."""

    def __init__(self, model, path, tip):
        self.model, self.path, self.tip = model, path, tip
        self.data = spart.Data(model)  # the controller's own (a flight computer does not share the plant's)
        self.maneuver = spart.ReactionManeuver(model, body=4, point=tip, base_rows=[0, 0, 1, 0, 0, 0],
                                               task_rows=[0, 0, 1, 1, 1, 0], max_gain=MAX_GAIN)
        self.joints = spart.ComputedTorque(model, stiffness=JOINT_STIFFNESS, damping=JOINT_DAMPING)
        self.q_des = None
        self.rates_previous = None

    def update(self, x, t, dt):
        """Torques to hold over the next control period from the measured flat state x."""
        m, d = self.model, self.data
        R0, r0, qm, u0, um = spart.state_parts(m, x)
        spart.update_kinematics(m, d, R0, r0, qm, u0, um)
        p = spart.point_on_body(m, d, 4, self.tip)
        p_ref, v_ref = self.path.at(t)
        task = np.zeros(6)
        task[2] = ORIENTATION_GAIN * wrap(0.0 - yaw(d.R[4] @ m.end_effector[0]))
        task[3:5] = v_ref + PATH_GAIN * (p_ref - p[:2])
        # pointing: phi = direction base CoM -> end-effector, its rate from the commanded
        # end-effector velocity and the measured base velocity, plus feedback on the heading
        dist = p[:2] - r0[:2]
        dist_rate = task[3:5] - u0[3:5]
        phi = math.atan2(dist[1], dist[0])
        phi_rate = (dist[0] * dist_rate[1] - dist[1] * dist_rate[0]) / (dist @ dist)
        base = np.zeros(6)
        base[2] = phi_rate + POINTING_GAIN * wrap(phi - yaw(d.R[0]))
        # the momentum the maneuver must respect: [angular about r0 (base frame); linear]
        momentum = np.r_[d.R[0].T @ spart.angular_momentum(m, d, d.r[0]), spart.linear_momentum(m, d)]
        rates = self.maneuver(m, d, base, task, momentum)
        if self.q_des is None:
            self.q_des, self.rates_previous = qm.copy(), rates
        accelerations = (rates - self.rates_previous) / dt  # backward difference
        self.rates_previous = rates
        torques, _ = self.joints(m, d, qm, self.q_des, rates, accelerations)
        self.q_des = self.q_des + dt * rates
        return torques


COLUMNS = ("time,base_x,base_y,base_z,base_qx,base_qy,base_qz,base_qw,base_wx,base_wy,base_wz,base_vx,base_vy,"
           "base_vz,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4,ee_x,ee_y,ee_yaw,ref_x,ref_y,path_error,"
           "orientation_error,pointing_error,j1_x,j1_y,j2_x,j2_y,j3_x,j3_y,j4_x,j4_y,"
           "momentum_x,momentum_y,momentum_z,angular_momentum_x,angular_momentum_y,angular_momentum_z,det_G").split(",")


def observe(model, data, path, tip, x, t):
    """What the log and the summary read from a state (its kinematics put into data)."""
    R0, r0, qm, u0, um = spart.state_parts(model, x)
    spart.update_kinematics(model, data, R0, r0, qm, u0, um)
    p = spart.point_on_body(model, data, 4, tip).copy()
    ref, _ = path.at(t)
    ee_yaw = yaw(data.R[4] @ model.end_effector[0])
    dist = p[:2] - r0[:2]
    return dict(time=t, x=x, ee=p[:2], ee_yaw=ee_yaw, ref=ref, path_error=float(np.linalg.norm(p[:2] - ref)),
                orientation_error=wrap(ee_yaw), pointing_error=wrap(math.atan2(dist[1], dist[0]) - yaw(data.R[0])),
                joints=data.r_joint[1:5, :2].copy(), linear=spart.linear_momentum(model, data).copy(),
                angular=spart.angular_momentum(model, data, np.zeros(3)).copy())


def row(s, torques, det):
    x = s["x"]
    q = x[:4]  # w, x, y, z -> the log's x, y, z, w
    values = [s["time"], *x[4:7], q[1], q[2], q[3], q[0], *x[11:17], *x[7:11], *x[17:21], *torques, *s["ee"],
              s["ee_yaw"], *s["ref"], s["path_error"], s["orientation_error"], s["pointing_error"],
              *s["joints"].ravel(), *s["linear"], *s["angular"], det]
    return [f"{s['time']:.6f}"] + [f"{v:.10g}" for v in values[1:]]


def run(log_path=None):
    model = spart.nps_arm()
    tip = model.end_effector[1]
    plant = spart.Plant(model)
    data = spart.Data(model)
    # the base yaw that puts the end-effector at 0 deg, and the path from where it starts
    spart.forward_kinematics(model, data, np.eye(3), np.zeros(3), INITIAL_JOINTS)
    yaw0 = -yaw(data.R[4] @ model.end_effector[0])
    x = spart.state_vector(model, rotation_z(yaw0), np.zeros(3), INITIAL_JOINTS)
    spart.forward_kinematics(model, data, rotation_z(yaw0), np.zeros(3), INITIAL_JOINTS)
    path = Path(spart.point_on_body(model, data, 4, tip)[:2].copy(), PATH_END, PATH_TIME)
    controller = Controller(model, path, tip)

    h, dt = 1.0 / PLANT_RATE, 1.0 / CONTROL_RATE
    steps, per_control = round(DURATION * PLANT_RATE), round(PLANT_RATE / CONTROL_RATE)
    convergence = 5.0 / POINTING_GAIN
    first = observe(model, data, path, tip, x, 0.0)
    summary = dict(path_error_max=0.0, squared=0.0, orientation_error_max=0.0, pointing_error_after=0.0,
                   linear_momentum_drift=0.0, angular_momentum_drift=0.0, peak_torque=0.0, min_determinant=math.inf)
    rows = []
    torques = np.zeros(4)
    start = time.perf_counter()
    for k in range(steps):
        t = k * h
        if k % per_control == 0:
            torques = controller.update(x, t, dt)
            det = controller.maneuver.determinant_magnitude
            summary["min_determinant"] = min(summary["min_determinant"], det)
            summary["peak_torque"] = max(summary["peak_torque"], float(np.abs(torques).max()))
            rows.append(row(observe(model, data, path, tip, x, t), torques, det))
        x = plant.step(x, h, torques)
        s = observe(model, data, path, tip, x, (k + 1) * h)
        summary["path_error_max"] = max(summary["path_error_max"], s["path_error"])
        summary["squared"] += s["path_error"] ** 2
        summary["orientation_error_max"] = max(summary["orientation_error_max"], abs(s["orientation_error"]))
        if s["time"] >= convergence:
            summary["pointing_error_after"] = max(summary["pointing_error_after"], abs(s["pointing_error"]))
        summary["linear_momentum_drift"] = max(summary["linear_momentum_drift"],
                                               float(np.linalg.norm(s["linear"] - first["linear"])))
        summary["angular_momentum_drift"] = max(summary["angular_momentum_drift"],
                                                float(np.linalg.norm(s["angular"] - first["angular"])))
    rows.append(row(s, torques, controller.maneuver.determinant_magnitude))
    summary["seconds"] = time.perf_counter() - start
    summary["path_error_rms"] = math.sqrt(summary.pop("squared") / steps)
    summary["path"] = (path.start, path.end)
    summary["base_travel"] = float(np.linalg.norm(x[4:7]))
    summary["base_rotation"] = wrap(yaw(spart.state_parts(model, x)[0]) - yaw0)
    if log_path:
        with open(log_path, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(COLUMNS)
            writer.writerows(rows)
    return summary


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", default="nps_maneuver.csv", help="the log (CSV, spart-nps-fss's columns)")
    parser.add_argument("--plot", metavar="PNG", help="draw the log with examples/nps_fss/plot.py (needs matplotlib)")
    args = parser.parse_args(argv)
    s = run(args.output)
    deg = 180 / math.pi
    (x0, y0), (x1, y1) = s["path"]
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
