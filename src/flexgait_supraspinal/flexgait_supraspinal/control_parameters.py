"""The eight high-level control parameters of the model, plus the initial speed.

Paper section 3 and MODEL_REFERENCE sections 4.4 and 5.2. The field names and order are those
of ``flexgait_msgs/ControlParameters.msg``. Angles keep the original model's *raw* convention
(section 5.2), so library files and published parameter vectors carry over unchanged:

* ``*_hip_target_rad`` = desired world thigh flexion angle (positive forward) + pi,
* ``*_knee_target_rad`` = internal knee target + pi, clipped to [0, pi] after subtracting pi
  (2 pi = straight knee),
* ``swing_ankle_target_rad`` = ankle target + pi (one value for early and late swing),
* ``stance_hip_reference_rad`` (theta0) is an internal (Geyer) hip angle: pi = straight,
  larger = extended.

:func:`ControlParameters.swing_targets` turns the raw values into the targets the planner uses.

Three other layouts are converted here:

* the library's 10 columns ``v_init, stepDur, propulsion, theta0, Target13_hip, Target13_knee,
  Target13_ankle, Target02_hip, Target02_knee, Target02_ankle`` (``AssignDataset_*.m``; the
  ankle appears twice and both entries must be equal);
* the original 45-entry parameter vector of ``assign_parameters.m`` (entries p36..p44;
  ``v_init`` is not part of it);
* dicts and JSON keyed by the field names.

Every :class:`ControlParameters` is validated when it is built. Each field has a declared
allowed range (:data:`FIELDS`, with the reason for each range); a value that is not a finite
number or lies outside its range raises :class:`ControlParameterError` naming the field, the
value and the range. The supraspinal planner uses the same check to reject a gait command.
"""
from __future__ import annotations

import dataclasses
import functools
import json
import math
from dataclasses import dataclass
from importlib import resources
from typing import Any, Mapping

import numpy as np

PI = math.pi


class GaitRequestError(ValueError):
    """A gait request (control parameters or a target gait) was refused.

    ``field`` names the offending field (a ControlParameters.msg or GaitCommand.msg field name,
    or several joined by ", "), ``reason`` says what was wrong and what is allowed; both go
    into GaitCommandStatus.
    """

    def __init__(self, field: str, reason: str):
        super().__init__(reason)
        self.field = field
        self.reason = reason


class ControlParameterError(GaitRequestError):
    """A control-parameter value is not a finite number in its allowed range, or a vector or
    dict does not have the expected layout."""


@dataclass(frozen=True)
class FieldSpec:
    """Declaration of one control-parameter field: where it lives in the other layouts, its
    unit, and its allowed closed range [low, high] with the reason for that range."""

    name: str
    library_columns: tuple[str, ...]
    parameter_indices: tuple[int, ...]  # 1-based, as in assign_parameters.m; () = not in it
    unit: str
    low: float
    high: float
    meaning: str
    range_reason: str

    def allowed(self) -> str:
        """The allowed range as text, e.g. "[0.2, 1.5] s"."""
        return f"[{_fmt(self.low)}, {_fmt(self.high)}] {self.unit}"


def format_value(x: float, *bounds: float) -> str:
    """A value for a message: six significant digits (``%g``), unless that text would land on
    the other side of (or on) one of ``bounds`` than the value does; then the shortest exact
    text, so that a value just past a bound never prints as the bound (300.0001 as "300")."""
    try:
        v = float(x)
    except (TypeError, ValueError):
        return repr(x)
    short = f"{v:g}"
    r = float(short)
    if r == v or all((v < b) == (r < b) and (v > b) == (r > b) for b in bounds):
        return short
    return repr(v)


def _fmt(x: float) -> str:
    """Print a range bound, naming the multiples of pi/2 that most angle bounds are."""
    for k, text in ((1, "pi/2"), (2, "pi"), (3, "3pi/2"), (4, "2pi"), (5, "5pi/2")):
        if x == k * PI / 2:
            return f"{text} = {x:.4f}"
    return f"{x:g}"


# A raw swing target's allowed range is that of its joint, the same in early and late swing:
# (low, high, why; each field adds the range its library columns span)
_SWING_TARGET_RANGES = {
    "hip": (0.0, 2 * PI, "thigh flexion raw - pi in [-pi, pi] covers every thigh direction once"),
    "knee": (PI / 2, 5 * PI / 2, "the clip makes [pi, 2pi] the effective range; pi/2 either side holds "
             "clipped library values and overshoot"),
    "ankle": (0.0, 2 * PI, "raw - pi in [-pi, pi], one full turn"),
}


def _swing_target(name: str, columns: tuple[str, ...], indices: tuple[int, ...], joint: str, meaning: str,
                  library: str) -> FieldSpec:
    """The FieldSpec of a raw swing target of ``joint`` (a key of _SWING_TARGET_RANGES), in rad
    and in that joint's allowed range; ``library``: the range its library columns span."""
    low, high, why = _SWING_TARGET_RANGES[joint]
    return FieldSpec(name, columns, indices, "rad", low, high, meaning, f"{why}; library {library}")


# Ranges: physically meaningful limits of each quantity, wide enough to hold every row of the
# original library (MODEL_REFERENCE 7.1 gives its column ranges) with margin, so that an
# interpolation inside the library never trips them, while catching wrong units and conventions
# (degrees, internal instead of raw angles off by pi, a missing sign).
FIELDS: tuple[FieldSpec, ...] = (
    FieldSpec("initial_speed_m_s", ("v_init",), (), "m/s", 0.0, 3.0,
              "v_init, forward speed the initial push establishes (used at t = 0 only)",
              "0 = no push; above ~3 m/s a human runs; library 1.08-1.61"),
    FieldSpec("swing_duration_s", ("stepDur",), (44,), "s", 0.2, 1.5,
              "T_sw, total planned swing time (early swing lasts 0.6 T_sw)",
              "the planned late swing 0.4 T_sw must outlast the 30 ms min-jerk freeze with margin "
              "(0.08 s at 0.2 s); 1.5 s is far slower than any walking swing; library 0.50-0.77"),
    FieldSpec("propulsion_m_s2", ("propulsion",), (43,), "m/s^2", -2.0, 5.0,
              "a_x, desired forward trunk acceleration during stance",
              "about 0.2 g of braking to 0.5 g of push; negative values are allowed because the "
              "library holds rows with a_x = 0 that interpolation can overshoot; library 0-1.48"),
    FieldSpec("stance_hip_reference_rad", ("theta0",), (42,), "rad", PI / 2, 3 * PI / 2,
              "theta0, stance hip reference of the FMCH reflex (internal hip angle)",
              "internal hip angle between 90 deg flexion and 90 deg extension; library 2.70-3.02"),
    _swing_target("late_swing_hip_target_rad", ("Target13_hip",), (39,), "hip",
                  "Target13 hip, raw (world thigh flexion + pi) at the end of late swing", "1.79-3.28"),
    _swing_target("late_swing_knee_target_rad", ("Target13_knee",), (40,), "knee",
                  "Target13 knee, raw (clip(raw - pi, 0, pi) = internal knee; 2 pi = straight)", "6.2815-6.2832"),
    _swing_target("swing_ankle_target_rad", ("Target13_ankle", "Target02_ankle"), (38, 41), "ankle",
                  "Target ankle, raw (ankle target + pi), the same for early and late swing", "1.99-3.14"),
    _swing_target("early_swing_hip_target_rad", ("Target02_hip",), (36,), "hip",
                  "Target02 hip, raw (world thigh flexion + pi) at the end of early swing", "4.02-4.75"),
    _swing_target("early_swing_knee_target_rad", ("Target02_knee",), (37,), "knee",
                  "Target02 knee, raw (clip(raw - pi, 0, pi) = internal knee)", "2.78-4.80"),
)

FIELD_NAMES: tuple[str, ...] = tuple(f.name for f in FIELDS)
_SPEC = {f.name: f for f in FIELDS}

# The library's column order [R:AssignDataset_*.m, MODEL_REFERENCE 7.1].
LIBRARY_PARAMETER_COLUMNS: tuple[str, ...] = (
    "v_init", "stepDur", "propulsion", "theta0",
    "Target13_hip", "Target13_knee", "Target13_ankle",
    "Target02_hip", "Target02_knee", "Target02_ankle",
)
_FIELD_OF_COLUMN = {col: f.name for f in FIELDS for col in f.library_columns}

# Length of the original parameter vector of assign_parameters.m.
PARAMETER_VECTOR_LENGTH = 45

# Two raw ankle entries count as "equal" within this (rad): far below any meaningful angle
# difference, far above the rounding of a CSV or JSON round trip.
ANKLE_EQUALITY_TOL_RAD = 1e-9

# Names the shipped reference_parameters.json gives the entries this module reads, checked on
# load so that a reordered file cannot silently shift a parameter.
_REFERENCE_NAMES = {
    36: "target_early_hip_raw", 37: "target_early_knee_raw", 38: "target_early_ankle_raw",
    39: "target_late_hip_raw", 40: "target_late_knee_raw", 41: "target_late_ankle_raw",
    42: "theta0", 43: "propulsion", 44: "stepDur",
}


def check_value(name: str, value: Any) -> float:
    """Return ``value`` as a float if it is a finite number inside the allowed range of field
    ``name`` (see :data:`FIELDS`); raise :class:`ControlParameterError` otherwise."""
    spec = _SPEC.get(name)
    if spec is None:
        raise ControlParameterError(name, f"unknown control parameter '{name}'; known: {', '.join(FIELD_NAMES)}")
    if isinstance(value, bool):
        raise ControlParameterError(name, f"{name} = {value!r} is not a number: allowed {spec.allowed()}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ControlParameterError(name, f"{name} = {value!r} is not a number: allowed {spec.allowed()}") from None
    if not math.isfinite(v):
        raise ControlParameterError(name, f"{name} = {v} is not a finite number: allowed {spec.allowed()}")
    if not spec.low <= v <= spec.high:
        raise ControlParameterError(name, f"{name} = {format_value(v, spec.low, spec.high)} {spec.unit} is out of range: allowed {spec.allowed()} "
                                          f"({spec.range_reason})")
    return v


@dataclass(frozen=True)
class SwingTargets:
    """Swing-leg targets of one phase in the planner's conventions (MODEL_REFERENCE 5.2)."""

    thigh_flexion_world_rad: float  # swh: world thigh flexion, positive forward
    knee_internal_rad: float  # swk: internal knee angle, pi = straight
    ankle_rad: float  # swa = raw - pi


@dataclass(frozen=True)
class ControlParameters:
    """One control-parameter set: T_sw, a_x, theta0, the swing targets (raw), and v_init.

    Built instances are always valid (every field finite and in range, see :data:`FIELDS`).
    """

    initial_speed_m_s: float
    swing_duration_s: float
    propulsion_m_s2: float
    stance_hip_reference_rad: float
    late_swing_hip_target_rad: float
    late_swing_knee_target_rad: float
    swing_ankle_target_rad: float
    early_swing_hip_target_rad: float
    early_swing_knee_target_rad: float

    def __post_init__(self):
        for name in FIELD_NAMES:
            object.__setattr__(self, name, check_value(name, getattr(self, name)))

    # --- conventions -------------------------------------------------------------------------
    def swing_targets(self, phase: str) -> SwingTargets:
        """Raw targets of ``phase`` ("early" or "late") to planner targets (MODEL_REFERENCE 5.2):
        swh = hip_raw - pi, swk = clip(knee_raw - pi, 0, pi), swa = ankle_raw - pi."""
        if phase == "early":
            hip, knee = self.early_swing_hip_target_rad, self.early_swing_knee_target_rad
        elif phase == "late":
            hip, knee = self.late_swing_hip_target_rad, self.late_swing_knee_target_rad
        else:
            raise ValueError(f"swing_targets: phase must be 'early' or 'late', got {phase!r}")
        return SwingTargets(hip - PI, min(max(knee - PI, 0.0), PI), self.swing_ankle_target_rad - PI)

    # --- other layouts -----------------------------------------------------------------------
    def to_library_vector(self) -> np.ndarray:
        """The 10 library columns, in :data:`LIBRARY_PARAMETER_COLUMNS` order (ankle twice)."""
        return np.array([getattr(self, _FIELD_OF_COLUMN[c]) for c in LIBRARY_PARAMETER_COLUMNS])

    @classmethod
    def from_library_vector(cls, vector) -> "ControlParameters":
        """Inverse of :meth:`to_library_vector`; the two ankle columns must agree within
        :data:`ANKLE_EQUALITY_TOL_RAD`."""
        v = _as_vector(vector, len(LIBRARY_PARAMETER_COLUMNS), "library parameter vector",
                       "the columns " + ", ".join(LIBRARY_PARAMETER_COLUMNS))
        i13, i02 = LIBRARY_PARAMETER_COLUMNS.index("Target13_ankle"), LIBRARY_PARAMETER_COLUMNS.index("Target02_ankle")
        _check_ankles(v[i13], v[i02], "Target13_ankle", "Target02_ankle")
        return cls(**{_FIELD_OF_COLUMN[c]: v[i] for i, c in enumerate(LIBRARY_PARAMETER_COLUMNS)})

    def to_parameter_vector(self, base=None) -> np.ndarray:
        """The original 45-entry vector of ``assign_parameters.m`` with p36..p44 set from this
        set (p38 = p41 = ankle). Position ``i - 1`` holds p_i. The other entries come from
        ``base`` (default: the reference vector, :func:`reference_parameter_vector`);
        ``initial_speed_m_s`` is not part of the vector."""
        vec = reference_parameter_vector() if base is None else _as_vector(
            base, PARAMETER_VECTOR_LENGTH, "base parameter vector", "p1..p45 of assign_parameters.m").copy()
        for f in FIELDS:
            for index in f.parameter_indices:
                vec[index - 1] = getattr(self, f.name)
        return vec

    @classmethod
    def from_parameter_vector(cls, vector, initial_speed_m_s: float | None = None) -> "ControlParameters":
        """Read p36..p44 of a 45-entry ``assign_parameters.m`` vector (position i - 1 holds p_i);
        p38 and p41 must agree. The vector has no v_init: give it, or get the reference 1.25 m/s."""
        v = _as_vector(vector, PARAMETER_VECTOR_LENGTH, "parameter vector", "p1..p45 of assign_parameters.m")
        _check_ankles(v[37], v[40], "p38 (early ankle)", "p41 (late ankle)")
        values = {f.name: v[f.parameter_indices[0] - 1] for f in FIELDS if f.parameter_indices}
        values["initial_speed_m_s"] = (_reference_data()["v_init"] if initial_speed_m_s is None
                                       else initial_speed_m_s)
        return cls(**values)

    def to_dict(self) -> dict[str, float]:
        """Field name -> value, in field order."""
        return {name: getattr(self, name) for name in FIELD_NAMES}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> "ControlParameters":
        """Build from a mapping holding exactly the field names."""
        if not isinstance(d, Mapping):
            raise ControlParameterError("parameters", f"expected a mapping of the fields {', '.join(FIELD_NAMES)}, "
                                                      f"got {type(d).__name__}")
        missing = [n for n in FIELD_NAMES if n not in d]
        unknown = [k for k in d if k not in _SPEC]
        if missing or unknown:
            parts = []
            if missing:
                parts.append("missing " + ", ".join(missing))
            if unknown:
                parts.append("unknown " + ", ".join(map(str, unknown)))
            raise ControlParameterError(", ".join(map(str, missing + unknown)),
                                        f"control parameters: {'; '.join(parts)}; expected exactly {', '.join(FIELD_NAMES)}")
        return cls(**{n: d[n] for n in FIELD_NAMES})

    def to_json(self, **kwargs) -> str:
        """JSON object of :meth:`to_dict` (floats printed so that they read back exactly)."""
        return json.dumps(self.to_dict(), **kwargs)

    @classmethod
    def from_json(cls, text: str) -> "ControlParameters":
        """Inverse of :meth:`to_json` (a JSON object holding exactly the field names)."""
        try:
            d = json.loads(text)
        except json.JSONDecodeError as e:
            raise ControlParameterError("parameters", f"control parameters: not valid JSON ({e})") from None
        return cls.from_dict(d)

    @classmethod
    def from_msg(cls, msg) -> "ControlParameters":
        """From anything with the ControlParameters.msg attributes (a message; rclpy not needed)."""
        return cls(**{n: getattr(msg, n) for n in FIELD_NAMES})

    def fill_msg(self, msg):
        """Write the fields into a ControlParameters message instance and return it."""
        for n in FIELD_NAMES:
            setattr(msg, n, getattr(self, n))
        return msg

    def replace(self, **changes) -> "ControlParameters":
        """A copy with some fields changed (validated like any new set)."""
        unknown = [k for k in changes if k not in _SPEC]
        if unknown:
            raise ControlParameterError(", ".join(unknown), f"unknown control parameter(s) {', '.join(unknown)}; "
                                                            f"known: {', '.join(FIELD_NAMES)}")
        return dataclasses.replace(self, **changes)

    @classmethod
    def reference_default(cls) -> "ControlParameters":
        """The repo's working gait: p36..p44 of ``assign_parameters.m`` and v_init = 1.25 m/s
        (MODEL_REFERENCE 11), from the shipped ``data/reference_parameters.json``."""
        return cls.from_parameter_vector(reference_parameter_vector(), _reference_data()["v_init"])


def _as_vector(vector, n: int, what: str, layout: str) -> np.ndarray:
    try:
        v = np.asarray(vector, dtype=float)
    except (TypeError, ValueError):
        raise ControlParameterError(what, f"{what}: expected {n} numbers ({layout}), got {vector!r}") from None
    if v.shape != (n,):
        raise ControlParameterError(what, f"{what}: expected {n} numbers ({layout}), got shape {v.shape}")
    return v


def _check_ankles(a: float, b: float, name_a: str, name_b: str) -> None:
    # each entry must be a valid ankle value on its own first, or a NaN in the second entry
    # would read as a mere mismatch (or vanish, since only one value is kept)
    a, b = check_value("swing_ankle_target_rad", a), check_value("swing_ankle_target_rad", b)
    if not abs(a - b) <= ANKLE_EQUALITY_TOL_RAD:
        raise ControlParameterError("swing_ankle_target_rad",
                                    f"{name_a} = {a!r} and {name_b} = {b!r} differ: the model has one swing ankle "
                                    f"target, so both must be equal (within {ANKLE_EQUALITY_TOL_RAD:g} rad)")


@functools.lru_cache(maxsize=1)
def _reference_data() -> dict:
    """Load data/reference_parameters.json and check the entries this module relies on."""
    path = resources.files("flexgait_supraspinal") / "data" / "reference_parameters.json"
    with path.open("r", encoding="utf-8") as fh:
        raw = json.load(fh)
    entries = raw["assign_parameters"]
    indices = [e["index"] for e in entries]
    if indices != list(range(1, PARAMETER_VECTOR_LENGTH + 1)):
        raise ValueError(f"{path}: assign_parameters must list indices 1..{PARAMETER_VECTOR_LENGTH} in order")
    for index, name in _REFERENCE_NAMES.items():
        if entries[index - 1]["name"] != name:
            raise ValueError(f"{path}: entry {index} is '{entries[index - 1]['name']}', expected '{name}'")
    return {"vector": tuple(float(e["value"]) for e in entries), "v_init": float(raw["v_init"]["value"])}


def reference_parameter_vector() -> np.ndarray:
    """The reference 45-entry vector of ``assign_parameters.m`` (position i - 1 holds p_i)."""
    return np.array(_reference_data()["vector"])
