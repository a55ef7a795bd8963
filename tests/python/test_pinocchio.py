"""spart against Pinocchio's Python package on the shipped URDF models, each library loading the
file with its own parser: H, inverse and forward dynamics and the inverse-dynamics derivatives,
through the change of coordinates of docs/dynamics.md ("Pinocchio's free-flyer tangent")."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import spart
from conftest import load, model_path, random_state

pin = pytest.importorskip("pinocchio")

# (Pinocchio refuses the SPART spacecraft files: their revolute joints have no <limit>.)
MODELS = ["kuka_iiwa", "kuka_lwr", "2_iiwa_base"]


def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def pinocchio_at_base_com(name):
    """Pinocchio's model of the file with a free-flyer whose frame is the root link's <inertial>
    origin: spart's base frame (docs/urdf.md), so that its configuration is spart's (R0, r0)."""
    path = model_path(name)
    model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    model.gravity = pin.Motion.Zero()  # in orbit: no gravity field in the dynamics
    root = ET.parse(path).getroot()
    base_name = load(name).body_names[0]
    origin = root.find(f"./link[@name='{base_name}']/inertial/origin")
    xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()]) if origin is not None else np.zeros(3)
    rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()] if origin is not None else [0, 0, 0]
    com = pin.SE3(rpy_matrix(*rpy), xyz)  # the base CoM frame in the root link frame
    to_com = com.inverse()
    model.inertias[1] = model.inertias[1].se3Action(to_com)
    for j in range(2, model.njoints):
        if model.parents[j] == 1:
            model.jointPlacements[j] = to_com * model.jointPlacements[j]
    return model


def coordinate_map(model, pmodel):
    """Index in Pinocchio's v of each spart coordinate (joints matched by name)."""
    return np.array([pmodel.idx_vs[pmodel.getJointId(name)] for name in model.coordinate_names])


class Setup:
    def __init__(self, name, rng):
        self.model = load(name)
        self.data = spart.Data(self.model)
        self.pmodel = pinocchio_at_base_com(name)
        self.pdata = self.pmodel.createData()
        n = self.model.num_coordinates
        assert self.pmodel.nv == 6 + n, "every joint is revolute or prismatic (one coordinate)"
        self.cols = np.r_[np.arange(6), coordinate_map(self.model, self.pmodel)]
        self.R0, self.r0, self.qm, self.u0, self.um = random_state(self.model, rng)
        spart.update_kinematics(self.model, self.data, self.R0, self.r0, self.qm, self.u0, self.um)
        # T: v_pin = T u, u = [w0 (base frame); r0dot (inertial); um]; v_pin = [R0^T r0dot; w0; um]
        T = np.zeros((6 + n, 6 + n))
        T[0:3, 3:6] = self.R0.T
        T[3:6, 0:3] = np.eye(3)
        T[6:, 6:] = np.eye(n)
        P = np.zeros((6 + n, 6 + n))  # spart's coordinate order -> Pinocchio's
        P[self.cols, np.arange(6 + n)] = 1
        self.T = P @ T
        q = np.zeros(self.pmodel.nq)
        q[0:3] = self.r0
        q[3:7] = pin.Quaternion(self.R0).coeffs()
        q[7 + self.cols[6:] - 6] = self.qm
        self.q = q
        self.v = self.T @ np.r_[self.u0, self.um]
        self.wb, self.vb = self.u0[:3], self.R0.T @ self.u0[3:]

    def a_pin(self, udot):
        bias = np.zeros(6 + self.model.num_coordinates)
        bias[0:3] = np.cross(self.wb, self.vb)
        return self.T @ udot - bias


@pytest.fixture(params=MODELS)
def setup(request, rng):
    return Setup(request.param, rng)


def test_generalized_inertia(setup):
    s = setup
    H = spart.generalized_inertia(s.model, s.data)
    M = pin.crba(s.pmodel, s.pdata, s.q)
    M = np.triu(M) + np.triu(M, 1).T
    expected = s.T.T @ M @ s.T
    assert np.abs(H - expected).max() <= 1e-12 * np.abs(expected).max()


def test_inverse_and_forward_dynamics(setup, rng):
    s = setup
    n = s.model.num_coordinates
    udot = rng.normal(size=6 + n)
    tau = np.r_[spart.inverse_dynamics(s.model, s.data, udot[:6], udot[6:])]
    tau_pin = pin.rnea(s.pmodel, s.pdata, s.q, s.v, s.a_pin(udot))
    expected = s.T.T @ tau_pin
    assert np.abs(tau - expected).max() <= 1e-11 * np.abs(expected).max()
    # forward dynamics: a_pin = ABA(q, v, T^-T tau), udot = T^-1 (a_pin + bias)
    u0dot, umdot = spart.forward_dynamics(s.model, s.data, tau[:6], tau[6:])
    a = pin.aba(s.pmodel, s.pdata, s.q, s.v, np.linalg.solve(s.T.T, tau))
    bias = np.zeros(6 + n)
    bias[0:3] = np.cross(s.wb, s.vb)
    expected_udot = np.linalg.solve(s.T, a + bias)
    # cond(H) up to ~1e5 on these states
    assert np.abs(np.r_[u0dot, umdot] - expected_udot).max() <= 1e-9 * np.abs(expected_udot).max()
    assert np.abs(expected_udot - udot).max() <= 1e-8 * np.abs(udot).max()


def pinocchio_id_derivatives(s, udot):
    """spart's dtau/ddelta and dtau/du from Pinocchio's RNEA derivatives (docs/dynamics.md)."""
    n = s.model.num_coordinates
    pin.computeRNEADerivatives(s.pmodel, s.pdata, s.q, s.v, s.a_pin(udot))
    dq, dv = s.pdata.dtau_dq.copy(), s.pdata.dtau_dv.copy()
    M = s.pdata.M.copy()
    M = np.triu(M) + np.triu(M, 1).T
    tau_pin = pin.rnea(s.pmodel, s.pdata, s.q, s.v, s.a_pin(udot))
    # the blocks of the change of coordinates, in Pinocchio's v order (base 0:3 v_b, 3:6 w_b)
    V_q = np.zeros((6 + n, 6 + n))
    A_q = np.zeros((6 + n, 6 + n))
    A_u = np.zeros((6 + n, 6 + n))
    r0ddot = udot[3:6]
    V_q[0:3, 0:3] = skew(s.vb)
    A_q[0:3, 0:3] = skew(s.R0.T @ r0ddot) - skew(s.wb) @ skew(s.vb)
    A_u[0:3, 0:3] = skew(s.vb)
    A_u[0:3, 3:6] = -skew(s.wb) @ s.R0.T
    G = np.zeros((6 + n, 6 + n))
    f_b = tau_pin[0:3]
    G[3:6, 0:3] = -s.R0 @ skew(f_b)
    # delta_pin = T delta: Pinocchio's dq columns are in its tangent [v_b; w_b; joints]
    d_delta = s.T.T @ (dq @ s.T + dv @ V_q + M @ A_q) + G
    d_u = s.T.T @ (dv @ s.T + M @ A_u)
    return d_delta, d_u, s.T.T @ M @ s.T


def test_inverse_dynamics_derivatives(setup, rng):
    s = setup
    n = s.model.num_coordinates
    udot = rng.normal(size=6 + n)
    dq, du, dudot = spart.inverse_dynamics_derivatives(s.model, s.data, udot[:6], udot[6:])
    e_dq, e_du, e_dudot = pinocchio_id_derivatives(s, udot)
    for got, want, what in ((dq, e_dq, "dq"), (du, e_du, "du"), (dudot, e_dudot, "dudot")):
        assert np.abs(got - want).max() <= 1e-10 * max(1, np.abs(want).max()), what


def test_forward_dynamics_derivatives(setup, rng):
    """From Pinocchio's numbers alone: at udot = FD(tau), dudot/dx = -H^-1 dtau/dx, dudot/dtau = H^-1."""
    s = setup
    n = s.model.num_coordinates
    tau = rng.normal(size=6 + n)
    u0dot, umdot = [a.copy() for a in spart.forward_dynamics(s.model, s.data, tau[:6], tau[6:])]
    dq, du, dtau = spart.forward_dynamics_derivatives(s.model, s.data, tau[:6], tau[6:])
    e_dq, e_du, H = pinocchio_id_derivatives(s, np.r_[u0dot, umdot])
    Hinv = np.linalg.inv(H)
    for got, want, what in ((dq, -Hinv @ e_dq, "dq"), (du, -Hinv @ e_du, "du"), (dtau, Hinv, "dtau")):
        assert np.abs(got - want).max() <= 1e-8 * max(1, np.abs(want).max()), what
