"""Gait commands: the one home of a gait switch, from the request to the tick it applies at.

A :class:`GaitRequest` (a target cadence and step length, or an explicit control-parameter
set, to apply at a simulated time) is resolved once into the ControlParameters the planner
switches to (:func:`resolve`); a :class:`ScheduledCommand` holds both, and is what the CLI
verbs, the graph launcher, the supraspinal node and the in-process runner pass around. A
request travels between processes as a GaitCommand message (:meth:`GaitRequest.to_msg`,
:meth:`GaitRequest.from_msg`; the only place such a message is built). :func:`apply_tick` is
the one rule for the tick a command applies at, and :class:`GaitSchedule` the queue that keeps
accepted commands until their tick, in the node and in the in-process runner alike. ROS-free
(the message package is imported only by ``to_msg``).

A request that cannot be honoured raises GaitRequestError with the offending field (a field
of the GaitCommand it came from) and a reason that says what is allowed; the gait in force then
continues unchanged.

The path a command takes in the supraspinal node, ROS-free so that it is tested in-process
(test_gait_command_properties.py): :meth:`GaitRequest.from_msg` -> :meth:`ScheduledCommand.build`
(:func:`resolve`) -> :class:`GaitSchedule` (:func:`apply_tick`) -> the planner's
``set_control`` at that tick.

``apply_at_s`` is a simulated time in [0, :data:`MAX_APPLY_AT_S`]; a time already past applies
at the next tick, a time beyond the run's end is kept pending (and never applies). Above the
limit a command is refused: the limit keeps the tick number an exact integer far from overflow.
"""
from __future__ import annotations

import dataclasses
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
    """A gait command as sent: a target (MODE_TARGET) or an explicit set (MODE_PARAMETERS), the
    simulated time to apply it at, who sent it and its id (the fields of GaitCommand.msg)."""

    mode: int = MODE_TARGET
    cadence_steps_per_min: float = float("nan")
    step_length_m: float = float("nan")
    allow_extrapolation: bool = False
    parameters: dict | None = None           # MODE_PARAMETERS: ControlParameters fields
    apply_at_s: float = 0.0
    source: str = ""
    command_id: int = 0

    @classmethod
    def target(cls, cadence_steps_per_min: float, step_length_m: float, apply_at_s: float = 0.0,
               **fields) -> "GaitRequest":
        """A target gait, to be interpolated from the gait library."""
        return cls(MODE_TARGET, float(cadence_steps_per_min), float(step_length_m), apply_at_s=float(apply_at_s),
                   **fields)

    @classmethod
    def explicit(cls, control: ControlParameters, apply_at_s: float = 0.0, **fields) -> "GaitRequest":
        """An explicit control-parameter set."""
        return cls(MODE_PARAMETERS, parameters=control.to_dict(), apply_at_s=float(apply_at_s), **fields)

    @classmethod
    def from_msg(cls, msg) -> "GaitRequest":
        """The request a GaitCommand message carries (or anything with its attributes; no rclpy)."""
        mode = int(msg.mode)
        params = ({n: float(getattr(msg.parameters, n)) for n in FIELD_NAMES} if mode == MODE_PARAMETERS else None)
        return cls(mode=mode, cadence_steps_per_min=float(msg.cadence_steps_per_min),
                   step_length_m=float(msg.step_length_m), allow_extrapolation=bool(msg.allow_extrapolation),
                   parameters=params, apply_at_s=float(msg.apply_at_s), source=str(msg.source),
                   command_id=int(msg.command_id))

    def to_msg(self):
        """This request as a GaitCommand message (the inverse of :meth:`from_msg`). A set's fields
        that ``parameters`` leaves out stay 0 (the planner refuses them); a name that is no
        ControlParameters field raises GaitRequestError("parameters", ...)."""
        from flexgait_msgs.msg import GaitCommand

        msg = GaitCommand()
        msg.command_id, msg.source, msg.mode = int(self.command_id), str(self.source), int(self.mode)
        msg.apply_at_s = float(self.apply_at_s)
        msg.cadence_steps_per_min, msg.step_length_m = float(self.cadence_steps_per_min), float(self.step_length_m)
        msg.allow_extrapolation = bool(self.allow_extrapolation)
        for name, value in (self.parameters or {}).items():
            if name not in FIELD_NAMES:
                raise GaitRequestError("parameters", f"unknown control parameter '{name}'")
            setattr(msg.parameters, name, float(value))
        return msg


@dataclass
class ResolvedGait:
    """What a request resolved to: the control parameters, where they came from, and the target
    and library rows a target was interpolated from."""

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
            # the recombined set left a control parameter's range: the command has no such
            # field, its target is what was wrong. Outside the covered region that is a far
            # extrapolation; inside it, neighbours whose sets differ too much to combine there
            c, s = req.cadence_steps_per_min, req.step_length_m
            where = ("the library's neighbours of this target do not combine into a valid set"
                     if lib.covers(c, s) else "target too far outside the library to extrapolate")
            raise GaitRequestError(", ".join(TARGET_FIELDS), f"{where}: {exc.reason}") from None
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
    """The one first-tick rule: the first tick at or after ``apply_at_s`` that is still to be
    computed (``next_tick`` is the next one the planner computes). ``apply_at_s`` must have
    passed :func:`check_apply_at`."""
    return max(int(next_tick), int(math.ceil(float(apply_at_s) / tick_s - 1e-9)))


@dataclass(frozen=True)
class ScheduledCommand:
    """A gait switch built and resolved once: the request (what a graph is sent), what it
    resolved to (what the planner switches to), and a label for reports."""

    request: GaitRequest
    resolved: ResolvedGait
    label: str = ""

    @classmethod
    def build(cls, request: GaitRequest, library: GaitLibrary | None = None, *, label: str = "",
              keep_initial_speed: float | None = None, method: str = "original") -> "ScheduledCommand":
        """Resolve ``request`` (:func:`resolve`; GaitRequestError if it cannot be honoured)."""
        return cls(request, resolve(request, library, method, keep_initial_speed), label)

    @classmethod
    def explicit(cls, t_s: float, control: ControlParameters, label: str = "", *, source: str = "explicit",
                 target: tuple[float, float] = (float("nan"), float("nan"))) -> "ScheduledCommand":
        """A switch at ``t_s`` to a set already in hand (validated when it was made), taken as it
        is: ``source`` and ``target`` say where it came from (a parameter set and its target)."""
        request = GaitRequest.explicit(control, apply_at_s=check_apply_at(t_s))
        return cls(request, ResolvedGait(control, source, float(target[0]), float(target[1])), label)

    @property
    def t_s(self) -> float:
        """The simulated time it applies at (the first tick at or after it, :func:`apply_tick`)."""
        return self.request.apply_at_s

    @property
    def control(self) -> ControlParameters:
        return self.resolved.control


def schedule_messages(commands) -> list:
    """The GaitCommand messages of a schedule as a run sends them: numbered 1, 2, ... in the
    given order, source "schedule"."""
    return [dataclasses.replace(c.request, command_id=i, source="schedule").to_msg()
            for i, c in enumerate(commands, 1)]


@dataclass
class ScheduledSwitch:
    """An accepted command and the tick it applies at."""

    tick: int
    command: ScheduledCommand
    accepted_tick: int = 0          # the planner's next tick when the command was accepted


class GaitSchedule:
    """Accepted switches waiting for their tick, in tick order (equal ticks: arrival order)."""

    def __init__(self):
        self._items: list[ScheduledSwitch] = []

    def add(self, command: ScheduledCommand, next_tick: int, tick_s: float) -> ScheduledSwitch:
        """Queue ``command`` for its tick (:func:`apply_tick` from ``next_tick`` on)."""
        item = ScheduledSwitch(apply_tick(command.t_s, next_tick, tick_s), command, int(next_tick))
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

    def next_tick(self) -> int | None:
        """The tick of the next switch (None when none waits)."""
        return self._items[0].tick if self._items else None

    def pending(self) -> tuple[ScheduledSwitch, ...]:
        """The switches still waiting, in the order they will be applied."""
        return tuple(self._items)

    def __len__(self) -> int:
        return len(self._items)
