"""Spinal parameter sets: the 27 optimized spinal parameters and the constants of the cord.

    p = SpinalParameters.load()                 # the shipped set (config/spinal_reference.yaml)
    p = SpinalParameters.load("my_set.yaml")    # or a file
    p["cl_gain_VAS"]                            # named access
    vec = p.to_vector()                         # the optimizer's flat vector, order SpinalParameters.names
    q = p.from_vector(vec)                      # back; exact round trip
    lower, upper = p.bounds()

The layout of the vector is declared once, by the modules that use the parameters (each module's
PARAMETERS tuple); it equals the order of assign_parameters.m indices 1..27 (MODEL_REFERENCE 4.4).
A parameter file carries value, unit, bounds and meaning of each parameter; the loader checks it
against this layout.
"""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass

import numpy as np
import yaml

from flexgait_common.files import parameter_file

from . import compliant_hip, compliant_leg, integration, knee_overextension, lateral_balance

DEFAULT_SET = "reference"

# (group, names): the optimizer's vector is their concatenation, in this order
GROUPS = (
    ("basis_stim", integration.PARAMETERS),                          # 1-11
    ("compliant_leg", compliant_leg.PARAMETERS),                     # 12-14
    ("compliant_leg_lateral", compliant_leg.LATERAL_PARAMETERS),     # 15
    ("knee_overextension", knee_overextension.PARAMETERS),           # 16-21
    ("compliant_hip", compliant_hip.PARAMETERS),                     # 22-23
    ("lateral_balance", lateral_balance.PARAMETERS),                 # 24-27
)
NAMES: tuple[str, ...] = tuple(n for _, names in GROUPS for n in names)
GROUP_OFFSET: dict[str, int] = {}
_off = 0
for _g, _names in GROUPS:
    GROUP_OFFSET[_g] = _off
    _off += len(_names)
del _off, _g, _names

_PARAMETER_KEYS = ("index", "name", "value", "unit", "lower", "upper", "meaning")


class SpinalParameterError(ValueError):
    """A spinal parameter file is missing, unreadable or has a wrong entry."""


def parameter_set_path(name_or_path: str | pathlib.Path = DEFAULT_SET) -> pathlib.Path:
    """Resolve a set name (``reference`` -> config/spinal_reference.yaml) or a path to a file."""
    return parameter_file(name_or_path, "flexgait_spinal", "config", prefix="spinal_", error=SpinalParameterError,
                          file_kind="spinal parameter file", set_kind="spinal parameter set")


def _number(value, where: str, *, positive: bool = False, nonneg: bool = False) -> float:
    if isinstance(value, bool):
        raise SpinalParameterError(f"{where}: expected a number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise SpinalParameterError(f"{where}: expected a number, got {value!r}") from None
    if not math.isfinite(v):
        raise SpinalParameterError(f"{where}: expected a finite number, got {value!r}")
    if positive and v <= 0.0:
        raise SpinalParameterError(f"{where}: expected a number > 0, got {value!r}")
    if nonneg and v < 0.0:
        raise SpinalParameterError(f"{where}: expected a number >= 0, got {value!r}")
    return v


def _mapping(d, key: str, where: str) -> dict:
    if key not in d:
        raise SpinalParameterError(f"{where}: missing section '{key}'")
    if not isinstance(d[key], dict):
        raise SpinalParameterError(f"{where}: section '{key}' must be a mapping, got {type(d[key]).__name__}")
    return d[key]


def _key(d: dict, key: str, where: str):
    if key not in d:
        raise SpinalParameterError(f"{where}: missing key '{key}'")
    return d[key]


def _interval(value, where: str) -> tuple[float, float]:
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise SpinalParameterError(f"{where}: expected [lower, upper], got {value!r}")
    lo, hi = _number(value[0], f"{where}[0]"), _number(value[1], f"{where}[1]")
    if not lo < hi:
        raise SpinalParameterError(f"{where}: expected lower < upper, got {value!r}")
    return lo, hi


@dataclass(frozen=True)
class ParameterSpec:
    """What a parameter file says about one parameter besides its value."""

    index: int
    name: str
    unit: str
    lower: float
    upper: float
    meaning: str


@dataclass(frozen=True)
class SpinalConstants:
    """The cord's fixed (not optimized) constants from the parameter file."""

    K_l_per_m: float                      # stretch-reflex length gain [1/m]
    K_v_s_per_m: float                    # stretch-reflex velocity gain [s/m]
    h: float                              # resting level (paper form only)
    torque_to_force_m: float              # F_s = leg torque / this [m]
    stretch_filter_time_constant_s: float
    fmch_hip_angle_filter_time_constant_s: float
    leg_load_filter_time_constant_s: float
    trunk_roll_rate_filter_time_constant_s: float
    stance_module_clip: tuple[float, float]
    output_clip: tuple[float, float]


def _parse_constants(raw: dict, where: str) -> SpinalConstants:
    sr = _mapping(raw, "stretch_reflex", where)
    ll = _mapping(raw, "leg_load", where)
    of = _mapping(raw, "original_form", where)
    w_sr, w_ll, w_of = f"{where}: stretch_reflex", f"{where}: leg_load", f"{where}: original_form"
    tc = {}
    for k in ("stretch_filter_time_constant_s", "fmch_hip_angle_filter_time_constant_s",
              "leg_load_filter_time_constant_s", "trunk_roll_rate_filter_time_constant_s"):
        tc[k] = _number(_key(of, k, w_of), f"{w_of}.{k}", positive=True)
    out_clip = _interval(_key(of, "output_clip", w_of), f"{w_of}.output_clip")
    if out_clip[0] < 0.0:
        raise SpinalParameterError(f"{w_of}.output_clip: a stimulation cannot be negative, got {list(out_clip)}")
    return SpinalConstants(
        K_l_per_m=_number(_key(sr, "K_l_per_m", w_sr), f"{w_sr}.K_l_per_m", positive=True),
        K_v_s_per_m=_number(_key(sr, "K_v_s_per_m", w_sr), f"{w_sr}.K_v_s_per_m", nonneg=True),
        h=_number(_key(sr, "h", w_sr), f"{w_sr}.h"),
        torque_to_force_m=_number(_key(ll, "torque_to_force_m", w_ll), f"{w_ll}.torque_to_force_m", positive=True),
        stance_module_clip=_interval(_key(of, "stance_module_clip", w_of), f"{w_of}.stance_module_clip"),
        output_clip=out_clip, **tc)


def _parse_parameters(raw: dict, where: str) -> tuple[np.ndarray, tuple[ParameterSpec, ...]]:
    entries = raw.get("parameters")
    if not isinstance(entries, list):
        raise SpinalParameterError(f"{where}: 'parameters' must be a list of {len(NAMES)} entries "
                                   f"({', '.join(_PARAMETER_KEYS)})")
    by_name = {}
    for i, e in enumerate(entries):
        w = f"{where}: parameters[{i}]"
        if not isinstance(e, dict):
            raise SpinalParameterError(f"{w}: expected a mapping with keys {', '.join(_PARAMETER_KEYS)}")
        name = _key(e, "name", w)
        if name not in NAMES:
            raise SpinalParameterError(f"{w}: unknown parameter '{name}'; allowed: {', '.join(NAMES)}")
        if name in by_name:
            raise SpinalParameterError(f"{w}: parameter '{name}' appears twice")
        extra = sorted(set(e) - set(_PARAMETER_KEYS))
        if extra:
            raise SpinalParameterError(f"{w} ({name}): unknown keys {extra}; allowed: {', '.join(_PARAMETER_KEYS)}")
        by_name[name] = e
    missing = [n for n in NAMES if n not in by_name]
    if missing:
        raise SpinalParameterError(f"{where}: missing parameters {missing}")
    values = np.empty(len(NAMES))
    specs = []
    for k, name in enumerate(NAMES):
        e = by_name[name]
        w = f"{where}: parameter {name}"
        index = _key(e, "index", w)
        if isinstance(index, bool) or not isinstance(index, int) or index != k + 1:
            raise SpinalParameterError(f"{w}.index: expected {k + 1} (its position in the layout), got {index!r}")
        v = _number(_key(e, "value", w), f"{w}.value")
        lo = _number(_key(e, "lower", w), f"{w}.lower")
        hi = _number(_key(e, "upper", w), f"{w}.upper")
        if not lo < hi:
            raise SpinalParameterError(f"{w}: expected lower < upper, got lower={lo!r}, upper={hi!r}")
        if not lo <= v <= hi:
            raise SpinalParameterError(f"{w}.value: {v!r} lies outside its bounds [{lo!r}, {hi!r}]")
        values[k] = v
        specs.append(ParameterSpec(index=k + 1, name=name, unit=str(_key(e, "unit", w)), lower=lo, upper=hi,
                                   meaning=str(_key(e, "meaning", w))))
    return values, tuple(specs)


class SpinalParameters:
    """A named spinal parameter set: the 27 values (layout ``names``) plus the cord's constants."""

    names: tuple[str, ...] = NAMES

    def __init__(self, values, specs: tuple[ParameterSpec, ...], constants: SpinalConstants, *,
                 name: str = "", path: pathlib.Path | None = None):
        v = np.array(values, dtype=np.float64).reshape(-1)
        if v.shape != (len(NAMES),):
            raise SpinalParameterError(f"expected {len(NAMES)} spinal parameter values ({NAMES[0]} .. {NAMES[-1]}), "
                                       f"got {v.size}")
        bad = [NAMES[i] for i in np.flatnonzero(~np.isfinite(v))]
        if bad:
            raise SpinalParameterError(f"spinal parameters must be finite; not finite: {', '.join(bad)}")
        self._values = v
        self._values.flags.writeable = False
        self.specs = specs
        self.constants = constants
        self.name = name
        self.path = path

    # ---------------------------------------------------------------- loading and saving
    @classmethod
    def load(cls, name_or_path: str | pathlib.Path = DEFAULT_SET) -> "SpinalParameters":
        """Load and validate a parameter set by name (``reference``) or path."""
        path = parameter_set_path(name_or_path)
        try:
            raw = yaml.safe_load(path.read_text())
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            raise SpinalParameterError(f"cannot read spinal parameter file {path}: {exc}") from exc
        if not isinstance(raw, dict):
            raise SpinalParameterError(f"{path}: expected a mapping at the top level "
                                       f"(keys name, parameters, stretch_reflex, leg_load, original_form)")
        where = str(path)
        values, specs = _parse_parameters(raw, where)
        return cls(values, specs, _parse_constants(raw, where), name=str(raw.get("name", path.stem)), path=path)

    def to_dict(self) -> dict:
        """The parameter-file mapping of this set (what ``save`` writes)."""
        c = self.constants
        return {
            "name": self.name, "version": 1,
            "parameters": [{"index": s.index, "name": s.name, "value": float(self._values[k]), "unit": s.unit,
                            "lower": s.lower, "upper": s.upper, "meaning": s.meaning}
                           for k, s in enumerate(self.specs)],
            "stretch_reflex": {"K_l_per_m": c.K_l_per_m, "K_v_s_per_m": c.K_v_s_per_m, "h": c.h},
            "leg_load": {"torque_to_force_m": c.torque_to_force_m},
            "original_form": {
                "stretch_filter_time_constant_s": c.stretch_filter_time_constant_s,
                "fmch_hip_angle_filter_time_constant_s": c.fmch_hip_angle_filter_time_constant_s,
                "leg_load_filter_time_constant_s": c.leg_load_filter_time_constant_s,
                "trunk_roll_rate_filter_time_constant_s": c.trunk_roll_rate_filter_time_constant_s,
                "stance_module_clip": list(c.stance_module_clip), "output_clip": list(c.output_clip)},
        }

    def save(self, path: str | pathlib.Path) -> pathlib.Path:
        """Write this set as a parameter file (floats in shortest round-trip form: reloads exactly)."""
        p = pathlib.Path(path)
        p.write_text(yaml.safe_dump(self.to_dict(), sort_keys=False, width=120))
        return p

    # ---------------------------------------------------------------- the optimizer's view
    def to_vector(self) -> np.ndarray:
        """The 27 values as a new float64 array, in the order of ``names``."""
        return self._values.copy()

    def from_vector(self, vec) -> "SpinalParameters":
        """A new set with this one's specs and constants and the values ``vec`` (order ``names``).

        Bounds are the optimizer's search box and are not enforced here; values must be finite.
        """
        return SpinalParameters(vec, self.specs, self.constants, name=self.name, path=self.path)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) arrays of the search box, order ``names``."""
        return (np.array([s.lower for s in self.specs]), np.array([s.upper for s in self.specs]))

    # ---------------------------------------------------------------- named access
    def __getitem__(self, name: str) -> float:
        try:
            return float(self._values[NAMES.index(name)])
        except ValueError:
            raise KeyError(f"unknown spinal parameter '{name}'; known: {', '.join(NAMES)}") from None

    def replace(self, **values: float) -> "SpinalParameters":
        """A copy with some parameters changed by name, e.g. ``p.replace(cl_gain_VAS=0.0)``."""
        v = self.to_vector()
        for k, x in values.items():
            if k not in NAMES:
                raise KeyError(f"unknown spinal parameter '{k}'; known: {', '.join(NAMES)}")
            v[NAMES.index(k)] = x
        return self.from_vector(v)

    def group(self, group: str) -> np.ndarray:
        """The values of one group of ``GROUPS`` (e.g. ``'compliant_leg'``)."""
        for g, names in GROUPS:
            if g == group:
                off = GROUP_OFFSET[g]
                return self._values[off:off + len(names)].copy()
        raise KeyError(f"unknown parameter group '{group}'; known: {', '.join(g for g, _ in GROUPS)}")

    def as_dict(self) -> dict[str, float]:
        return {n: float(v) for n, v in zip(NAMES, self._values)}

    def __eq__(self, other) -> bool:
        if not isinstance(other, SpinalParameters):
            return NotImplemented
        return (np.array_equal(self._values, other.to_vector()) and self.constants == other.constants
                and self.specs == other.specs)

    def __repr__(self) -> str:
        return f"SpinalParameters({self.name!r}, {len(NAMES)} values)"
