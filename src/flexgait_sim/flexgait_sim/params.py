"""Loading and validating a flexgait model parameter file (models/*.yaml).

The parameter file is the model: body, contacts, joints, soft limits, muscles, initial state.
Everything else (the MuJoCo model, the muscle kernels, sensors, internal models of the
planner) is generated from the object returned by :func:`load_model`.
"""
from __future__ import annotations

import copy
import hashlib
import json
import math
import pathlib
from dataclasses import dataclass, field

import yaml

from flexgait_common.files import parameter_file

DEFAULT_MODEL = "human_3d"


class ModelFileError(ValueError):
    """A model parameter file is missing, unreadable or has a wrong entry."""


def model_path(name_or_path: str | pathlib.Path = DEFAULT_MODEL) -> pathlib.Path:
    """Resolve a model name (``human_3d``) or a path to a parameter file."""
    return parameter_file(name_or_path, "flexgait_sim", "models", error=ModelFileError,
                          file_kind="model parameter file", set_kind="model")


def _require(d: dict, key: str, where: str):
    if not isinstance(d, dict) or key not in d:
        raise ModelFileError(f"{where}: missing key '{key}'")
    return d[key]


def _positive(value, where: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ModelFileError(f"{where}: expected a number, got {value!r}") from None
    if not math.isfinite(v) or v <= 0:
        raise ModelFileError(f"{where}: expected a finite positive number, got {value!r}")
    return v


@dataclass(frozen=True)
class MuscleJoint:
    """One muscle–joint pair of the moment-arm model (MODEL_REFERENCE section 3.2)."""

    joint: str
    model: str  # "const" or "var"
    phi_ref: float  # rad
    rho: float
    s: float
    r0: float = 0.0
    r_max: float = 0.0
    r_min: float = 0.0
    phi_max: float = 0.0
    phi_min: float = 0.0


@dataclass(frozen=True)
class Muscle:
    name: str
    f_max: float  # N
    l_opt: float  # m
    v_max: float  # m/s (= v_max_lopt_s * l_opt)
    l_slack: float  # m
    joints: tuple[MuscleJoint, ...]


@dataclass(frozen=True)
class Joint:
    name: str
    axis: tuple[float, float, float]
    sign: float
    offset: float
    limit: tuple[float, float]  # internal angle, rad


@dataclass
class ModelParams:
    """A parsed parameter file. ``raw`` keeps the YAML dict for generators and manifests."""

    name: str
    path: pathlib.Path
    raw: dict
    joints: tuple[Joint, ...]
    muscles: tuple[Muscle, ...]
    legs: tuple[str, ...]
    sagittal: bool = False
    overrides: dict = field(default_factory=dict)

    # -- names and order -------------------------------------------------------------
    @property
    def joint_names(self) -> list[str]:
        """Actuated joints in channel order: per leg (left, right) the joints of the file."""
        return [f"{j.name}_{leg}" for leg in self.legs for j in self.joints]

    @property
    def muscle_names(self) -> list[str]:
        """Muscles in channel order: per leg (left, right) the muscles of the file."""
        return [f"{m.name}_{leg}" for leg in self.legs for m in self.muscles]

    @property
    def n_joints(self) -> int:
        return len(self.legs) * len(self.joints)

    @property
    def n_muscles(self) -> int:
        return len(self.legs) * len(self.muscles)

    def section(self, key: str) -> dict:
        return _require(self.raw, key, str(self.path))

    def digest(self) -> str:
        """A short hash of the effective parameters (for manifests and caches)."""
        blob = json.dumps({"raw": self.raw, "sagittal": self.sagittal}, sort_keys=True, default=str)
        return hashlib.sha256(blob.encode()).hexdigest()[:12]


def _parse_joints(raw: dict, where: str) -> tuple[Joint, ...]:
    out = []
    for i, j in enumerate(_require(raw, "joints", where)):
        w = f"{where}: joints[{i}]"
        lim = _require(j, "limit_deg", w)
        if len(lim) != 2 or not lim[0] < lim[1]:
            raise ModelFileError(f"{w}.limit_deg: expected [lower, upper] with lower < upper, got {lim}")
        sign = float(_require(j, "sign", w))
        if sign not in (-1.0, 1.0):
            raise ModelFileError(f"{w}.sign: expected -1 or 1, got {sign}")
        out.append(Joint(name=str(_require(j, "name", w)), axis=tuple(float(a) for a in _require(j, "axis", w)),
                         sign=sign, offset=float(_require(j, "offset", w)),
                         limit=(math.radians(lim[0]), math.radians(lim[1]))))
    return tuple(out)


def _parse_muscles(raw: dict, joint_names: set[str], where: str) -> tuple[Muscle, ...]:
    out = []
    for i, m in enumerate(_require(raw, "muscles", where)):
        w = f"{where}: muscles[{i}]"
        name = str(_require(m, "name", w))
        w = f"{where}: muscle {name}"
        l_opt = _positive(_require(m, "l_opt_m", w), f"{w}.l_opt_m")
        pairs = []
        for k, mj in enumerate(_require(m, "joints", w)):
            wj = f"{w}.joints[{k}]"
            jn = str(_require(mj, "joint", wj))
            if jn not in joint_names:
                raise ModelFileError(f"{wj}.joint: '{jn}' is not a joint of the model ({sorted(joint_names)})")
            model = str(_require(mj, "model", wj))
            common = dict(joint=jn, model=model, phi_ref=math.radians(float(_require(mj, "phi_ref_deg", wj))),
                          rho=_positive(_require(mj, "rho", wj), f"{wj}.rho"), s=float(_require(mj, "s", wj)))
            if common["s"] not in (-1.0, 1.0):
                raise ModelFileError(f"{wj}.s: expected -1 or 1, got {common['s']}")
            if model == "const":
                pairs.append(MuscleJoint(**common, r0=_positive(_require(mj, "r0_m", wj), f"{wj}.r0_m")))
            elif model == "var":
                pmax = math.radians(float(_require(mj, "phi_max_deg", wj)))
                pmin = math.radians(float(_require(mj, "phi_min_deg", wj)))
                if pmax == pmin:
                    raise ModelFileError(f"{wj}: phi_max_deg and phi_min_deg must differ")
                pairs.append(MuscleJoint(**common, r_max=_positive(_require(mj, "r_max_m", wj), f"{wj}.r_max_m"),
                                         r_min=_positive(_require(mj, "r_min_m", wj), f"{wj}.r_min_m"),
                                         phi_max=pmax, phi_min=pmin))
            else:
                raise ModelFileError(f"{wj}.model: expected 'const' or 'var', got '{model}'")
        out.append(Muscle(name=name, f_max=_positive(_require(m, "f_max_n", w), f"{w}.f_max_n"), l_opt=l_opt,
                          v_max=_positive(_require(m, "v_max_lopt_s", w), f"{w}.v_max_lopt_s") * l_opt,
                          l_slack=_positive(_require(m, "l_slack_m", w), f"{w}.l_slack_m"), joints=tuple(pairs)))
    names = [m.name for m in out]
    if len(set(names)) != len(names):
        raise ModelFileError(f"{where}: muscle names must be unique, got {names}")
    return tuple(out)


def _deep_update(base: dict, upd: dict) -> dict:
    for k, v in upd.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _deep_update(base[k], v)
        else:
            base[k] = v
    return base


def load_model(name_or_path: str | pathlib.Path = DEFAULT_MODEL, *, sagittal: bool = False,
               overrides: dict | None = None) -> ModelParams:
    """Load and validate a model parameter file.

    ``sagittal=True`` gives the sagittal-plane variant of the same file (frontal DoFs locked).
    ``overrides`` is a nested dict merged over the file (e.g. ``{"world": {"timestep_s": 5e-4}}``),
    used by convergence studies and tests; it is recorded in the result.
    """
    path = model_path(name_or_path)
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ModelFileError(f"cannot read model parameter file {path}: {exc}") from exc
    if not isinstance(raw, dict):
        raise ModelFileError(f"{path}: expected a mapping at the top level")
    if overrides:
        raw = _deep_update(copy.deepcopy(raw), overrides)
    where = str(path)
    joints = _parse_joints(raw, where)
    muscles = _parse_muscles(raw, {j.name for j in joints}, where)
    legs = tuple(str(x) for x in _require(raw, "legs", where))
    if legs != ("l", "r"):
        raise ModelFileError(f"{where}: legs must be [l, r], got {list(legs)}")
    for key in ("world", "segments", "contact", "soft_limits", "muscle_constants", "initial_state", "abort"):
        _require(raw, key, where)
    _positive(raw["world"].get("timestep_s"), f"{where}: world.timestep_s")
    return ModelParams(name=str(raw.get("name", path.stem)), path=path, raw=raw, joints=joints,
                       muscles=muscles, legs=legs, sagittal=sagittal, overrides=dict(overrides or {}))
