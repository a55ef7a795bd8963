"""Dispersions: what a campaign draws per case, and how the draws reach the simulation.

A dispersion draws `size` numbers from a distribution (uniform, or normal truncated to
[low, high]) with its own random stream, derived from the case's seed and the dispersion's
name, so adding or reordering dispersions does not change the others' draws. Kinds:

    option                 an nps.Options field (gains, rates, noise, ...): set, scale or add
    rotation               a rotation vector (random axis, drawn angle), e.g. initial_attitude_error
    mass                   a body's mass: scale, add or set
    inertia                a body's inertia: factors on its principal second moments (stays physical)
    com                    a body's CoM offset (m, in its CoM frame): moves the CoM, not the geometry
    actuator_scale         the diagonal of torque_map (scale factors, one per joint)
    actuator_misalignment  the off-diagonal entries of torque_map (cross-coupling)
"""

from __future__ import annotations

import dataclasses
import statistics
import zlib

import numpy as np

#: dispersion kinds -> what `apply` may be (the first is the default)
KINDS = {
    "option": ("set", "scale", "add"),
    "rotation": ("set",),
    "mass": ("scale", "add", "set"),
    "inertia": ("scale",),
    "com": ("add",),
    "actuator_scale": ("set",),
    "actuator_misalignment": ("set",),
}
MODEL_KINDS = ("mass", "inertia", "com")
NUM_JOINTS = 4  # the NPS arm (torque_map is 4 x 4)


@dataclasses.dataclass(frozen=True)
class Distribution:
    """uniform on [low, high], or normal(mean, std) truncated to [low, high] (infinite: none);
    std 0 (or low == high) pins a component of a vector."""

    kind: str
    low: tuple
    high: tuple
    mean: tuple = ()
    std: tuple = ()

    def sample(self, rng, size):
        u = rng.random(size)
        low, high = np.asarray(self.low, float), np.asarray(self.high, float)
        if self.kind == "uniform":
            return low + (high - low) * u
        out = np.empty(size)
        for i in range(size):  # inverse CDF on [cdf(low), cdf(high)]: exact truncation, one draw each
            if self.std[i] == 0.0:  # a pinned component
                out[i] = self.mean[i]
                continue
            d = statistics.NormalDist(self.mean[i], self.std[i])
            a, b = d.cdf(low[i]), d.cdf(high[i])
            p = min(max(a + (b - a) * u[i], 1e-300), 1.0 - 2.0**-53)
            out[i] = min(max(d.inv_cdf(p), low[i]), high[i])
        return out

    def mass(self):
        """Probability mass of [low, high] (1 for uniform)."""
        if self.kind == "uniform":
            return 1.0
        return min(float(lo <= m <= h) if s == 0 else statistics.NormalDist(m, s).cdf(h) - statistics.NormalDist(m, s).cdf(lo)
                   for m, s, lo, h in zip(self.mean, self.std, self.low, self.high))


@dataclasses.dataclass(frozen=True)
class Dispersion:
    name: str
    kind: str
    distribution: Distribution
    size: int = 1
    apply: str = "set"
    option: str | None = None  #: option, rotation: the Options field (or the user parameter)
    body: int | None = None  #: mass, inertia, com

    def columns(self):
        """The dataset's parameter columns: name, or name_0, name_1, ... for vectors."""
        return [self.name] if self.size == 1 else [f"{self.name}_{i}" for i in range(self.size)]

    def draw(self, case_seed):
        """This dispersion's values for a case (an array of `size`)."""
        rng = np.random.default_rng(np.random.SeedSequence(case_seed, spawn_key=(1, zlib.crc32(self.name.encode()))))
        if self.kind == "rotation":  # axis uniform on the sphere, angle from the distribution
            axis = rng.normal(size=3)
            axis /= np.linalg.norm(axis)
            return axis * self.distribution.sample(rng, 1)[0]
        return self.distribution.sample(rng, self.size)


def draw(dispersions, case_seed):
    """{name: array} of every dispersion's values for a case."""
    return {d.name: d.draw(case_seed) for d in dispersions}


def flatten(dispersions, values):
    """{column: float} of the draws, as the dataset records them."""
    row = {}
    for d in dispersions:
        row.update(zip(d.columns(), (float(v) for v in values[d.name])))
    return row


def _combine(base, value, how):
    base = np.asarray(base, dtype=float)
    out = {"set": value, "scale": base * value, "add": base + value}[how]
    return float(out) if base.ndim == 0 else np.asarray(out, dtype=float).reshape(base.shape)


def dispersed_model(nominal, dispersions, values, end_effector=None):
    """The true model with the mass, inertia and CoM dispersions applied, and the end-effector
    (R, p) on its body (a CoM offset of that body moves p by -d). spart.ModelError if unphysical."""
    import spart

    ee_body, (ee_R, ee_p) = end_effector if end_effector is not None else (None, (None, None))
    ee_p = None if ee_p is None else np.array(ee_p, dtype=float)
    model_dispersions = [d for d in dispersions if d.kind in MODEL_KINDS]
    if not model_dispersions:
        return nominal, (ee_R, ee_p)
    bodies = [nominal.body(i) for i in range(nominal.num_bodies)]
    for d in model_dispersions:
        b, v = bodies[d.body], values[d.name]
        if d.kind == "mass":
            b["mass"] = _combine(b["mass"], v[0], d.apply)
        elif d.kind == "inertia":  # I = tr(S) E - S: positive factors on S's eigenvalues keep I physical
            inertia = np.asarray(b["inertia"], dtype=float)
            S = 0.5 * np.trace(inertia) * np.eye(3) - inertia
            s, V = np.linalg.eigh(S)
            S = V @ np.diag(np.maximum(s, 0.0) * v) @ V.T
            b["inertia"] = np.trace(S) * np.eye(3) - S
        elif d.kind == "com":
            b["p_com"] = np.asarray(b["p_com"], dtype=float) + np.asarray(b["R_com"], dtype=float) @ v
            for child in bodies:
                if child["parent"] == d.body:
                    child["p_joint"] = np.asarray(child["p_joint"], dtype=float) - v
            if d.body == ee_body and ee_p is not None:
                ee_p = ee_p - v
    return spart.Model.from_bodies(nominal.name + "_dispersed", bodies), (ee_R, ee_p)


def nps_options(base, dispersions, values):
    """nps.Options from the fixed options (a dict) and a case's draws, the true model included."""
    import spart
    from spart import nps

    fields = dict(base)
    defaults = nps.Options()
    torque_map = np.array(fields.get("torque_map", np.eye(NUM_JOINTS)), dtype=float)
    for d in dispersions:
        v = values[d.name]
        if d.kind in ("option", "rotation"):
            current = fields.get(d.option, getattr(defaults, d.option))
            fields[d.option] = _combine(current, v if np.ndim(current) else v[0], d.apply)
            if isinstance(fields[d.option], np.ndarray):
                fields[d.option] = tuple(float(x) for x in fields[d.option])
        elif d.kind == "actuator_scale":
            torque_map[np.diag_indices(NUM_JOINTS)] *= v
        elif d.kind == "actuator_misalignment":
            torque_map[~np.eye(NUM_JOINTS, dtype=bool)] += v
    if any(d.kind.startswith("actuator") for d in dispersions) or "torque_map" in fields:
        fields["torque_map"] = torque_map
    nominal = spart.nps_arm()
    model, ee = dispersed_model(nominal, dispersions, values, (4, nominal.end_effector))
    if model is not nominal:
        fields["model"], fields["end_effector"] = model, ee
    return nps.Options(**fields)
