"""Interface lookup for recording: message classes, full ``ros2msg`` definitions, RIHS01 hashes.

Everything comes from the installed interface packages: the Python classes that rosidl
generated (``<pkg>.msg``) and the ``share/<pkg>/msg/<Type>.msg`` / ``<Type>.json`` files that
``ament_index_python`` finds on ``AMENT_PREFIX_PATH``.
"""
from __future__ import annotations

import functools
import importlib
import json
import os
import re
from pathlib import Path

# rosidl primitive field types: they have no definition of their own to append
PRIMITIVES = frozenset({
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string", "wstring",
})
# the 80 '=' line that separates dependencies in rosbag2's ros2msg schema encoding
SEPARATOR = "=" * 80
_TYPE_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*/(msg/)?[A-Za-z][A-Za-z0-9_]*$")


class InterfaceError(LookupError):
    """A message type that is malformed or not installed."""


def normalize_type(type_name: str) -> str:
    """``pkg/Type`` or ``pkg/msg/Type`` -> ``pkg/msg/Type``; anything else is an error."""
    if not isinstance(type_name, str) or not _TYPE_RE.match(type_name):
        raise InterfaceError(f"message type {type_name!r} is not of the form 'pkg/msg/Type' "
                             "(e.g. 'flexgait_msgs/msg/AfferentSignals')")
    pkg, *_, name = type_name.split("/")
    return f"{pkg}/msg/{name}"


def _share_dir(pkg: str) -> Path:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        return Path(get_package_share_directory(pkg))
    except PackageNotFoundError:
        raise InterfaceError(
            f"interface package {pkg!r} is not installed (not in the ament index of "
            f"AMENT_PREFIX_PATH={os.environ.get('AMENT_PREFIX_PATH', '')!r}); "
            "source ros2_ws/env.sh or install the package") from None


def _msg_file(type_name: str, suffix: str) -> Path:
    pkg, _, name = normalize_type(type_name).split("/")
    path = _share_dir(pkg) / "msg" / f"{name}{suffix}"
    if not path.is_file():
        raise InterfaceError(f"{type_name}: {path} does not exist; is {name} a message of {pkg}?")
    return path


@functools.lru_cache(maxsize=None)
def msg_text(type_name: str) -> str:
    """The installed ``.msg`` text of one type (comments included, as rosbag2 stores it)."""
    return _msg_file(type_name, ".msg").read_text(encoding="utf-8")


def field_types(text: str, pkg: str) -> list[str]:
    """Non-primitive field types named in a ``.msg`` text, as ``pkg/msg/Type``, in order."""
    out: list[str] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        token = line.split()[0]
        token = token.split("[", 1)[0].split("<=", 1)[0]  # arrays T[], T[3], T[<=3]; string<=N
        if token in PRIMITIVES:
            continue
        dep = normalize_type(token if "/" in token else f"{pkg}/{token}")
        if dep not in out:
            out.append(dep)
    return out


@functools.lru_cache(maxsize=None)
def message_definition(type_name: str) -> str:
    """The full definition rosbag2 stores as a ``ros2msg`` schema.

    The type's own ``.msg`` first, then every type it depends on (recursively, each once) after
    a line of 80 ``=`` and ``MSG: pkg/msg/Type``.
    """
    top = normalize_type(type_name)
    parts = [msg_text(top).rstrip("\n")]
    seen = {top}
    queue = field_types(parts[0], top.split("/")[0])
    while queue:
        dep = queue.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text = msg_text(dep).rstrip("\n")
        parts.append(f"{SEPARATOR}\nMSG: {dep}\n{text}")
        queue.extend(d for d in field_types(text, dep.split("/")[0]) if d not in seen)
    return "\n".join(parts) + "\n"


@functools.lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """The RIHS01 type-description hash rosidl wrote to ``share/<pkg>/msg/<Type>.json``."""
    top = normalize_type(type_name)
    path = _msg_file(top, ".json")
    try:
        hashes = json.loads(path.read_text(encoding="utf-8"))["type_hashes"]
        return next(h["hash_string"] for h in hashes if h["type_name"] == top)
    except (ValueError, KeyError, TypeError, StopIteration):
        raise InterfaceError(f"{path}: no RIHS01 hash for {top} in its 'type_hashes' list") from None


@functools.lru_cache(maxsize=None)
def message_class(type_name: str):
    """The generated Python class of a message type (``pkg.msg.Type``)."""
    pkg, _, name = normalize_type(type_name).split("/")
    try:
        module = importlib.import_module(f"{pkg}.msg")
        return getattr(module, name)
    except (ImportError, AttributeError):
        raise InterfaceError(f"no Python message class for {type_name}: cannot import {pkg}.msg.{name}; "
                             "source ros2_ws/env.sh or install the interface package") from None


def type_name_of(msg) -> str:
    """``pkg/msg/Type`` of a generated ROS message object."""
    cls = type(msg)
    return f"{cls.__module__.split('.', 1)[0]}/msg/{cls.__name__}"
