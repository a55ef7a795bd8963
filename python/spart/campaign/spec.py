"""The campaign spec: a TOML file (docs/campaigns.md), read with tomllib and checked whole before
anything runs. Every refusal is a SpecError that names the offending key."""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import json
import math
import pathlib
import tomllib

import numpy as np

from .dispersions import KINDS, MODEL_KINDS, NUM_JOINTS, Dispersion, Distribution

#: the NPS scenario's metrics (nps.run's scalar figures, its wall time aside)
NPS_METRICS = ("path_error_max", "path_error_rms", "orientation_error_max", "pointing_error_after",
               "linear_momentum_drift", "angular_momentum_drift", "peak_torque", "min_determinant",
               "joint_limit_margin", "base_travel", "base_rotation")
#: columns of every row, ahead of the parameters and the metrics
FIXED_COLUMNS = ("case", "seed", "status", "reason", "missed", "wall_seconds")
NPS_NOT_OPTIONS = ("model", "end_effector")  # set by the dispersions, not by scenario.options


class SpecError(ValueError):
    """A spec refused; `key` is the offending key (e.g. "dispersions[2].std")."""

    def __init__(self, key, message):
        super().__init__(f"{key}: {message}")
        self.key = key


@dataclasses.dataclass(frozen=True)
class Requirement:
    metric: str
    max: float | None = None
    min: float | None = None

    def met(self, value):
        return (self.max is None or value <= self.max) and (self.min is None or value >= self.min)

    def __str__(self):
        parts = ([f"<= {self.max:g}"] if self.max is not None else []) + ([f">= {self.min:g}"] if self.min is not None else [])
        return " and ".join(parts) or "(recorded)"


@dataclasses.dataclass(frozen=True)
class Spec:
    """A checked campaign spec (picklable: it ships to the workers)."""

    name: str
    cases: int
    seed: int
    model: dict  #: {"name": builtin} or {"urdf": absolute path}
    scenario: str  #: "nps" or "module:function"
    options: dict  #: fixed scenario options
    dispersions: tuple
    metrics: tuple  #: metric names, in column order
    requirements: tuple  #: Requirement per thresholded metric
    chunk_seconds: float = 1.0
    chunk_size: int | None = None
    retries: int = 3
    path: str | None = None  #: the spec file
    text: str = ""  #: its contents

    @property
    def parameter_columns(self):
        return [c for d in self.dispersions for c in d.columns()]

    @property
    def columns(self):
        return [*FIXED_COLUMNS, *self.parameter_columns, *self.metrics]

    def fingerprint(self):
        """What a resumed campaign must share with the stored one (all but the number of cases)."""
        d = dataclasses.asdict(self)
        for k in ("cases", "path", "text", "chunk_seconds", "chunk_size", "retries"):
            d.pop(k)
        return hashlib.sha256(json.dumps(d, sort_keys=True, default=str).encode()).hexdigest()[:16]

    def with_cases(self, cases):
        return dataclasses.replace(self, cases=int(cases))


# --- type checks -------------------------------------------------------------------------------

def _table(value, key):
    if not isinstance(value, dict):
        raise SpecError(key, f"must be a table, got {type(value).__name__}")
    return value


def _known(table, allowed, key):
    for k in table:
        if k not in allowed:
            raise SpecError(f"{key}.{k}" if key else k, f"unknown key (allowed: {', '.join(sorted(allowed))})")


def _number(value, key, positive=False, nonnegative=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(key, f"must be a number, got {type(value).__name__} {value!r}")
    if not math.isfinite(value) and not (value in (math.inf, -math.inf) and not (positive or nonnegative)):
        raise SpecError(key, f"must be finite, got {value!r}")
    if positive and not value > 0:
        raise SpecError(key, f"must be > 0, got {value!r}")
    if nonnegative and not value >= 0:
        raise SpecError(key, f"must be >= 0, got {value!r}")
    return float(value)


def _integer(value, key, minimum=None):
    if isinstance(value, bool) or not isinstance(value, int):
        raise SpecError(key, f"must be an integer, got {type(value).__name__} {value!r}")
    if minimum is not None and value < minimum:
        raise SpecError(key, f"must be >= {minimum}, got {value}")
    return value


def _string(value, key):
    if not isinstance(value, str) or not value:
        raise SpecError(key, f"must be a non-empty string, got {value!r}")
    return value


def _numbers(value, key, size):
    """A number or a list of `size` numbers -> a tuple of `size` floats."""
    if isinstance(value, list):
        if len(value) != size:
            raise SpecError(key, f"must have {size} values, got {len(value)}")
        return tuple(_number(v, f"{key}[{i}]") for i, v in enumerate(value))
    return (_number(value, key),) * size


# --- sections ----------------------------------------------------------------------------------

def _distribution(t, key, size, support=None):
    kind = t.get("distribution")
    if kind not in ("uniform", "normal"):
        raise SpecError(f"{key}.distribution", f"must be \"uniform\" or \"normal\", got {kind!r}")
    if kind == "uniform":
        for k in ("low", "high"):
            if k not in t:
                raise SpecError(f"{key}.{k}", "missing (a uniform distribution needs low and high)")
        for k in ("mean", "std"):
            if k in t:
                raise SpecError(f"{key}.{k}", "not a uniform distribution's parameter (low, high)")
        low, high = _numbers(t["low"], f"{key}.low", size), _numbers(t["high"], f"{key}.high", size)
        dist = Distribution("uniform", low, high)
    else:
        for k in ("mean", "std"):
            if k not in t:
                raise SpecError(f"{key}.{k}", "missing (a normal distribution needs mean and std)")
        mean, std = _numbers(t["mean"], f"{key}.mean", size), _numbers(t["std"], f"{key}.std", size)
        if any(not s >= 0 for s in std) or not any(s > 0 for s in std):
            raise SpecError(f"{key}.std", f"must be >= 0 and not all 0, got {t['std']!r}")
        low = _numbers(t.get("low", -math.inf), f"{key}.low", size)
        high = _numbers(t.get("high", math.inf), f"{key}.high", size)
        dist = Distribution("normal", low, high, mean, std)
    for i, (lo, hi) in enumerate(zip(dist.low, dist.high)):
        if lo > hi:
            raise SpecError(f"{key}.high", f"must be >= low ({hi!r} < {lo!r}{f' at [{i}]' if size > 1 else ''})")
    if dist.mass() < 1e-9:
        raise SpecError(f"{key}.low", "the truncation [low, high] holds no probability (more than 6 std from the mean)")
    if support is not None:
        bound, why = support
        if any(lo < bound for lo in dist.low):
            raise SpecError(f"{key}.low", f"must be >= {bound:g}: {why}")
    return dist


_DISPERSION_KEYS = {"name", "kind", "distribution", "low", "high", "mean", "std", "apply", "option", "body", "size"}


def _dispersion(t, key, scenario_nps, num_bodies, options):
    from spart import nps

    _known(t, _DISPERSION_KEYS, key)
    name = _string(t.get("name"), f"{key}.name")
    if not name.isidentifier():
        raise SpecError(f"{key}.name", f"must be an identifier (letters, digits, _), got {name!r}")
    kind = t.get("kind")
    if kind not in KINDS:
        raise SpecError(f"{key}.kind", f"unknown kind {kind!r} (one of: {', '.join(KINDS)})")
    apply = t.get("apply", KINDS[kind][0])
    if apply not in KINDS[kind]:
        raise SpecError(f"{key}.apply", f"a {kind} dispersion applies by {' or '.join(KINDS[kind])}, got {apply!r}")
    option = body = None
    if kind in ("option", "rotation"):
        option = t.get("option", name if kind == "option" else "initial_attitude_error")
        _string(option, f"{key}.option")
        if scenario_nps:
            fields = {f.name for f in dataclasses.fields(nps.Options)} - set(NPS_NOT_OPTIONS) - {"torque_map"}
            if option not in fields:
                raise SpecError(f"{key}.option", f"not an nps.Options field: {option!r}")
    elif "option" in t:
        raise SpecError(f"{key}.option", f"not a {kind} dispersion's key")
    if kind in MODEL_KINDS:
        if "body" not in t:
            raise SpecError(f"{key}.body", f"missing (a {kind} dispersion names a body index)")
        body = _integer(t["body"], f"{key}.body", 0)
        if body >= num_bodies:
            raise SpecError(f"{key}.body", f"the model has bodies 0..{num_bodies - 1}, got {body}")
    elif "body" in t:
        raise SpecError(f"{key}.body", f"not a {kind} dispersion's key")
    # the size: fixed by the kind, or the option's default, or given
    size = {"mass": 1, "inertia": 3, "com": 3, "rotation": 1, "actuator_scale": NUM_JOINTS,
            "actuator_misalignment": NUM_JOINTS * (NUM_JOINTS - 1)}.get(kind)
    if kind == "option":
        if scenario_nps:
            default = options.get(option, getattr(nps.Options(), option))
            if isinstance(default, bool) or not isinstance(default, (int, float, tuple, list)):
                raise SpecError(f"{key}.option", f"{option!r} is not a number or a vector")
            size = 1 if isinstance(default, (int, float)) else len(default)
        else:
            size = _integer(t.get("size", 1), f"{key}.size", 1)
    if "size" in t and (scenario_nps or kind != "option") and t["size"] != size:
        raise SpecError(f"{key}.size", f"a {kind} dispersion{f' of {option}' if option else ''} has size {size}, got {t['size']!r}")
    support = {"mass": (0.0, "a mass scale factor must stay positive"),
               "inertia": (0.0, "the principal second moments' factors must stay positive"),
               "actuator_scale": (0.0, "an actuator's scale factor must stay positive")}.get(kind)
    if kind == "mass" and apply != "scale":
        support = None  # checked per case by Model.from_bodies
    if kind == "rotation":
        support = (0.0, "the rotation angle must be >= 0 (the axis is random)")
    if kind == "option" and apply == "scale" and option in _POSITIVE_OPTIONS:
        support = (0.0, f"{option} must stay positive")
    if kind == "option" and apply == "set" and option in _POSITIVE_OPTIONS:
        support = (0.0, f"{option} must be >= 0")
    dist = _distribution(t, key, 1 if kind == "rotation" else size, support)
    return Dispersion(name, kind, dist, 3 if kind == "rotation" else size, apply, option, body)


_POSITIVE_OPTIONS = {"duration", "path_time", "plant_rate", "control_rate", "max_gain", "joint_position_noise",
                     "joint_rate_noise", "base_attitude_noise", "base_rate_noise", "base_position_noise"}


def _requirements(table, scenario_nps):
    metrics, requirements = [], []
    for metric, t in _table(table, "metrics").items():
        key = f"metrics.{metric}"
        if scenario_nps and metric not in NPS_METRICS:
            raise SpecError(key, f"not a metric of the nps scenario (one of: {', '.join(NPS_METRICS)})")
        t = _table(t, key)
        _known(t, {"max", "min"}, key)
        lo = _number(t["min"], f"{key}.min") if "min" in t else None
        hi = _number(t["max"], f"{key}.max") if "max" in t else None
        if lo is not None and hi is not None and not lo <= hi:
            raise SpecError(f"{key}.max", f"must be >= min ({hi} < {lo})")
        metrics.append(metric)
        if lo is not None or hi is not None:
            requirements.append(Requirement(metric, hi, lo))
    return metrics, requirements


def _nps_options(table):
    from spart import nps

    defaults = nps.Options()
    out = {}
    for k, v in _table(table, "scenario.options").items():
        key = f"scenario.options.{k}"
        if k in NPS_NOT_OPTIONS or not hasattr(defaults, k):
            raise SpecError(key, "not an nps.Options field a spec sets (the model comes from [model] and the dispersions)")
        default = getattr(defaults, k)
        if k == "torque_map":
            if not (isinstance(v, list) and len(v) == NUM_JOINTS):
                raise SpecError(key, f"must be a {NUM_JOINTS} x {NUM_JOINTS} list of lists")
            out[k] = np.array([_numbers(row, f"{key}[{i}]", NUM_JOINTS) for i, row in enumerate(v)])
        elif isinstance(default, tuple):
            if not isinstance(v, list):
                raise SpecError(key, f"must be a list of {len(default)} numbers, got {v!r}")
            out[k] = _numbers(v, key, len(default))
        else:
            out[k] = _number(v, key, positive=k in _POSITIVE_OPTIONS and not k.endswith("noise"),
                             nonnegative=k.endswith("noise"))
    return out


def resolve_function(ref, key="scenario.function"):
    """The user's scenario function from "module:function"."""
    module, _, name = ref.partition(":")
    if not module or not name:
        raise SpecError(key, f"must be \"module:function\", got {ref!r}")
    try:
        fn = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        raise SpecError(key, f"cannot import {ref!r}: {e}") from None
    if not callable(fn):
        raise SpecError(key, f"{ref!r} is not callable")
    return fn


def load_model(model):
    import spart

    if "urdf" in model:
        return spart.Model.from_urdf(model["urdf"])
    return getattr(spart, model["name"])()


def parse(data, path=None, text=""):
    """A Spec from the TOML's dict; SpecError (with the key) when anything is wrong."""
    import spart

    _known(data, {"campaign", "model", "scenario", "dispersions", "metrics"}, "")
    c = _table(data.get("campaign", {}), "campaign")
    _known(c, {"name", "cases", "seed", "chunk_seconds", "chunk_size", "retries"}, "campaign")
    for k in ("cases", "seed"):
        if k not in c:
            raise SpecError(f"campaign.{k}", "missing")
    name = _string(c.get("name", "campaign"), "campaign.name")
    cases = _integer(c["cases"], "campaign.cases", 1)
    seed = _integer(c["seed"], "campaign.seed", 0)
    chunk_seconds = _number(c.get("chunk_seconds", 1.0), "campaign.chunk_seconds", positive=True)
    chunk_size = _integer(c["chunk_size"], "campaign.chunk_size", 1) if "chunk_size" in c else None
    retries = _integer(c.get("retries", 3), "campaign.retries", 0)

    s = _table(data.get("scenario", {}), "scenario")
    _known(s, {"type", "function", "options"}, "scenario")
    if "type" in s and "function" in s:
        raise SpecError("scenario.function", "give either scenario.type or scenario.function")
    if "function" in s:
        scenario = _string(s["function"], "scenario.function")
        resolve_function(scenario)
    else:
        scenario = s.get("type", "nps")
        if scenario != "nps":
            raise SpecError("scenario.type", f"the only built-in scenario is \"nps\", got {scenario!r}")
    nps_ = scenario == "nps"

    m = _table(data.get("model", {"name": "nps_arm"}), "model")
    _known(m, {"name", "urdf"}, "model")
    if ("name" in m) == ("urdf" in m):
        raise SpecError("model.name", "give exactly one of model.name (a built-in, e.g. \"nps_arm\") or model.urdf")
    if "urdf" in m:
        urdf = pathlib.Path(_string(m["urdf"], "model.urdf"))
        if path is not None and not urdf.is_absolute():
            urdf = pathlib.Path(path).resolve().parent / urdf
        model = {"urdf": str(urdf)}
    else:
        model = {"name": _string(m["name"], "model.name")}
        if not callable(getattr(spart, model["name"], None)) or model["name"][0].isupper():
            raise SpecError("model.name", f"not a built-in model of spart: {model['name']!r}")
    if nps_ and model != {"name": "nps_arm"}:
        raise SpecError("model.name", "the nps scenario runs the NPS arm (model.name = \"nps_arm\")")
    try:
        num_bodies = load_model(model).num_bodies
    except spart.ModelError as e:
        raise SpecError("model.urdf", str(e)) from None

    options = _nps_options(s.get("options", {})) if nps_ else dict(_table(s.get("options", {}), "scenario.options"))

    raw = data.get("dispersions", [])
    if not isinstance(raw, list):
        raise SpecError("dispersions", "must be an array of tables ([[dispersions]])")
    dispersions, targets = [], {}
    for i, t in enumerate(raw):
        d = _dispersion(_table(t, f"dispersions[{i}]"), f"dispersions[{i}]", nps_, num_bodies, options)
        target = (d.kind, d.body) if d.kind in MODEL_KINDS else (("option", d.option) if d.option else (d.kind,))
        for other, key in ((d.name, "name"), (target, "target")):
            if other in targets:
                raise SpecError(f"dispersions[{i}].{'name' if key == 'name' else 'kind'}",
                                f"{other!r} is already dispersed by dispersions[{targets[other]}]")
            targets[other] = i
        dispersions.append(d)

    if "metrics" in data:
        metrics, requirements = _requirements(data["metrics"], nps_)
    elif nps_:
        metrics, requirements = list(NPS_METRICS), []
    else:
        raise SpecError("metrics", "a function scenario lists its metrics ([metrics] name = {max = ...} or {})")
    seen = set(FIXED_COLUMNS)
    for col in [c for d in dispersions for c in d.columns()] + metrics:
        if col in seen:
            raise SpecError("metrics" if col in metrics else "dispersions",
                            f"column {col!r} is taken (a fixed column, a parameter or a metric)")
        seen.add(col)
    return Spec(name, cases, seed, model, scenario, options, tuple(dispersions), tuple(metrics), tuple(requirements),
                chunk_seconds, chunk_size, retries, None if path is None else str(path), text)


def load(path):
    """Read and check a spec file."""
    text = pathlib.Path(path).read_text()
    return loads(text, path)


def loads(text, path=None):
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError("(toml)", str(e)) from None
    return parse(data, path, text)
