"""A complete walking parameter set: spinal parameters (27), balance gains (8), control
parameters (8 + initial speed), with provenance; one YAML file per set.

The optimizer's flat vector is laid out once, here: spinal names, then gain names, then the
control-parameter names (ControlParameters field order). Stages select which entries are free.
"""
from __future__ import annotations

import datetime
import json
import pathlib
from dataclasses import dataclass, field
from importlib import resources

import numpy as np
import yaml

from flexgait_spinal.parameters import SpinalParameters
from flexgait_supraspinal.control_parameters import FIELD_NAMES, FIELDS, ControlParameters
from flexgait_supraspinal.planner_parameters import GAIN_NAMES, PlannerParameters


class ParameterSetError(ValueError):
    """A parameter-set file is missing, unreadable or has a wrong entry."""


def shipped_path(name: str) -> pathlib.Path:
    return pathlib.Path(str(resources.files("flexgait_bringup") / "config" / "parameter_sets" / f"{name}.yaml"))


@dataclass
class ParameterSet:
    spinal: SpinalParameters
    planner: PlannerParameters
    control: ControlParameters
    name: str = "reference"
    provenance: dict = field(default_factory=dict)
    # the gait library learned for this body (spinal parameters + gains): the file target gait
    # commands interpolate in; absolute once loaded, "" = none (the original model's library)
    library: str = ""
    # how target commands interpolate in that library (GaitLibrary.interpolate's method):
    # "original" (the paper's five-neighbour recombination) unless the set names another
    library_method: str = "original"

    # ---------------------------------------------------------------- layout
    @staticmethod
    def names(spinal: SpinalParameters | None = None) -> list[str]:
        sp = spinal or SpinalParameters.load()
        return [f"spinal.{n}" for n in sp.names] + [f"gain.{n}" for n in GAIN_NAMES] + \
               [f"control.{n}" for n in FIELD_NAMES]

    def to_vector(self) -> np.ndarray:
        return np.concatenate([self.spinal.to_vector(), self.planner.to_vector(),
                               np.array([getattr(self.control, n) for n in FIELD_NAMES])])

    def from_vector(self, vec) -> "ParameterSet":
        v = np.asarray(vec, float).reshape(-1)
        n_s, n_g = len(self.spinal.names), len(GAIN_NAMES)
        if v.size != n_s + n_g + len(FIELD_NAMES):
            raise ParameterSetError(f"parameter vector: expected {n_s + n_g + len(FIELD_NAMES)} values, got {v.size}")
        return ParameterSet(spinal=self.spinal.from_vector(v[:n_s]), planner=self.planner.from_vector(v[n_s:n_s + n_g]),
                            control=ControlParameters(**dict(zip(FIELD_NAMES, v[n_s + n_g:]))), name=self.name,
                            provenance=dict(self.provenance), library=self.library,
                            library_method=self.library_method)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo_s, hi_s = self.spinal.bounds()
        lo_g, hi_g = self.planner.bounds()
        spec = {f.name: f for f in FIELDS}
        lo_c = np.array([spec[n].low for n in FIELD_NAMES])
        hi_c = np.array([spec[n].high for n in FIELD_NAMES])
        return np.concatenate([lo_s, lo_g, lo_c]), np.concatenate([hi_s, hi_g, hi_c])

    def gait_library(self):
        """The GaitLibrary target commands use with this set: its own, else the shipped default."""
        from flexgait_supraspinal.library import GaitLibrary

        return GaitLibrary.load(self.library or None)

    def same_body_and_gains(self, other: "ParameterSet", rtol: float = 1e-9) -> bool:
        """Whether ``other`` differs from this set in its control section only (the part a gait
        command may switch live)."""
        return (np.allclose(self.spinal.to_vector(), other.spinal.to_vector(), rtol=rtol, atol=0)
                and np.allclose(self.planner.to_vector(), other.planner.to_vector(), rtol=rtol, atol=0))

    # ---------------------------------------------------------------- files
    @classmethod
    def reference(cls) -> "ParameterSet":
        return cls(spinal=SpinalParameters.load(), planner=PlannerParameters.load(),
                   control=ControlParameters.reference_default(), name="reference",
                   provenance={"source": "assign_parameters.m values of the original model (reference_parameters.json)"})

    @classmethod
    def load(cls, name_or_path: str | pathlib.Path) -> "ParameterSet":
        if str(name_or_path) == "reference":
            return cls.reference()
        p = pathlib.Path(name_or_path)
        if p.suffix not in (".yaml", ".yml"):
            p = shipped_path(str(name_or_path))
        if not p.exists():
            raise ParameterSetError(f"parameter set not found: {name_or_path} (a .yaml path, 'reference', or a shipped "
                                    f"set in {shipped_path('x').parent})")
        try:
            raw = yaml.safe_load(p.read_text())
            base = cls.reference()
            spinal = base.spinal.replace(**raw.get("spinal", {}))
            gains = base.planner.to_vector()
            for k, v in raw.get("gains", {}).items():
                if k not in GAIN_NAMES:
                    raise ParameterSetError(f"{p}: unknown gain '{k}' (known: {', '.join(GAIN_NAMES)})")
                gains[GAIN_NAMES.index(k)] = float(v)
            planner = base.planner.from_vector(gains)
            if raw.get("planner_constants"):
                planner = planner.with_constants(**raw["planner_constants"])
            control = ControlParameters.from_dict({**base.control.to_dict(), **raw.get("control", {})})
        except ParameterSetError:
            raise
        except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
            raise ParameterSetError(f"cannot read parameter set {p}: {exc}") from exc
        library = ""
        if raw.get("library"):
            lp = pathlib.Path(str(raw["library"]))
            lp = lp if lp.is_absolute() else (p.parent / lp)
            if not lp.is_file():
                raise ParameterSetError(f"{p}: its gait library {raw['library']} is not there (looked for {lp})")
            library = str(lp.resolve())
        from flexgait_supraspinal.library import METHODS

        method = raw.get("library_method", "original")
        if method not in METHODS:
            raise ParameterSetError(f"{p}: library_method {method!r} is not an interpolation method; allowed "
                                    f"{', '.join(METHODS)}")
        return cls(spinal=spinal, planner=planner, control=control, name=str(raw.get("name", p.stem)),
                   provenance=dict(raw.get("provenance", {})), library=library, library_method=method)

    def save(self, path: str | pathlib.Path, **provenance) -> pathlib.Path:
        p = pathlib.Path(path)
        prov = {**self.provenance, **provenance, "written": datetime.datetime.now(datetime.timezone.utc).isoformat()}
        data = {"name": self.name, "provenance": json.loads(json.dumps(prov, default=str)),
                "spinal": {n: float(v) for n, v in zip(self.spinal.names, self.spinal.to_vector())},
                "gains": {n: float(v) for n, v in zip(GAIN_NAMES, self.planner.to_vector())},
                "control": self.control.to_dict()}
        if self.library:
            lp = pathlib.Path(self.library)
            # next to the file: relative, so that a folder of sets and their library moves as one
            data["library"] = lp.name if lp.parent.resolve() == p.parent.resolve() else str(lp)
        if self.library_method != "original":
            data["library_method"] = self.library_method
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("# flexgait walking parameter set (flexgait_bringup.parameter_set)\n" + yaml.safe_dump(data, sort_keys=False))
        return p
