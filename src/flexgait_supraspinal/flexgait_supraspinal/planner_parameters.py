"""The planner's parameter set (config/planner_reference.yaml): the 8 balance gains and the
planner constants, with one declared layout for the optimizer's flat vector."""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass
from importlib import resources

import numpy as np
import yaml

from .force_sharing import SHIPPED_NETWORKS

DEFAULT_SET = "planner_reference"
GAIN_NAMES = ("cd_early", "cv_early", "cd_lat_early", "cv_lat_early", "cd_late", "cv_late", "cd_lat_late",
              "cv_lat_late")


class PlannerParameterError(ValueError):
    """A planner parameter file is missing or has a wrong entry."""


def parameter_set_path(name_or_path: str | pathlib.Path = DEFAULT_SET) -> pathlib.Path:
    p = pathlib.Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.exists():
            raise PlannerParameterError(f"planner parameter file not found: {p}")
        return p
    path = pathlib.Path(str(resources.files("flexgait_supraspinal") / "config" / f"{name_or_path}.yaml"))
    if not path.exists():
        raise PlannerParameterError(f"unknown planner parameter set '{name_or_path}' (expected a .yaml path)")
    return path


@dataclass
class PlannerParameters:
    gains: np.ndarray                 # GAIN_NAMES order
    lower: np.ndarray
    upper: np.ndarray
    constants: dict
    source: str = ""

    @classmethod
    def load(cls, name_or_path: str | pathlib.Path = DEFAULT_SET) -> "PlannerParameters":
        path = parameter_set_path(name_or_path)
        try:
            raw = yaml.safe_load(path.read_text())
        except (OSError, yaml.YAMLError) as exc:
            raise PlannerParameterError(f"cannot read planner parameter file {path}: {exc}") from exc
        try:
            by_name = {g["name"]: g for g in raw["gains"]}
            missing = [n for n in GAIN_NAMES if n not in by_name]
            if missing:
                raise PlannerParameterError(f"{path}: gains missing: {missing}")
            vals = np.array([float(by_name[n]["value"]) for n in GAIN_NAMES])
            lo = np.array([float(by_name[n]["lower"]) for n in GAIN_NAMES])
            hi = np.array([float(by_name[n]["upper"]) for n in GAIN_NAMES])
            const = dict(raw["constants"])
        except (KeyError, TypeError, ValueError) as exc:
            raise PlannerParameterError(f"{path}: malformed entry ({exc})") from exc
        obj = cls(gains=vals, lower=lo, upper=hi, constants=const, source=str(path))
        obj.validate()
        return obj

    def validate(self) -> None:
        for n, v, lo, hi in zip(GAIN_NAMES, self.gains, self.lower, self.upper):
            if not math.isfinite(v) or not lo <= v <= hi:
                raise PlannerParameterError(f"planner gain {n}: {v} is outside its allowed range [{lo}, {hi}]")
        c = self.constants
        if c.get("minjerk_form") not in ("original", "textbook"):
            raise PlannerParameterError(f"minjerk_form: '{c.get('minjerk_form')}' is not one of original, textbook")
        if c.get("force_sharing") not in ("network", "exact"):
            raise PlannerParameterError(f"force_sharing: '{c.get('force_sharing')}' is not one of network, exact")
        net = c.get("force_network_file", "")
        if not isinstance(net, str) or (net and net not in SHIPPED_NETWORKS and not pathlib.Path(net).is_file()):
            raise PlannerParameterError(f"force_network_file: {net!r} is not a weight file; allowed: '' (the "
                                        f"authors' network), a shipped network {sorted(SHIPPED_NETWORKS)} or the "
                                        "path of a file ForceNetwork.load reads")
        p = float(c.get("planner_period_s", 0))
        if not (0.0 < p <= 0.02):
            raise PlannerParameterError(f"planner_period_s: {p} is not in (0, 0.02] s")

    def gain(self, name: str) -> float:
        return float(self.gains[GAIN_NAMES.index(name)])

    # optimizer layout
    names = GAIN_NAMES

    def to_vector(self) -> np.ndarray:
        return self.gains.copy()

    def from_vector(self, vec) -> "PlannerParameters":
        v = np.asarray(vec, float).reshape(-1)
        if v.shape != (len(GAIN_NAMES),):
            raise PlannerParameterError(f"planner gain vector: expected {len(GAIN_NAMES)} values ({', '.join(GAIN_NAMES)}), got {v.size}")
        obj = PlannerParameters(gains=v.copy(), lower=self.lower, upper=self.upper, constants=dict(self.constants),
                                source=self.source)
        obj.validate()
        return obj

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.lower.copy(), self.upper.copy()

    def with_constants(self, **changes) -> "PlannerParameters":
        obj = PlannerParameters(gains=self.gains.copy(), lower=self.lower, upper=self.upper,
                                constants={**self.constants, **changes}, source=self.source)
        obj.validate()
        return obj
