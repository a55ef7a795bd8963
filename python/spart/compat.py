"""SPART's MATLAB functions by their names, argument order and outputs, on top of spart.

A SPART script ports line by line::

    from spart.compat import *
    robot, robot_keys = urdf2robot("arm.urdf")
    RJ, RL, rJ, rL, e, g = Kinematics(R0, r0, qm, robot)
    Bij, Bi0, P0, pm = DiffKinematics(R0, r0, rL, e, g, robot)
    t0, tL = Velocities(Bij, Bi0, P0, pm, u0, um, robot)
    I0, Im = I_I(R0, RL, robot)
    M0_tilde, Mm_tilde = MCB(I0, Im, Bij, Bi0, robot)
    H0, H0m, Hm = GIM(M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot)
    C0, C0m, Cm0, Cm = CIM(t0, tL, I0, Im, M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot)
    u0dot, umdot = FD(tau0, taum, wF0, wFm, t0, tL, P0, pm, I0, Im, Bij, Bi0, u0, um, robot)

Layouts are MATLAB's. Vectors come back as columns, shape (k, 1); stacked vectors as (3, n)
or (6, n) (column i is MATLAB's column i+1); the 3-D arrays RJ, RL, Im, Mm_tilde as (3, 3, n)
or (6, 6, n), so that RJ[:, :, i] is MATLAB's RJ(:,:,i+1). Bij is (n, n, 6, 6) and Bi0
(n, 6, 6): Bij[i, j] is MATLAB's Bij{i+1,j+1} (SPART's Bij(:,:,i+1,j+1)), Bi0[i] its Bi0{i+1}.
Vector inputs may be flat arrays, (k, 1) columns or lists. Link ids (Jacob's i) are SPART's:
1..n for the links, 0 for the base. Names (robot_keys, link and joint ids) are urdf2robot's.

Offered: urdf2robot, DH_Serial2robot, ConnectivityMap, SkewSym; Kinematics, DiffKinematics,
Velocities, Accelerations, I_I, Center_of_Mass, Jacob, Jacobdot, NOC, NOCdot; MCB, GIM, CIM,
GIM_NOC, CIM_NOC, ID, FD, Floating_ID; and, not SPART's, robot_from_json (a robot struct saved
as JSON) and robot_from_model (the struct of a spart.Model). SPART's attitude conversions
(Angles321_DCM, DCM_Angles321, Angles123_DCM, quat_DCM, DCM_quat, Euler_DCM) are spart's
(spart/attitude.hpp).

How the results are computed
----------------------------
SPART's functions take the intermediates of the previous calls; spart computes everything from
the state (R0, r0, qm, u0, um, and u0dot, umdot for the rates), by the C++ library (the
extension's ``_spart_quantities``, ``jacobian`` and ``jacobian_derivative``): no algorithm is
re-implemented here. The link between the two is a registry: every array a function here
returns is recorded (by its id, with a weak reference and a snapshot copy) with the state
that produced it, and a later function recovers the state from its array arguments. So

* an intermediate argument (rL, P0, t0, Mm_tilde, ...) must be the very array a function of
  this module returned for that role (rL from Kinematics, P0 from DiffKinematics, t0 from
  Velocities, ...) and unchanged since; otherwise a ValueError names the argument and why
  ("GIM: P0 was not returned by spart.compat.DiffKinematics (or was changed since); ...").
  A copy, a slice or a hand-made array is refused the same way. An array that is the wrong
  output (rJ passed as rL) is refused too.
* all the intermediates of one call must come from the same state (the same robot, R0, r0,
  qm, and where they depend on them u0, um and u0dot, umdot), and explicit state arguments
  (R0, r0 of DiffKinematics, u0, um of Accelerations and FD, ...) must equal those of the
  state the intermediates came from; otherwise a ValueError says which differ.
* plain inputs (qm, u0, um, u0dot, umdot, the wrenches wF0, wFm, the forces tau0, taum, a
  point rp) are read as given.

The registry only holds weak references: an array that is no longer used is forgotten. Arrays
are returned writable (MATLAB users overwrite variables), but one changed in place is no
longer accepted as an intermediate.

Robots
------
urdf2robot, DH_Serial2robot and robot_from_json return a robot object with SPART's fields
(name, n_q, n_links_joints, links, joints, base_link, con, origin) and ``robot.model``, the
spart.Model it wraps and that every computation uses; the fields are a read-out of the model,
and editing them does not change it (edit the URDF or JSON instead). Wherever a function takes
``robot``, a spart.Model is accepted as well.

Differences from SPART (spart is right where SPART is not): Velocities, Accelerations and FD
follow the true parent of every link, so a branch starting at a link other than the base is
handled (SPART takes link i-1 as the parent there). GIM_NOC and CIM_NOC return spart's O(n)
H and C, equal to SPART's N^T M N forms up to round-off. Jacobdot derives the point's velocity
from the link's twist and checks that the given point twist agrees with it.
"""

import json
import types
import weakref

import numpy as np

from . import _spart

__all__ = [
    "urdf2robot",
    "DH_Serial2robot",
    "robot_from_json",
    "robot_from_model",
    "ConnectivityMap",
    "SkewSym",
    "Angles321_DCM",
    "DCM_Angles321",
    "Angles123_DCM",
    "DCM_Angles123",
    "quat_DCM",
    "DCM_quat",
    "Euler_DCM",
    "Kinematics",
    "DiffKinematics",
    "Velocities",
    "Accelerations",
    "I_I",
    "MCB",
    "GIM",
    "CIM",
    "GIM_NOC",
    "CIM_NOC",
    "Jacob",
    "Jacobdot",
    "NOC",
    "NOCdot",
    "Center_of_Mass",
    "ID",
    "Floating_ID",
    "FD",
]

# ----------------------------------------------------------------------------------------------
# Robot structs
# ----------------------------------------------------------------------------------------------


class Struct(types.SimpleNamespace):
    """A MATLAB struct: fields as attributes (``robot.con.branch``), also readable as items."""

    def __getitem__(self, key):
        try:
            return getattr(self, key)
        except AttributeError:
            raise KeyError(key) from None

    def keys(self):
        return list(vars(self))


class Robot(Struct):
    """SPART's robot struct, a read-out of ``self.model`` (the spart.Model computed with)."""

    def __repr__(self):
        return f"Robot({self.name!r}: {self.n_links_joints} links, n_q = {self.n_q})"


_JOINT_TYPE = {"fixed": 0, "revolute": 1, "prismatic": 2}


def _homogeneous(R, p):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _branch(parents):
    """SPART's con.branch of a tree given by parent body indices (body 0 the base)."""
    n = len(parents) - 1
    branch = np.zeros((n, n), dtype=int)
    for i in range(1, n + 1):
        j = i
        while j > 0:
            branch[i - 1, j - 1] = 1
            j = parents[j]
    return branch


def robot_from_model(model, origin="spart", names=None):
    """The SPART robot struct of a spart.Model (and that model, as ``robot.model``).

    Fields as SPART's urdf2robot builds them (ids 1-based, parent_link 0 the base, q_id -1 for
    a fixed joint): name, n_q, n_links_joints, links (id, name, parent_joint, T, mass, inertia),
    joints (id, name, type 0/1/2, q_id, parent_link, child_link, axis (3, 1), T), base_link
    (name, T, mass, inertia), con (branch, child, child_base, see ConnectivityMap), origin.
    links[k].T is the CoM frame in the joint frame, joints[k].T the joint frame in the parent's
    CoM frame (spart's body(k+1) R_com/p_com and R_joint/p_joint). ``names`` (optional) =
    (robot name, base name, link names, joint names) overrides the model's names in the struct.
    """
    if not isinstance(model, _spart.Model):
        raise TypeError("robot_from_model: model must be a spart.Model")
    n = model.num_links
    body_names, joint_names, name = list(model.body_names), list(model.joint_names), model.name
    if names is not None:
        name, base_name, link_names, jnames = names
        body_names = [base_name] + list(link_names)
        joint_names = [""] + list(jnames)
    links, joints = [], []
    for k in range(1, n + 1):
        b = model.body(k)
        links.append(
            Struct(
                id=k,
                name=body_names[k],
                parent_joint=k,
                T=_homogeneous(b["R_com"], b["p_com"]),
                mass=float(b["mass"]),
                inertia=np.array(b["inertia"], dtype=float),
            )
        )
        joints.append(
            Struct(
                id=k,
                name=joint_names[k],
                type=_JOINT_TYPE[b["joint"]],
                q_id=b["coordinate"] + 1 if b["coordinate"] >= 0 else -1,
                parent_link=b["parent"],
                child_link=k,
                axis=np.array(b["axis"], dtype=float).reshape(3, 1),
                T=_homogeneous(b["R_joint"], b["p_joint"]),
            )
        )
    b0 = model.body(0)
    base_link = Struct(
        name=body_names[0],
        T=_homogeneous(b0["R_com"], b0["p_com"]),
        mass=float(b0["mass"]),
        inertia=np.array(b0["inertia"], dtype=float),
    )
    robot = Robot(
        name=name,
        n_q=model.num_coordinates,
        n_links_joints=n,
        links=links,
        joints=joints,
        base_link=base_link,
        origin=origin,
        model=model,
    )
    branch, child, child_base = _connectivity(model)
    robot.con = Struct(branch=branch, child=child, child_base=child_base)
    return robot


def _connectivity(model):
    parents = model.parents
    n = model.num_links
    branch = _branch(parents)
    child = np.zeros((n, n), dtype=int)
    child_base = np.zeros((n, 1), dtype=int)
    for i in range(1, n + 1):
        if parents[i] == 0:
            child_base[i - 1, 0] = 1
        else:
            child[i - 1, parents[i] - 1] = 1
    return branch, child, child_base


def _robot_keys(model):
    link_id = {name: k for k, name in enumerate(model.body_names)}
    joint_id = {model.joint_names[k]: k for k in range(1, model.num_bodies)}
    q_id = {model.joint_names[k]: c + 1 for k, c in enumerate(model.coordinates) if k > 0 and c >= 0}
    return Struct(link_id=link_id, joint_id=joint_id, q_id=q_id)


def urdf2robot(filename, verbose_flag=False):
    """[robot, robot_keys] = urdf2robot(filename, verbose_flag): a robot from a URDF file.

    spart.Model.from_urdf loads it (same numbering as SPART: depth-first from the base, children
    in document order; fixed joints kept as links). Returns the robot struct (see
    robot_from_model; ``robot.model`` is the spart.Model) and robot_keys with the dicts
    link_id (link name -> id, the base 0), joint_id (joint name -> id) and q_id (moving joint
    name -> q_id), as SPART's containers.Map: ``robot_keys.link_id["link_3"]``. Loader
    warnings are spart.ModelWarning; errors spart.ModelError (a ValueError).
    """
    model = _spart.Model.from_urdf(str(filename))
    robot = robot_from_model(model, origin="urdf")
    if verbose_flag:
        print(f"Number of links: {model.num_bodies} (including the base link)")
        print(f"Base link: {model.body_names[0]}")
        print(f"Number of joint variables: {model.num_coordinates}")
    return robot, _robot_keys(model)


def robot_from_json(source):
    """A robot from a SPART robot struct saved as JSON (not a SPART function).

    ``source`` is a path to a file holding the struct or an object with a ``robot`` member (as
    SPART's reference files), or the struct itself as a dict (spart.Model.from_json /
    from_json_string). Returns the robot struct (see robot_from_model); its origin is the
    struct's ('urdf', 'DH'), 'json' if it has none.
    """
    if isinstance(source, dict):
        model = _spart.Model.from_json_string(json.dumps(source))
        struct = source
    else:
        model = _spart.Model.from_json(str(source))
        with open(source) as f:
            struct = json.load(f)
    struct = struct.get("robot", struct) if isinstance(struct, dict) else {}
    origin = struct.get("origin", "json") if isinstance(struct, dict) else "json"
    return robot_from_model(model, origin=origin if isinstance(origin, str) else "json")


def _field(obj, name):
    if isinstance(obj, dict):
        return obj[name]
    return getattr(obj, name)


def DH_Serial2robot(DH_data):
    """[robot, T_Ln_EE] = DH_Serial2robot(DH_data): a serial arm from Denavit-Hartenberg data.

    DH_data as SPART's (a dict or an object with attributes): n; base with mass, I (3x3) and
    T_L0_J1 (4x4, the first joint in the base frame); man (n entries) with type (1 revolute,
    2 prismatic), DH with d, theta, a, alpha, b (3, the link's CoM to the next joint, link
    frame), mass, I; EE with theta, d. Built by spart.Model.from_dh. T_Ln_EE (4x4) is the
    end-effector frame in the last link's CoM frame (the model's end_effector). The struct's
    names are SPART's ('DH robot', 'Base', 'L1'.., 'J1'..).
    """
    n = int(_field(DH_data, "n"))
    man = _field(DH_data, "man")
    if len(man) != n:
        raise ValueError(f"DH_Serial2robot: DH_data.man has {len(man)} entries, DH_data.n is {n}")
    types_ = {0: "fixed", 1: "revolute", 2: "prismatic"}
    rows = []
    for k, m in enumerate(man):
        t = int(_field(m, "type"))
        if t not in types_:
            raise ValueError(f"DH_Serial2robot: DH_data.man({k + 1}).type must be 0, 1 or 2, got {t}")
        dh = _field(m, "DH")
        rows.append(
            dict(
                type=types_[t],
                d=float(_field(dh, "d")),
                theta=float(_field(dh, "theta")),
                a=float(_field(dh, "a")),
                alpha=float(_field(dh, "alpha")),
                com_to_next=np.asarray(_field(m, "b"), dtype=float).reshape(3),
                mass=float(_field(m, "mass")),
                inertia=np.asarray(_field(m, "I"), dtype=float).reshape(3, 3),
            )
        )
    base = _field(DH_data, "base")
    T = np.asarray(_field(base, "T_L0_J1"), dtype=float).reshape(4, 4)
    ee = _field(DH_data, "EE")
    model = _spart.Model.from_dh(
        rows,
        float(_field(base, "mass")),
        np.asarray(_field(base, "I"), dtype=float).reshape(3, 3),
        T[:3, :3],
        T[:3, 3],
        float(_field(ee, "theta")),
        float(_field(ee, "d")),
    )
    robot = robot_from_model(
        model,
        origin="DH",
        names=("DH robot", "Base", [f"L{k}" for k in range(1, n + 1)], [f"J{k}" for k in range(1, n + 1)]),
    )
    R_ee, p_ee = model.end_effector
    return robot, _homogeneous(R_ee, p_ee)


def ConnectivityMap(robot):
    """[branch, child, child_base] = ConnectivityMap(robot): the tree's connectivity.

    branch (n x n): (i, j) = 1 if link j is on the path from the base to link i (i included);
    child (n x n): (i, j) = 1 if link i is a child of link j; child_base (n x 1): 1 if link i
    is a child of the base. From the model's parent indices (spart.Model.parents).
    """
    return _connectivity(_model(robot, "ConnectivityMap"))


def SkewSym(x):
    """T = SkewSym(x): the 3x3 skew-symmetric matrix of x (3), T @ y = cross(x, y)."""
    a = _vector("SkewSym", "x", x, 3)
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def Angles321_DCM(Angles):
    """DCM = Angles321_DCM(Angles): the DCM of the 3-2-1 angles [phi; theta; psi] (rad);
    spart.dcm_from_angles321."""
    return _spart.dcm_from_angles321(_vector("Angles321_DCM", "Angles", Angles, 3))


def DCM_Angles321(DCM):
    """Angles = DCM_Angles321(DCM): the 3-2-1 angles (3 x 1, rad); spart.angles321_from_dcm."""
    return _column(_spart.angles321_from_dcm(_matrix("DCM_Angles321", "DCM", DCM, (3, 3))))


def Angles123_DCM(Angles):
    """DCM = Angles123_DCM(Angles): the DCM of the 1-2-3 angles (rad); spart.dcm_from_angles123."""
    return _spart.dcm_from_angles123(_vector("Angles123_DCM", "Angles", Angles, 3))


def DCM_Angles123(DCM):
    """Angles = DCM_Angles123(DCM): the 1-2-3 angles (3 x 1, rad); spart.angles123_from_dcm
    (not in SPART, the inverse of Angles123_DCM)."""
    return _column(_spart.angles123_from_dcm(_matrix("DCM_Angles123", "DCM", DCM, (3, 3))))


def quat_DCM(q):
    """DCM = quat_DCM(q): the DCM of a scalar-last quaternion q = [e sin(a/2); cos(a/2)];
    spart.dcm_from_quaternion."""
    return _spart.dcm_from_quaternion(_vector("quat_DCM", "q", q, 4))


def DCM_quat(DCM):
    """q = DCM_quat(DCM): the scalar-last quaternion (4 x 1) of a DCM; spart.quaternion_from_dcm."""
    return _column(_spart.quaternion_from_dcm(_matrix("DCM_quat", "DCM", DCM, (3, 3))))


def Euler_DCM(e, alpha):
    """DCM = Euler_DCM(e, alpha): the DCM of a rotation by alpha (rad) about the unit axis e;
    spart.dcm_from_euler_axis."""
    return _spart.dcm_from_euler_axis(_vector("Euler_DCM", "e", e, 3), float(alpha))


# ----------------------------------------------------------------------------------------------
# Inputs
# ----------------------------------------------------------------------------------------------


def _model(robot, fname):
    if isinstance(robot, _spart.Model):
        return robot
    model = getattr(robot, "model", None)
    if isinstance(model, _spart.Model):
        return model
    raise ValueError(
        f"{fname}: robot must be a robot from spart.compat.urdf2robot, DH_Serial2robot or "
        f"robot_from_json (or a spart.Model), got {type(robot).__name__}"
    )


def _vector(fname, name, x, size):
    """x as a flat float array of `size` entries; accepts (size,), (size, 1) and lists."""
    a = np.asarray(x, dtype=float)
    if a.shape in ((size,), (size, 1)) or (size == 1 and a.ndim == 0):
        return a.reshape(size).copy()
    raise ValueError(
        f"{fname}: {name} must have {size} entries (a flat array or a ({size}, 1) column), got shape {a.shape}"
    )


def _matrix(fname, name, x, shape):
    a = np.asarray(x, dtype=float)
    if a.shape == shape:
        return a.copy()
    if shape[1] == 1 and a.shape == shape[:1]:
        return a.reshape(shape).copy()
    raise ValueError(f"{fname}: {name} must have shape {shape}, got {a.shape}")


def _wrenches(fname, model, wF0, wFm):
    return _vector(fname, "wF0", wF0, 6), _matrix(fname, "wFm", wFm, (6, model.num_links))


def _column(v):
    return np.asarray(v, dtype=float).reshape(-1, 1)


# ----------------------------------------------------------------------------------------------
# States and the registry of returned arrays
# ----------------------------------------------------------------------------------------------


class _State:
    """The state an array was computed from: the configuration, optionally rates."""

    __slots__ = ("model", "R0", "r0", "qm", "u0", "um", "u0dot", "umdot")

    def __init__(self, model, R0, r0, qm, u0=None, um=None, u0dot=None, umdot=None):
        self.model, self.R0, self.r0, self.qm = model, R0, r0, qm
        self.u0, self.um, self.u0dot, self.umdot = u0, um, u0dot, umdot

    def with_velocities(self, u0, um):
        return _State(self.model, self.R0, self.r0, self.qm, u0, um)

    def with_accelerations(self, u0dot, umdot):
        return _State(self.model, self.R0, self.r0, self.qm, self.u0, self.um, u0dot, umdot)

    def same_configuration(self, other):
        return (
            self.model is other.model
            and np.array_equal(self.R0, other.R0)
            and np.array_equal(self.r0, other.r0)
            and np.array_equal(self.qm, other.qm)
        )

    def same_velocities(self, other):
        return np.array_equal(self.u0, other.u0) and np.array_equal(self.um, other.um)

    def same_accelerations(self, other):
        return np.array_equal(self.u0dot, other.u0dot) and np.array_equal(self.umdot, other.umdot)


class _Entry:
    __slots__ = ("ref", "snapshot", "state", "producer", "name")


_registry = {}

# Which function returns each intermediate (for the messages).
_PRODUCER = {
    **dict.fromkeys(("RJ", "RL", "rJ", "rL", "e", "g"), "Kinematics"),
    **dict.fromkeys(("Bij", "Bi0", "P0", "pm"), "DiffKinematics"),
    **dict.fromkeys(("t0", "tL"), "Velocities"),
    **dict.fromkeys(("t0dot", "tLdot"), "Accelerations"),
    **dict.fromkeys(("I0", "Im"), "I_I"),
    **dict.fromkeys(("M0_tilde", "Mm_tilde"), "MCB"),
    **dict.fromkeys(("H0", "H0m", "Hm"), "GIM"),
    "N": "NOC",
    "Ndot": "NOCdot",
}


def _forget(key, ref):
    entry = _registry.get(key)
    if entry is not None and entry.ref is ref:
        del _registry[key]


def _out(value, state, producer, name):
    """A fresh array of `value`, registered as `producer`'s `name` of `state`."""
    arr = np.array(value, dtype=float, copy=True)
    key = id(arr)
    entry = _Entry()
    entry.ref = weakref.ref(arr, lambda r, key=key: _forget(key, r))
    entry.snapshot = arr.copy()
    entry.state, entry.producer, entry.name = state, producer, name
    _registry[key] = entry
    return arr


def _entry(fname, name, arr, role=None):
    """The registration of the intermediate argument `name` (role: the output it stands for)."""
    role = role or name
    producer = _PRODUCER[role]
    head = (
        f"{fname}: {name} was not returned by spart.compat.{producer} (or was changed since); "
        "compat computes from the state that produced it"
    )
    entry = _registry.get(id(arr)) if isinstance(arr, np.ndarray) else None
    if entry is None or entry.ref() is not arr:
        what = "this array" if isinstance(arr, np.ndarray) else f"a {type(arr).__name__}"
        raise ValueError(
            f"{head}, and {what} is not one compat returned (a copy or a slice is not): "
            f"pass the {role} that {producer} returned"
        )
    if arr.shape != entry.snapshot.shape or not np.array_equal(arr, entry.snapshot, equal_nan=True):
        raise ValueError(f"{head}: this {role} was changed in place since {entry.producer} returned it")
    if entry.name != role:
        raise ValueError(f"{fname}: {name} is the {entry.name} that {entry.producer} returned, not its {role}")
    return entry


def _state(fname, model, **args):
    """The common state of the intermediate arguments args (name -> array or (array, role)).

    Checks that every one was returned by compat, unchanged, for the same robot and
    configuration, and that those that depend on rates agree on them. Returns the state with
    the most (the accelerations' if any, else the velocities', else the configuration's).
    """
    entries = []
    for name, value in args.items():
        arr, role = value if isinstance(value, tuple) else (value, None)
        entries.append((name, _entry(fname, name, arr, role)))
    name0, e0 = entries[0]
    if e0.state.model is not model:
        raise ValueError(f"{fname}: {name0} was computed for another robot than the one given")
    for name, e in entries[1:]:
        if not e0.state.same_configuration(e.state):
            raise ValueError(f"{fname}: {name} and {name0} come from different states (robot, R0, r0 or qm differ)")
    best_name, best = name0, e0.state
    for name, e in entries:
        s = e.state
        if s.u0 is None:
            continue
        if best.u0 is not None and not best.same_velocities(s):
            raise ValueError(f"{fname}: {name} and {best_name} come from different velocities (u0, um)")
        if best.u0 is not None and best.u0dot is not None and s.u0dot is not None and not best.same_accelerations(s):
            raise ValueError(f"{fname}: {name} and {best_name} come from different accelerations (u0dot, umdot)")
        if best.u0 is None or (best.u0dot is None and s.u0dot is not None):
            best_name, best = name, s
    return best


def _same(fname, name, value, expected, source):
    if not np.array_equal(value, expected):
        raise ValueError(f"{fname}: {name} differs from the {name} of the state that {source} came from")


def _quantities(state, wF0=None, wFm=None, tau0=None, taum=None):
    """Every SPART output of `state` (zeros for what it lacks), by spart's C++ code."""
    model = state.model
    n, nl = model.num_coordinates, model.num_links

    def z(v, *shape):
        return np.zeros(shape) if v is None else v

    return _spart._spart_quantities(
        model,
        state.R0,
        state.r0,
        state.qm,
        z(state.u0, 6),
        z(state.um, n),
        z(state.u0dot, 6),
        z(state.umdot, n),
        z(wF0, 6),
        z(wFm, 6, nl),
        z(tau0, 6),
        z(taum, n),
    )


def _stack(mats, k):
    """A list of n (k x k) matrices as MATLAB's k x k x n array."""
    return np.stack(mats, axis=2) if len(mats) else np.zeros((k, k, 0))


def _check_ok(q, key, fname, what):
    if not (np.asarray(q[key]).size and np.all(np.asarray(q[key]) == 1.0)):
        raise _spart.DynamicsError(
            f"{fname}: {what} failed (non-finite input, a singular inertia, or a joint that moves no inertia)"
        )


# ----------------------------------------------------------------------------------------------
# Kinematics
# ----------------------------------------------------------------------------------------------


def Kinematics(R0, r0, qm, robot):
    """[RJ, RL, rJ, rL, e, g] = Kinematics(R0, r0, qm, robot): the poses of joints and links.

    R0 (3x3, base -> inertial), r0 (3, base CoM, inertial), qm (n_q). Returns RJ, RL (3, 3, n):
    joint and link-CoM frame rotations (frame -> inertial); rJ, rL (3, n): joint origins and
    link CoMs; e (3, n): joint axes; g (3, n): rL - rJ, all inertial. By
    spart.forward_kinematics (data.R_joint, R, r_joint, r, axis, joint_to_com).
    """
    model = _model(robot, "Kinematics")
    state = _State(
        model,
        _matrix("Kinematics", "R0", R0, (3, 3)),
        _vector("Kinematics", "r0", r0, 3),
        _vector("Kinematics", "qm", qm, model.num_coordinates),
    )
    q = _quantities(state)
    return (
        _out(_stack(q["RJ"], 3), state, "Kinematics", "RJ"),
        _out(_stack(q["RL"], 3), state, "Kinematics", "RL"),
        _out(q["rJ"], state, "Kinematics", "rJ"),
        _out(q["rL"], state, "Kinematics", "rL"),
        _out(q["e"], state, "Kinematics", "e"),
        _out(q["g"], state, "Kinematics", "g"),
    )


def DiffKinematics(R0, r0, rL, e, g, robot):
    """[Bij, Bi0, P0, pm] = DiffKinematics(R0, r0, rL, e, g, robot): twist propagation.

    rL, e, g from Kinematics (R0, r0 the same as given to it). Returns Bij (n, n, 6, 6):
    Bij[i, j] = [I 0; SkewSym(rL_j - rL_i) I] if link j is on the path from the base to link i
    (j = i included), else zeros; Bi0 (n, 6, 6): Bi0[i] = [I 0; SkewSym(r0 - rL_i) I]; P0 (6x6)
    = blkdiag(R0, I); pm (6, n): [e; e x g] revolute, [0; e] prismatic, 0 fixed. P0 and pm
    are spart's (base_twist_matrix, joint_twist_vector); Bij and Bi0, which spart never forms,
    are built here from that definition with the positions rL, r0.
    """
    f = "DiffKinematics"
    model = _model(robot, f)
    state = _state(f, model, rL=rL, e=e, g=g)
    _same(f, "R0", _matrix(f, "R0", R0, (3, 3)), state.R0, "rL")
    _same(f, "r0", _vector(f, "r0", r0, 3), state.r0, "rL")
    q = _quantities(state)
    n = model.num_links
    r = np.asarray(q["rL"])
    branch = _branch(model.parents)
    Bij = np.zeros((n, n, 6, 6))
    Bi0 = np.zeros((n, 6, 6))
    eye = np.eye(3)
    for i in range(n):
        for j in range(n):
            if branch[i, j]:
                Bij[i, j, :3, :3] = Bij[i, j, 3:, 3:] = eye
                Bij[i, j, 3:, :3] = SkewSym(r[:, j] - r[:, i])
        Bi0[i, :3, :3] = Bi0[i, 3:, 3:] = eye
        Bi0[i, 3:, :3] = SkewSym(state.r0 - r[:, i])
    return (
        _out(Bij, state, f, "Bij"),
        _out(Bi0, state, f, "Bi0"),
        _out(q["P0"], state, f, "P0"),
        _out(q["pm"], state, f, "pm"),
    )


def Velocities(Bij, Bi0, P0, pm, u0, um, robot):
    """[t0, tL] = Velocities(Bij, Bi0, P0, pm, u0, um, robot): the twists of base and links.

    Bij, Bi0, P0, pm from DiffKinematics; u0 (6, [angular velocity in the base frame; r0 rate,
    inertial]), um (n_q). Returns t0 (6, 1) and tL (6, n): [angular velocity; CoM velocity],
    inertial. By spart.velocities (data.twist), on the true parent of every link.
    """
    f = "Velocities"
    model = _model(robot, f)
    state = _state(f, model, Bij=Bij, Bi0=Bi0, P0=P0, pm=pm)
    state = state.with_velocities(_vector(f, "u0", u0, 6), _vector(f, "um", um, model.num_coordinates))
    q = _quantities(state)
    return _out(q["t0"], state, f, "t0"), _out(q["tL"], state, f, "tL")


def Accelerations(t0, tL, P0, pm, Bi0, Bij, u0, um, u0dot, umdot, robot):
    """[t0dot, tLdot] = Accelerations(t0, tL, P0, pm, Bi0, Bij, u0, um, u0dot, umdot, robot).

    t0, tL from Velocities (u0, um the same as given to it), P0, pm, Bi0, Bij from
    DiffKinematics; u0dot (6, [angular acceleration, base frame; r0 acceleration, inertial]),
    umdot (n_q). Returns the twist rates t0dot (6, 1), tLdot (6, n), inertial. By
    spart.accelerations (data.twist_rate).
    """
    f = "Accelerations"
    model = _model(robot, f)
    state = _state(f, model, t0=t0, tL=tL, P0=P0, pm=pm, Bi0=Bi0, Bij=Bij)
    _same(f, "u0", _vector(f, "u0", u0, 6), state.u0, "t0")
    _same(f, "um", _vector(f, "um", um, model.num_coordinates), state.um, "t0")
    state = state.with_accelerations(_vector(f, "u0dot", u0dot, 6), _vector(f, "umdot", umdot, model.num_coordinates))
    q = _quantities(state)
    return _out(q["t0dot"], state, f, "t0dot"), _out(q["tLdot"], state, f, "tLdot")


def I_I(R0, RL, robot):
    """[I0, Im] = I_I(R0, RL, robot): the inertias in the inertial frame.

    RL from Kinematics (R0 the same as given to it). Returns I0 (3x3) and Im (3, 3, n), each
    about its body's CoM, inertial components. By spart.link_inertias (data.inertia).
    """
    f = "I_I"
    model = _model(robot, f)
    state = _state(f, model, RL=RL)
    _same(f, "R0", _matrix(f, "R0", R0, (3, 3)), state.R0, "RL")
    q = _quantities(state)
    return _out(q["I0"], state, f, "I0"), _out(_stack(q["Im"], 3), state, f, "Im")


def Center_of_Mass(r0, rL, robot):
    """r_com = Center_of_Mass(r0, rL, robot): the system's centre of mass (3, 1), inertial.

    rL from Kinematics (r0 the same as given to it). By spart.center_of_mass.
    """
    f = "Center_of_Mass"
    model = _model(robot, f)
    state = _state(f, model, rL=rL)
    _same(f, "r0", _vector(f, "r0", r0, 3), state.r0, "rL")
    return _out(_column(_quantities(state)["r_com"]), state, f, "r_com")


def _data(state):
    data = _spart.Data(state.model)
    if state.u0 is None:
        _spart.forward_kinematics(state.model, data, state.R0, state.r0, state.qm)
    else:
        _spart.update_kinematics(state.model, data, state.R0, state.r0, state.qm, state.u0, state.um)
    return data


def _link(fname, model, i):
    if isinstance(i, (bool, np.bool_)) or not isinstance(i, (int, np.integer, float, np.floating)) or i != int(i):
        raise ValueError(f"{fname}: i must be a link id (an integer), got {i!r}")
    i = int(i)
    if not 0 <= i <= model.num_links:
        raise ValueError(f"{fname}: i = {i} is not a link id of this robot (1..{model.num_links}, 0 the base)")
    return i


def Jacob(rp, r0, rL, P0, pm, i, robot):
    """[J0, Jm] = Jacob(rp, r0, rL, P0, pm, i, robot): the Jacobian of a point of link i.

    rp (3): the point, inertial; i: SPART's link id (1..n; 0 the base); rL from Kinematics
    (r0 the same as given to it), P0, pm from DiffKinematics. Returns J0 (6x6) and Jm (6, n_q)
    with [angular velocity; velocity of rp] = J0 u0 + Jm um. By spart.jacobian.
    """
    f = "Jacob"
    model = _model(robot, f)
    state = _state(f, model, rL=rL, P0=P0, pm=pm)
    _same(f, "r0", _vector(f, "r0", r0, 3), state.r0, "rL")
    i = _link(f, model, i)
    point = _vector(f, "rp", rp, 3)
    J0, Jm = _spart.jacobian(model, _data(state), i, point)
    return _out(J0, state, f, "J0"), _out(Jm, state, f, "Jm")


def Jacobdot(rp, tp, r0, t0, rL, tL, P0, pm, i, robot):
    """[J0dot, Jmdot] = Jacobdot(rp, tp, r0, t0, rL, tL, P0, pm, i, robot): Jacob's rates.

    rp (3): the point, inertial, moving with link i (SPART's id, 0 the base); tp (6): its
    twist (SPART uses its velocity part, tp[3:6]; spart derives it from the link's twist, and
    a tp whose velocity disagrees with it is refused); t0, tL from Velocities, rL from
    Kinematics (r0 the same as given to it), P0, pm from DiffKinematics. Returns J0dot (6x6),
    Jmdot (6, n_q). By spart.jacobian_derivative.
    """
    f = "Jacobdot"
    model = _model(robot, f)
    state = _state(f, model, t0=t0, tL=tL, rL=rL, P0=P0, pm=pm)
    _same(f, "r0", _vector(f, "r0", r0, 3), state.r0, "rL")
    i = _link(f, model, i)
    point = _vector(f, "rp", rp, 3)
    twist = _vector(f, "tp", tp, 6)
    data = _data(state)
    J0, Jm = _spart.jacobian(model, data, i, point)
    velocity = (J0 @ state.u0 + Jm @ state.um)[3:]
    scale = max(1.0, float(np.max(np.abs(velocity))))
    if not np.max(np.abs(twist[3:] - velocity)) <= 1e-9 * scale:
        raise ValueError(
            f"{f}: tp's velocity {twist[3:]} is not that of the point rp moving with link {i} ({velocity}); "
            "spart computes the rates for the point moving with the link"
        )
    J0dot, Jmdot = _spart.jacobian_derivative(model, data, i, point)
    return _out(J0dot, state, f, "J0dot"), _out(Jmdot, state, f, "Jmdot")


def NOC(r0, rL, P0, pm, robot):
    """N = NOC(r0, rL, P0, pm, robot): the natural orthogonal complement.

    rL from Kinematics (r0 the same as given to it), P0, pm from DiffKinematics. Returns N
    ((6 + 6 n) x (6 + n_q)) with [t0; tL(:)] = N [u0; um]. By
    spart.natural_orthogonal_complement.
    """
    f = "NOC"
    model = _model(robot, f)
    state = _state(f, model, rL=rL, P0=P0, pm=pm)
    _same(f, "r0", _vector(f, "r0", r0, 3), state.r0, "rL")
    return _out(_quantities(state)["N"], state, f, "N")


def NOCdot(r0, t0, rL, tL, P0, pm, robot):
    """Ndot = NOCdot(r0, t0, rL, tL, P0, pm, robot): the time derivative of NOC's N.

    t0, tL from Velocities, rL from Kinematics (r0 the same as given to it), P0, pm from
    DiffKinematics. Returns Ndot ((6 + 6 n) x (6 + n_q)). By
    spart.natural_orthogonal_complement_derivative.
    """
    f = "NOCdot"
    model = _model(robot, f)
    state = _state(f, model, t0=t0, tL=tL, rL=rL, P0=P0, pm=pm)
    _same(f, "r0", _vector(f, "r0", r0, 3), state.r0, "rL")
    return _out(_quantities(state)["Ndot"], state, f, "Ndot")


# ----------------------------------------------------------------------------------------------
# Dynamics
# ----------------------------------------------------------------------------------------------


def MCB(I0, Im, Bij, Bi0, robot):
    """[M0_tilde, Mm_tilde] = MCB(I0, Im, Bij, Bi0, robot): the composite-body mass matrices.

    I0, Im from I_I, Bij, Bi0 from DiffKinematics. Returns M0_tilde (6x6) and Mm_tilde
    (6, 6, n): the 6x6 mass matrix of the base and of each link with everything outboard of
    it, about its CoM, inertial. By spart.composite_inertias (dyn.composite[i].matrix()).
    """
    f = "MCB"
    model = _model(robot, f)
    state = _state(f, model, I0=I0, Im=Im, Bij=Bij, Bi0=Bi0)
    q = _quantities(state)
    return _out(q["M0_tilde"], state, f, "M0_tilde"), _out(_stack(q["Mm_tilde"], 6), state, f, "Mm_tilde")


def GIM(M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot):
    """[H0, H0m, Hm] = GIM(M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot): generalized inertia.

    M0_tilde, Mm_tilde from MCB, Bij, Bi0, P0, pm from DiffKinematics. Returns H0 (6x6),
    H0m (6, n_q), Hm (n_q x n_q): H = [H0 H0m; H0m' Hm] for [u0; um]. By
    spart.generalized_inertia.
    """
    f = "GIM"
    model = _model(robot, f)
    state = _state(f, model, M0_tilde=M0_tilde, Mm_tilde=Mm_tilde, Bij=Bij, Bi0=Bi0, P0=P0, pm=pm)
    q = _quantities(state)
    return _out(q["H0"], state, f, "H0"), _out(q["H0m"], state, f, "H0m"), _out(q["Hm"], state, f, "Hm")


def CIM(t0, tL, I0, Im, M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot):
    """[C0, C0m, Cm0, Cm] = CIM(t0, tL, I0, Im, M0_tilde, Mm_tilde, Bij, Bi0, P0, pm, robot).

    t0, tL from Velocities, I0, Im from I_I, M0_tilde, Mm_tilde from MCB, Bij, Bi0, P0, pm
    from DiffKinematics. Returns the convective inertia blocks C0 (6x6), C0m (6, n_q),
    Cm0 (n_q, 6), Cm (n_q x n_q): C = [C0 C0m; Cm0 Cm], H udot + C u = tau. By
    spart.convective_inertia.
    """
    f = "CIM"
    model = _model(robot, f)
    state = _state(
        f, model, t0=t0, tL=tL, I0=I0, Im=Im, M0_tilde=M0_tilde, Mm_tilde=Mm_tilde, Bij=Bij, Bi0=Bi0, P0=P0, pm=pm
    )
    q = _quantities(state)
    return tuple(_out(q[k], state, f, k) for k in ("C0", "C0m", "Cm0", "Cm"))


def GIM_NOC(N, I0, Im, robot):
    """H = GIM_NOC(N, I0, Im, robot): the generalized inertia ((6 + n_q) square), full.

    N from NOC, I0, Im from I_I. SPART forms N' M N; this returns spart.generalized_inertia's
    H (O(n)), the same matrix up to round-off.
    """
    f = "GIM_NOC"
    model = _model(robot, f)
    state = _state(f, model, N=N, I0=I0, Im=Im)
    return _out(_quantities(state)["H"], state, f, "H")


def CIM_NOC(N, Ndot, t0, tL, I0, Im, robot):
    """C = CIM_NOC(N, Ndot, t0, tL, I0, Im, robot): the convective inertia ((6 + n_q) square).

    N from NOC, Ndot from NOCdot, t0, tL from Velocities, I0, Im from I_I. SPART forms
    N' (M Ndot + Mdot N); this returns spart.convective_inertia's C, the same matrix up to
    round-off.
    """
    f = "CIM_NOC"
    model = _model(robot, f)
    state = _state(f, model, N=N, Ndot=Ndot, t0=t0, tL=tL, I0=I0, Im=Im)
    return _out(_quantities(state)["C"], state, f, "C")


def ID(wF0, wFm, t0, tL, t0dot, tLdot, P0, pm, I0, Im, Bij, Bi0, robot):
    """[tau0, taum] = ID(wF0, wFm, t0, tL, t0dot, tLdot, P0, pm, I0, Im, Bij, Bi0, robot).

    Inverse dynamics of a flying base. wF0 (6): wrench [torque; force] on the base at its
    CoM, wFm (6, n): one per link at its CoM, inertial; t0, tL from Velocities, t0dot, tLdot
    from Accelerations (the accelerations u0dot, umdot given to it are those computed for),
    P0, pm, Bij, Bi0 from DiffKinematics, I0, Im from I_I. Returns tau0 (6, 1, [torque, base
    frame; force, inertial]) and taum (n_q, 1). By spart.inverse_dynamics.
    """
    f = "ID"
    model = _model(robot, f)
    state = _state(f, model, t0dot=t0dot, tLdot=tLdot, t0=t0, tL=tL, P0=P0, pm=pm, I0=I0, Im=Im, Bij=Bij, Bi0=Bi0)
    w0, wm = _wrenches(f, model, wF0, wFm)
    q = _quantities(state, w0, wm)
    return _out(q["tau0_ID"], state, f, "tau0"), _out(q["taum_ID"], state, f, "taum")


def FD(tau0, taum, wF0, wFm, t0, tL, P0, pm, I0, Im, Bij, Bi0, u0, um, robot):
    """[u0dot, umdot] = FD(tau0, taum, wF0, wFm, t0, tL, P0, pm, I0, Im, Bij, Bi0, u0, um, robot).

    Forward dynamics. tau0 (6, [torque, base frame; force, inertial]), taum (n_q); wF0, wFm
    as ID's; t0, tL from Velocities (u0, um the same as given to it), P0, pm, Bij, Bi0 from
    DiffKinematics, I0, Im from I_I. Returns u0dot (6, 1, [angular acceleration, base frame;
    r0 acceleration, inertial]) and umdot (n_q, 1). By spart.forward_dynamics (O(n), on the
    true parent of every link); raises spart.DynamicsError where it fails.
    """
    f = "FD"
    model = _model(robot, f)
    state = _state(f, model, t0=t0, tL=tL, P0=P0, pm=pm, I0=I0, Im=Im, Bij=Bij, Bi0=Bi0)
    _same(f, "u0", _vector(f, "u0", u0, 6), state.u0, "t0")
    _same(f, "um", _vector(f, "um", um, model.num_coordinates), state.um, "t0")
    w0, wm = _wrenches(f, model, wF0, wFm)
    n = model.num_coordinates
    q = _quantities(state, w0, wm, _vector(f, "tau0", tau0, 6), _vector(f, "taum", taum, n))
    _check_ok(q, "ok_FD", f, "spart.forward_dynamics")
    return _out(q["u0dot_FD"], state, f, "u0dot"), _out(q["umdot_FD"], state, f, "umdot")


def Floating_ID(wF0, wFm, Mm_tilde, H0, t0, tm, P0, pm, I0, Im, Bij, Bi0, u0, um, umdot, robot):
    """[taum, u0dot] = Floating_ID(wF0, wFm, Mm_tilde, H0, t0, tm, P0, pm, I0, Im, Bij, Bi0, u0, um, umdot, robot).

    Inverse dynamics of a floating base (no base force): the joint forces and the base's
    acceleration for the joint accelerations umdot (n_q). wF0, wFm as ID's; Mm_tilde from MCB,
    H0 from GIM, t0, tm (SPART's name of tL) from Velocities (u0, um the same as given to
    it), P0, pm, Bij, Bi0 from DiffKinematics, I0, Im from I_I. Returns taum (n_q, 1) and
    u0dot (6, 1, [angular acceleration, base frame; r0 acceleration, inertial]), in SPART's
    order. By spart.floating_inverse_dynamics; raises spart.DynamicsError where it fails.
    """
    f = "Floating_ID"
    model = _model(robot, f)
    state = _state(
        f, model, t0=t0, tm=(tm, "tL"), Mm_tilde=Mm_tilde, H0=H0, P0=P0, pm=pm, I0=I0, Im=Im, Bij=Bij, Bi0=Bi0
    )
    _same(f, "u0", _vector(f, "u0", u0, 6), state.u0, "t0")
    _same(f, "um", _vector(f, "um", um, model.num_coordinates), state.um, "t0")
    w0, wm = _wrenches(f, model, wF0, wFm)
    rates = state.with_accelerations(np.zeros(6), _vector(f, "umdot", umdot, model.num_coordinates))
    q = _quantities(rates, w0, wm)
    _check_ok(q, "ok_FID", f, "spart.floating_inverse_dynamics")
    return _out(q["taum_FID"], state, f, "taum"), _out(q["u0dot_FID"], state, f, "u0dot")
