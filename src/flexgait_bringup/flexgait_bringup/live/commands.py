"""A gait command from a WebSocket client (the picker page, the Foxglove app): parsed and checked
for shape here, ROS-free; its values are then judged by the planner, exactly as a command from
``flexgait gait set`` (gait_commands.resolve), and its answer goes back to the client.

A client message is one JSON object, at most :data:`MAX_BYTES` bytes:

    {"cadence_steps_per_min": 112, "step_length_m": 0.7}          # a target (GaitCommand mode 0)
    {"parameters": {"step_duration_s": 0.55, ...}}                 # an explicit set (mode 1)

optional: ``allow_extrapolation`` (bool), ``apply_at_s`` (number), ``request_id`` (a string of
at most 64 characters or an integer; echoed in the answer). Anything else (not JSON, NaN or
Infinity, an unknown key, a wrong type) raises :class:`ClientCommandError` naming the field.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

from flexgait_supraspinal.control_parameters import FIELD_NAMES
from flexgait_supraspinal.gait_commands import MODE_PARAMETERS, MODE_TARGET

MAX_BYTES = 4096          # a target is ~80 bytes, a full explicit set ~600
TARGET_KEYS = ("cadence_steps_per_min", "step_length_m")
OPTIONAL_KEYS = ("allow_extrapolation", "apply_at_s", "request_id")
KNOWN_KEYS = TARGET_KEYS + OPTIONAL_KEYS + ("parameters",)
MAX_REQUEST_ID_CHARS = 64


class ClientCommandError(ValueError):
    """A client's message is not a gait command; ``field`` names what is wrong ("message" for the
    whole of it)."""

    def __init__(self, field: str, reason: str):
        super().__init__(reason)
        self.field = field
        self.reason = reason


@dataclass
class ClientCommand:
    mode: int
    cadence_steps_per_min: float = 0.0
    step_length_m: float = 0.0
    allow_extrapolation: bool = False
    apply_at_s: float = 0.0
    parameters: dict = field(default_factory=dict)
    request_id: str | int | None = None


def _no_constants(name: str):
    raise ClientCommandError("message", f"{name} is not a number JSON allows")


def _number(d: dict, key: str, default: float | None = None) -> float:
    if key not in d:
        if default is None:
            raise ClientCommandError(key, f"{key} is missing: a target needs {' and '.join(TARGET_KEYS)}")
        return default
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ClientCommandError(key, f"{key} = {json.dumps(v)[:40]} is not a number")
    v = float(v)
    if not math.isfinite(v):          # a huge integer literal overflows to inf
        raise ClientCommandError(key, f"{key} is not a finite number")
    return v


def parse(data: bytes) -> ClientCommand:
    """The command in ``data`` (UTF-8 JSON), or ClientCommandError."""
    if len(data) > MAX_BYTES:
        raise ClientCommandError("message", f"message of {len(data)} bytes: at most {MAX_BYTES} allowed")
    try:
        d = json.loads(bytes(data).decode("utf-8"), parse_constant=_no_constants)
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise ClientCommandError("message", f"not a JSON object: {exc}"[:200]) from None
    if not isinstance(d, dict):
        raise ClientCommandError("message", f"expected a JSON object, got {type(d).__name__}")
    unknown = sorted(set(d) - set(KNOWN_KEYS))
    if unknown:
        raise ClientCommandError(unknown[0][:64], f"unknown key {unknown[0][:64]!r}: allowed {', '.join(KNOWN_KEYS)}")
    rid = d.get("request_id")
    if rid is not None and not ((isinstance(rid, str) and len(rid) <= MAX_REQUEST_ID_CHARS)
                                or (isinstance(rid, int) and not isinstance(rid, bool) and abs(rid) < 2 ** 53)):
        raise ClientCommandError("request_id", f"request_id must be a string of at most {MAX_REQUEST_ID_CHARS} "
                                               f"characters or an integer")
    ext = d.get("allow_extrapolation", False)
    if not isinstance(ext, bool):
        raise ClientCommandError("allow_extrapolation", "allow_extrapolation must be true or false")
    cmd = ClientCommand(mode=MODE_TARGET, allow_extrapolation=ext, apply_at_s=_number(d, "apply_at_s", 0.0),
                        request_id=rid)
    if "parameters" in d:
        if any(k in d for k in TARGET_KEYS):
            raise ClientCommandError("parameters", "give either a target (cadence_steps_per_min, step_length_m) "
                                                   "or parameters, not both")
        p = d["parameters"]
        if not isinstance(p, dict):
            raise ClientCommandError("parameters", "parameters must be an object of control-parameter values")
        bad = sorted(set(p) - set(FIELD_NAMES))
        if bad:
            raise ClientCommandError(bad[0][:64], f"unknown control parameter {bad[0][:64]!r}: allowed "
                                                  f"{', '.join(FIELD_NAMES)}")
        cmd.mode = MODE_PARAMETERS
        cmd.parameters = {k: _number(p, k) for k in p}
        return cmd
    cmd.cadence_steps_per_min = _number(d, TARGET_KEYS[0])
    cmd.step_length_m = _number(d, TARGET_KEYS[1])
    return cmd


def to_request(cmd: ClientCommand, command_id: int, source: str):
    """``cmd`` as the GaitRequest it asks for (``.to_msg()`` is the GaitCommand to publish: the one
    place that builds that message is gait_commands)."""
    from flexgait_supraspinal.gait_commands import GaitRequest

    return GaitRequest(mode=int(cmd.mode), cadence_steps_per_min=float(cmd.cadence_steps_per_min),
                       step_length_m=float(cmd.step_length_m), allow_extrapolation=bool(cmd.allow_extrapolation),
                       parameters={k: float(v) for k, v in cmd.parameters.items()} or None,
                       apply_at_s=float(cmd.apply_at_s), source=source, command_id=int(command_id))
