"""ROS messages as JSON for the WebSocket clients (no rclpy: the generated classes only).

Field names are the .msg names, so a Foxglove plot path reads as in a bag
(``/gait/metrics.cadence_steps_per_min``). NaN and infinities become null (JSON has neither).
"""
from __future__ import annotations

import array
import math


def stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def json_value(v):
    """A field value as JSON can hold it."""
    if hasattr(v, "get_fields_and_field_types"):
        return to_dict(v)
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, (list, tuple, array.array)) or type(v).__name__ == "ndarray":
        return [json_value(x) for x in v]
    if isinstance(v, bytes):
        return list(v)
    if hasattr(v, "item"):          # a numpy scalar
        return json_value(v.item())
    return v


def to_dict(msg) -> dict:
    """A message as a JSON-ready dict (nested messages as dicts, arrays as lists)."""
    return {name: json_value(getattr(msg, name)) for name in msg.get_fields_and_field_types()}


def json_schema(msg_type) -> dict:
    """A JSON schema of ``msg_type``'s fields (enough for Foxglove's plot path completion)."""
    props = {}
    sample = msg_type()
    for name, t in msg_type.get_fields_and_field_types().items():
        v = getattr(sample, name)
        if hasattr(v, "get_fields_and_field_types"):
            props[name] = json_schema(type(v))
        elif t.startswith("sequence<") or t.endswith("]"):
            props[name] = {"type": "array"}
        elif t == "boolean":
            props[name] = {"type": "boolean"}
        elif t == "string":
            props[name] = {"type": "string"}
        else:
            props[name] = {"type": ["number", "null"]}
    return {"type": "object", "properties": props}
