"""The main job: the SPART paper's desired-reaction maneuver (Sec. 4.1, Fig. 4) on the NPS
Floating Spacecraft Simulator arm, the plant loop of examples/nps_fss (docs/nps_fss.md) written
with the package, with what a Monte Carlo campaign disperses as options.

The end-effector follows a straight path at 0 deg while the arm's redundant degree of freedom
keeps the base pointing at it; the base position is free. The plant runs at 1 kHz (RK4 on the
O(n) forward dynamics), the controller at 100 Hz: the desired-reaction maneuver gives joint
rates, computed torque tracks them. With the default Options, the same loop and the same numbers
as the C++ program (tests/python/test_examples.py).

    from spart import nps
    summary = nps.run()                      # dict of the summary's figures
    summary = nps.run(nps.Options(path_gain=3.0, joint_position_noise=1e-4), rng=np.random.default_rng(1))
"""

from __future__ import annotations

import csv
import dataclasses
import math
import time

import numpy as np

from . import _spart as spart

__all__ = ["Options", "run", "COLUMNS"]


@dataclasses.dataclass
class Options:
    """The run, the controller's gains, and what a campaign disperses. Angles in rad, SI units."""

    duration: float = 10.0  #: s, the whole run
    path_time: float = 8.0  #: s, travel along the path (minimum-jerk timing), then held
    plant_rate: float = 1000.0  #: Hz, RK4 steps of the plant
    control_rate: float = 100.0  #: Hz, controller updates (torques held in between)
    path_end: tuple = (1.12, -1.30)  #: m, inertial x, y of the path's end
    initial_joints: tuple = (0.161, -0.694, -0.007, 1.578)  #: rad
    path_gain: float = 5.0  #: 1/s, end-effector position feedback
    orientation_gain: float = 5.0  #: 1/s, end-effector orientation feedback
    pointing_gain: float = 5.0  #: 1/s, base pointing feedback
    joint_stiffness: float = 400.0  #: 1/s^2, computed torque (20 rad/s, critically damped)
    joint_damping: float = 40.0  #: 1/s
    max_gain: float = 5e3  #: the bound of k in the adjugate form (Eq. 48)
    # the plant: the true system (None: the NPS arm itself); the controller always uses the
    # nominal arm, as a flight computer uses its model of the system
    model: object = None  #: spart.Model of the true system (same tree as the NPS arm)
    end_effector: object = None  #: (R, p) of the end-effector on the true body 4 (None: the nominal)
    # initial errors
    initial_attitude_error: tuple = (0.0, 0.0, 0.0)  #: rad, a rotation vector applied to the base
    initial_base_rate: tuple = (0.0, 0.0, 0.0)  #: rad/s, base angular velocity (base frame)
    initial_joint_rates: tuple = (0.0, 0.0, 0.0, 0.0)  #: rad/s
    # sensors: white noise (standard deviations) on what the controller measures
    joint_position_noise: float = 0.0  #: rad
    joint_rate_noise: float = 0.0  #: rad/s
    base_attitude_noise: float = 0.0  #: rad (a small rotation about each axis)
    base_rate_noise: float = 0.0  #: rad/s
    base_position_noise: float = 0.0  #: m
    # actuators: applied torques = torque_map @ commanded (misalignment, scale factors)
    torque_map: object = None  #: 4 x 4 (None: identity)


def _wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def _yaw(R):
    return math.atan2(R[1, 0], R[0, 0])


def _rotation_z(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rotation(phi):
    """exp([phi x]) (Rodrigues)."""
    phi = np.asarray(phi, dtype=float)
    t = float(np.linalg.norm(phi))
    if t == 0.0:
        return np.eye(3)
    k = phi / t
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * K @ K


class _Path:
    """The straight path with minimum-jerk timing: zero velocity and acceleration at both ends."""

    def __init__(self, start, end, duration):
        self.start, self.end, self.duration = start, end, duration

    def at(self, t):
        s = min(max(t / self.duration, 0.0), 1.0)
        f = s**3 * (10 - 15 * s + 6 * s * s)
        df = 30 * s * s * (1 - s) ** 2 / self.duration
        return self.start + f * (self.end - self.start), df * (self.end - self.start)


class _Controller:
    """Base yaw rate and end-effector twist through the desired-reaction maneuver (Eq. 46-49),
    then joint torques from computed torque on the integrated joint reference."""

    def __init__(self, model, tip, ee_R, path, o):
        self.model, self.tip, self.ee_R, self.path, self.o = model, tip, ee_R, path, o
        self.data = spart.Data(model)  # the controller's own (a flight computer does not share the plant's)
        self.maneuver = spart.ReactionManeuver(model, body=4, point=tip, base_rows=[0, 0, 1, 0, 0, 0],
                                               task_rows=[0, 0, 1, 1, 1, 0], max_gain=o.max_gain)
        self.joints = spart.ComputedTorque(model, stiffness=o.joint_stiffness, damping=o.joint_damping)
        self.q_des = None
        self.rates_previous = None

    def update(self, R0, r0, qm, u0, um, t, dt):
        """Torques to hold over the next control period from the measured state."""
        m, d, o = self.model, self.data, self.o
        spart.update_kinematics(m, d, R0, r0, qm, u0, um)
        p = spart.point_on_body(m, d, 4, self.tip)
        p_ref, v_ref = self.path.at(t)
        task = np.zeros(6)
        task[2] = o.orientation_gain * _wrap(0.0 - _yaw(d.R[4] @ self.ee_R))
        task[3:5] = v_ref + o.path_gain * (p_ref - p[:2])
        # pointing: phi = direction base CoM -> end-effector, its rate from the commanded
        # end-effector velocity and the measured base velocity, plus feedback on the heading
        dist = p[:2] - r0[:2]
        dist_rate = task[3:5] - u0[3:5]
        phi = math.atan2(dist[1], dist[0])
        phi_rate = (dist[0] * dist_rate[1] - dist[1] * dist_rate[0]) / (dist @ dist)
        base = np.zeros(6)
        base[2] = phi_rate + o.pointing_gain * _wrap(phi - _yaw(d.R[0]))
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


#: The log's columns: those of spart-nps-fss (examples/nps_fss/plot.py draws either).
COLUMNS = ("time,base_x,base_y,base_z,base_qx,base_qy,base_qz,base_qw,base_wx,base_wy,base_wz,base_vx,base_vy,"
           "base_vz,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4,ee_x,ee_y,ee_yaw,ref_x,ref_y,path_error,"
           "orientation_error,pointing_error,j1_x,j1_y,j2_x,j2_y,j3_x,j3_y,j4_x,j4_y,"
           "momentum_x,momentum_y,momentum_z,angular_momentum_x,angular_momentum_y,angular_momentum_z,det_G").split(",")


def _observe(model, data, path, tip, ee_R, x, t):
    """What the log and the summary read from a true state (its kinematics put into data)."""
    R0, r0, qm, u0, um = spart.state_parts(model, x)
    spart.update_kinematics(model, data, R0, r0, qm, u0, um)
    p = spart.point_on_body(model, data, 4, tip).copy()
    ref, _ = path.at(t)
    ee_yaw = _yaw(data.R[4] @ ee_R)
    dist = p[:2] - r0[:2]
    return dict(time=t, x=x, ee=p[:2], ee_yaw=ee_yaw, ref=ref, path_error=float(np.linalg.norm(p[:2] - ref)),
                orientation_error=_wrap(ee_yaw), pointing_error=_wrap(math.atan2(dist[1], dist[0]) - _yaw(data.R[0])),
                joints=data.r_joint[1:5, :2].copy(), linear=spart.linear_momentum(model, data).copy(),
                angular=spart.angular_momentum(model, data, np.zeros(3)).copy())


def _row(s, torques, det):
    x = s["x"]
    q = x[:4]  # w, x, y, z -> the log's x, y, z, w
    values = [s["time"], *x[4:7], q[1], q[2], q[3], q[0], *x[11:17], *x[7:11], *x[17:21], *torques, *s["ee"],
              s["ee_yaw"], *s["ref"], s["path_error"], s["orientation_error"], s["pointing_error"],
              *s["joints"].ravel(), *s["linear"], *s["angular"], det]
    return [f"{s['time']:.6f}"] + [f"{v:.10g}" for v in values[1:]]


def run(options=None, log_path=None, rng=None):
    """Run the maneuver; returns the summary (a dict of floats: path_error_max, path_error_rms (m),
    orientation_error_max, pointing_error_after (rad, after 5 pointing time constants),
    linear_momentum_drift, angular_momentum_drift, peak_torque, min_determinant, base_travel,
    base_rotation, joint_limit_margin, seconds (wall time)). `rng` (a numpy Generator) draws the
    sensor noise; it may be None when the options have none. A failed dynamics or controller call
    raises spart.DynamicsError; the log (CSV, COLUMNS) is written when log_path is given."""
    o = options or Options()
    nominal = spart.nps_arm()
    true_model = o.model if o.model is not None else nominal
    ee_R, tip = nominal.end_effector
    true_ee_R, true_tip = o.end_effector if o.end_effector is not None else (ee_R, tip)
    noisy = any(v > 0 for v in (o.joint_position_noise, o.joint_rate_noise, o.base_attitude_noise, o.base_rate_noise,
                                o.base_position_noise))
    if noisy and rng is None:
        raise ValueError("nps.run: sensor noise needs an rng (numpy.random.Generator)")
    torque_map = np.eye(4) if o.torque_map is None else np.asarray(o.torque_map, dtype=float)
    if torque_map.shape != (4, 4):
        raise ValueError(f"nps.run: torque_map must be 4 x 4, got {torque_map.shape}")
    plant = spart.Plant(true_model)
    data = spart.Data(true_model)
    joints0 = np.asarray(o.initial_joints, dtype=float)
    # the base yaw that puts the end-effector at 0 deg, the path from where it starts
    spart.forward_kinematics(true_model, data, np.eye(3), np.zeros(3), joints0)
    yaw0 = -_yaw(data.R[4] @ true_ee_R)
    R0 = _rotation_z(yaw0) @ _rotation(o.initial_attitude_error)
    u0 = np.r_[np.asarray(o.initial_base_rate, dtype=float), np.zeros(3)]
    x = spart.state_vector(true_model, R0, np.zeros(3), joints0, u0, np.asarray(o.initial_joint_rates, dtype=float))
    spart.forward_kinematics(true_model, data, _rotation_z(yaw0), np.zeros(3), joints0)
    path = _Path(spart.point_on_body(true_model, data, 4, true_tip)[:2].copy(), np.asarray(o.path_end, dtype=float),
                 o.path_time)
    controller = _Controller(nominal, tip, ee_R, path, o)
    limits = nominal.limits

    h, dt = 1.0 / o.plant_rate, 1.0 / o.control_rate
    steps, per_control = round(o.duration * o.plant_rate), round(o.plant_rate / o.control_rate)
    convergence = 5.0 / o.pointing_gain if o.pointing_gain > 0 else o.duration
    first = _observe(true_model, data, path, true_tip, true_ee_R, x, 0.0)
    s_ = dict(path_error_max=0.0, squared=0.0, orientation_error_max=0.0, pointing_error_after=0.0,
              linear_momentum_drift=0.0, angular_momentum_drift=0.0, peak_torque=0.0, min_determinant=math.inf,
              joint_limit_margin=math.inf)
    rows = []
    torques = np.zeros(4)
    s = first
    start = time.perf_counter()
    for k in range(steps):
        t = k * h
        if k % per_control == 0:
            R0m, r0m, qmm, u0m, umm = spart.state_parts(true_model, x)
            if noisy:  # what the sensors give the controller
                R0m = R0m @ _rotation(rng.normal(0.0, o.base_attitude_noise, 3))
                r0m = r0m + rng.normal(0.0, o.base_position_noise, 3)
                u0m = u0m + np.r_[rng.normal(0.0, o.base_rate_noise, 3), np.zeros(3)]
                qmm = qmm + rng.normal(0.0, o.joint_position_noise, 4)
                umm = umm + rng.normal(0.0, o.joint_rate_noise, 4)
            commanded = controller.update(R0m, r0m, qmm, u0m, umm, t, dt)
            torques = torque_map @ commanded
            det = controller.maneuver.determinant_magnitude
            s_["min_determinant"] = min(s_["min_determinant"], det)
            s_["peak_torque"] = max(s_["peak_torque"], float(np.abs(torques).max()))
            if log_path:
                rows.append(_row(_observe(true_model, data, path, true_tip, true_ee_R, x, t), torques, det))
        x = plant.step(x, h, torques)
        s = _observe(true_model, data, path, true_tip, true_ee_R, x, (k + 1) * h)
        s_["path_error_max"] = max(s_["path_error_max"], s["path_error"])
        s_["squared"] += s["path_error"] ** 2
        s_["orientation_error_max"] = max(s_["orientation_error_max"], abs(s["orientation_error"]))
        if s["time"] >= convergence:
            s_["pointing_error_after"] = max(s_["pointing_error_after"], abs(s["pointing_error"]))
        s_["linear_momentum_drift"] = max(s_["linear_momentum_drift"], float(np.linalg.norm(s["linear"] - first["linear"])))
        s_["angular_momentum_drift"] = max(s_["angular_momentum_drift"],
                                           float(np.linalg.norm(s["angular"] - first["angular"])))
        qm = x[7:11]
        s_["joint_limit_margin"] = min(s_["joint_limit_margin"],
                                       float(np.min(np.minimum(qm - limits["lower"], limits["upper"] - qm))))
    if log_path:
        rows.append(_row(s, torques, controller.maneuver.determinant_magnitude))
        with open(log_path, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(COLUMNS)
            writer.writerows(rows)
    s_["seconds"] = time.perf_counter() - start
    s_["path_error_rms"] = math.sqrt(s_.pop("squared") / steps)
    s_["path_start"], s_["path_end"] = path.start, path.end
    s_["base_travel"] = float(np.linalg.norm(x[4:7]))
    s_["base_rotation"] = _wrap(_yaw(spart.state_parts(true_model, x)[0]) - yaw0)
    return s_
