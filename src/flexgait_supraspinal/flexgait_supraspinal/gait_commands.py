"""Gait commands: a requested gait (a target cadence and step length, or an explicit control-
parameter set) resolved into the ControlParameters the planner switches to. ROS-free, shared
by the supraspinal node and the in-process runner's schedules.

A request that cannot be honoured raises GaitRequestError with the offending field (a field
of the GaitCommand it came from) and a reason that says what is allowed; the gait in force then
continues unchanged.

The path a command takes in the supraspinal node, ROS-free so that it is tested in-process
(test_gait_command_properties.py): :func:`request_from_msg` -> :func:`resolve` ->
:func:`apply_tick` -> :class:`GaitSchedule` -> the planner's ``set_control`` at that tick.

``apply_at_s`` is a simulated time in [0, :data:`MAX_APPLY_AT_S`]; a time already past applies
at the next tick, a time beyond the run's end is kept pending (and never applies). Above the
limit a command is refused: the limit keeps the tick number an exact integer far from overflow.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from .control_parameters import FIELD_NAMES, ControlParameters, GaitRequestError, format_value
from .library import GaitLibrary, load_library

MODE_TARGET, MODE_PARAMETERS = 0, 1

# Latest simulated time a command may name [s]: about 11.6 days, far beyond any run (an hour's
# soak is 3600 s), while apply_at_s / tick stays an exact integer (1e9 ticks at 1 ms).
MAX_APPLY_AT_S = 1.0e6

# The GaitCommand fields a request can be refused for, per mode (GaitCommand.msg); an explicit
# set's fields are named as in ControlParameters.msg.
TARGET_FIELDS = ("cadence_steps_per_min", "step_length_m")
COMMAND_FIELDS = {
    MODE_TARGET: ("mode", "apply_at_s", "allow_extrapolation") + TARGET_FIELDS,
    MODE_PARAMETERS: ("mode", "apply_at_s", "parameters") + FIELD_NAMES,
}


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
    check_apply_at(req.apply_at_s)
    if req.mode == MODE_TARGET:
        lib = library or load_library()
        try:
            res = lib.interpolate(req.cadence_steps_per_min, req.step_length_m, method=method,
                                  allow_extrapolation=bool(req.allow_extrapolation),
                                  initial_speed_m_s=keep_initial_speed)
        except GaitRequestError as exc:
            if set(exc.field.split(", ")) <= set(TARGET_FIELDS):
                raise
            # a far extrapolation left a control parameter's range: the command has no such
            # field, its target is what was wrong
            raise GaitRequestError(", ".join(TARGET_FIELDS),
                                   f"target too far outside the library to extrapolate: {exc.reason}") from None
        cp = res.parameters
        src = f"library:{res.library} target"
        out = ResolvedGait(control=cp, source=src, target_cadence=float(req.cadence_steps_per_min),
                           target_step_length=float(req.step_length_m), neighbour_rows=list(res.neighbour_rows))
    elif req.mode == MODE_PARAMETERS:
        if not req.parameters or all(isinstance(v, (int, float)) and v == 0.0 for v in req.parameters.values()):
            raise GaitRequestError("parameters", "an explicit control-parameter set (mode 1) needs all of its fields, "
                                                 "each in its allowed range; the set given is empty (all fields 0)")
        cp = ControlParameters.from_dict(req.parameters)
        out = ResolvedGait(control=cp, source="explicit")
    else:
        raise GaitRequestError("mode", f"mode must be {MODE_TARGET} (target cadence and step length) or "
                                       f"{MODE_PARAMETERS} (explicit control parameters), got {req.mode!r}")
    if keep_initial_speed is not None:
        out.control = out.control.replace(initial_speed_m_s=keep_initial_speed)
    return out


def check_apply_at(value) -> float:
    """``apply_at_s`` as a float if it is a simulated time in [0, MAX_APPLY_AT_S] s; raise
    GaitRequestError("apply_at_s", ...) otherwise."""
    allowed = f"a simulated time in [0, {MAX_APPLY_AT_S:g}] s (0 or a past time = at the next tick)"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise GaitRequestError("apply_at_s", f"apply_at_s = {value!r} is not a number: allowed {allowed}")
    v = float(value)
    if not math.isfinite(v):
        raise GaitRequestError("apply_at_s", f"apply_at_s = {v} is not a finite number: allowed {allowed}")
    if not 0.0 <= v <= MAX_APPLY_AT_S:
        raise GaitRequestError("apply_at_s", f"apply_at_s = {format_value(v, 0.0, MAX_APPLY_AT_S)} s is out of range: "
                                             f"allowed {allowed}")
    return v


def apply_tick(apply_at_s: float, next_tick: int, tick_s: float) -> int:
    """The first tick at or after ``apply_at_s`` that is still to be computed (``next_tick`` is
    the next one the planner computes). ``apply_at_s`` must have passed :func:`check_apply_at`."""
    return max(int(next_tick), int(math.ceil(float(apply_at_s) / tick_s - 1e-9)))


def request_from_msg(msg) -> GaitRequest:
    """A GaitRequest from a GaitCommand message (or anything with its attributes; no rclpy)."""
    mode = int(msg.mode)
    params = ({n: float(getattr(msg.parameters, n)) for n in FIELD_NAMES} if mode == MODE_PARAMETERS else None)
    return GaitRequest(mode=mode, cadence_steps_per_min=float(msg.cadence_steps_per_min),
                       step_length_m=float(msg.step_length_m), allow_extrapolation=bool(msg.allow_extrapolation),
                       parameters=params, apply_at_s=float(msg.apply_at_s), source=str(msg.source),
                       command_id=int(msg.command_id))


@dataclass
class ScheduledSwitch:
    tick: int
    resolved: ResolvedGait
    request: GaitRequest
    accepted_tick: int = 0          # the planner's next tick when the command was accepted


class GaitSchedule:
    """Accepted switches waiting for their tick, in tick order (equal ticks: arrival order)."""

    def __init__(self):
        self._items: list[ScheduledSwitch] = []

    def add(self, resolved: ResolvedGait, req: GaitRequest, next_tick: int, tick_s: float) -> ScheduledSwitch:
        item = ScheduledSwitch(apply_tick(req.apply_at_s, next_tick, tick_s), resolved, req, int(next_tick))
        self._items.append(item)
        self._items.sort(key=lambda x: x.tick)      # stable: arrival order within a tick
        return item

    def due(self, tick: int) -> list[ScheduledSwitch]:
        """Remove and return the switches whose tick is at or before ``tick``."""
        n = 0
        while n < len(self._items) and self._items[n].tick <= tick:
            n += 1
        out, self._items = self._items[:n], self._items[n:]
        return out

    def pending(self) -> tuple[ScheduledSwitch, ...]:
        """The switches still waiting, in the order they will be applied."""
        return tuple(self._items)

    def __len__(self) -> int:
        return len(self._items)
