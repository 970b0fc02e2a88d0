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


# .msg primitive names -> the names rclpy's get_fields_and_field_types() uses
_PY_NAMES = {"float64": "double", "float32": "float", "bool": "boolean", "byte": "octet", "char": "uint8"}


def _shape(type_str: str, pkg: str, from_msg: bool) -> tuple:
    """(container, element, size) of a field type written in .msg or in rclpy's notation."""
    if from_msg:
        container, size = "scalar", None
        if type_str.endswith("]"):
            type_str, dims = type_str[:-1].split("[", 1)
            container, size = ("array", int(dims)) if dims.isdigit() else ("sequence", None)
        elem = type_str.split("<=", 1)[0]
        elem = _PY_NAMES.get(elem, elem)
    else:
        if type_str.startswith("sequence<"):
            container, size, elem = "sequence", None, type_str[len("sequence<"):-1].split(",")[0].strip()
        elif type_str.endswith("]"):
            elem, dims = type_str[:-1].split("[", 1)
            container, size = "array", int(dims)
        else:
            container, size, elem = "scalar", None, type_str
        elem = elem.split("<", 1)[0]
    if elem not in PRIMITIVES and elem not in _PY_NAMES.values() and elem not in ("octet", "wstring"):
        elem = normalize_type(elem if "/" in elem else f"{pkg}/{elem}")
    return container, elem, size


def msg_fields(text: str, pkg: str) -> list[tuple[str, tuple]]:
    """(name, shape) of the fields of a .msg text, constants left out."""
    out = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        parts = line.split()
        if len(parts) < 2 or "=" in line.split(None, 1)[1].split()[0] or (len(parts) > 2 and parts[2].startswith("=")):
            continue  # blank, comment, or a constant (NAME=value / NAME = value)
        out.append((parts[1], _shape(parts[0], pkg, from_msg=True)))
    return out


def check_against_class(type_name: str, text: str) -> None:
    """Raise InterfaceError when a .msg text does not describe the built Python class.

    The installed .msg may be a symlink to a source file edited since the last build; the bag
    would then describe fields that the recorded CDR (made by the built class) does not hold.
    """
    pkg = type_name.split("/")[0]
    cls = message_class(type_name)
    built = [(name, _shape(t, pkg, from_msg=False)) for name, t in cls.get_fields_and_field_types().items()]
    declared = msg_fields(text, pkg)
    if [(n, (c, e.replace("/msg/", "/"), s)) for n, (c, e, s) in declared] != \
            [(n, (c, e.replace("/msg/", "/"), s)) for n, (c, e, s) in built]:
        names_d, names_b = [n for n, _ in declared], [n for n, _ in built]
        diff = sorted(set(names_d) ^ set(names_b)) or [n for (n, a), (_, b) in zip(declared, built) if a != b]
        path = _msg_file(type_name, ".msg")
        where = f"{path} (-> {path.resolve()})" if path.is_symlink() else str(path)
        raise InterfaceError(
            f"{where} does not match the built {type_name} (fields differ: "
            f"{', '.join(diff) or 'order'}); rebuild the interfaces (ros2_ws/setup.sh) before recording")


@functools.lru_cache(maxsize=None)
def message_definition(type_name: str) -> str:
    """The full definition rosbag2 stores as a ``ros2msg`` schema.

    The type's own ``.msg`` first, then every type it depends on (recursively, each once) after
    a line of 80 ``=`` and ``MSG: pkg/msg/Type``.
    """
    top = normalize_type(type_name)
    parts = [msg_text(top).rstrip("\n")]
    check_against_class(top, parts[0])
    seen = {top}
    queue = field_types(parts[0], top.split("/")[0])
    while queue:
        dep = queue.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text = msg_text(dep).rstrip("\n")
        check_against_class(dep, text)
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


def changed_since_recording(type_name: str, recorded_hash: str) -> bool:
    """Whether a channel recorded with RIHS01 hash ``recorded_hash`` used another definition of
    ``type_name`` than the installed one (its bytes would not decode as the installed type). A
    channel without a hash, or a type that is not installed, is not judged (False)."""
    if not recorded_hash:
        return False
    try:
        return type_hash(type_name) != recorded_hash
    except InterfaceError:
        return False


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
