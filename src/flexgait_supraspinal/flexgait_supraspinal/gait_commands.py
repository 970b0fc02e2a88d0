"""Gait commands: a requested gait (a target cadence and step length, or an explicit control-
parameter set) resolved into the ControlParameters the planner switches to. ROS-free, shared
by the supraspinal node and the in-process runner's schedules.

A request that cannot be honoured raises GaitRequestError with the offending field and a
reason that says what is allowed; the gait in force then continues unchanged.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .control_parameters import ControlParameters, GaitRequestError
from .library import GaitLibrary, load_library

MODE_TARGET, MODE_PARAMETERS = 0, 1


@dataclass
class GaitRequest:
    mode: int = MODE_TARGET
    cadence_steps_per_min: float = float("nan")
    step_length_m: float = float("nan")
    allow_extrapolation: bool = False
    parameters: dict | None = None           # MODE_PARAMETERS: ControlParameters fields
    apply_at_s: float = 0.0
    source: str = ""
    command_id: int = 0


@dataclass
class ResolvedGait:
    control: ControlParameters
    source: str
    target_cadence: float = float("nan")
    target_step_length: float = float("nan")
    neighbour_rows: list = field(default_factory=list)


def resolve(req: GaitRequest, library: GaitLibrary | None = None, method: str = "original",
            keep_initial_speed: float | None = None) -> ResolvedGait:
    """Validate a request and turn it into control parameters (MODEL_REFERENCE 7.2 for targets).

    ``keep_initial_speed``: the initial speed of the running gait; a switch never changes it
    (v_init acts only at t = 0).
    """
    if not (isinstance(req.apply_at_s, (int, float)) and math.isfinite(req.apply_at_s) and req.apply_at_s >= 0):
        raise GaitRequestError("apply_at_s", f"apply_at_s must be a finite simulated time >= 0 s (0 = at the next "
                                             f"tick), got {req.apply_at_s!r}")
    if req.mode == MODE_TARGET:
        lib = library or load_library()
        res = lib.interpolate(req.cadence_steps_per_min, req.step_length_m, method=method,
                              allow_extrapolation=bool(req.allow_extrapolation))
        cp = res.parameters
        src = f"library:{res.library} target"
        out = ResolvedGait(control=cp, source=src, target_cadence=float(req.cadence_steps_per_min),
                           target_step_length=float(req.step_length_m), neighbour_rows=list(res.neighbour_rows))
    elif req.mode == MODE_PARAMETERS:
        if not req.parameters:
            raise GaitRequestError("parameters", "an explicit control-parameter set (mode 1) needs all of its fields; "
                                                 "the set given is empty")
        cp = ControlParameters.from_dict(req.parameters)
        out = ResolvedGait(control=cp, source="explicit")
    else:
        raise GaitRequestError("mode", f"mode must be {MODE_TARGET} (target cadence and step length) or "
                                       f"{MODE_PARAMETERS} (explicit control parameters), got {req.mode!r}")
    if keep_initial_speed is not None:
        out.control = out.control.replace(initial_speed_m_s=keep_initial_speed)
    return out
