"""The OpenGL backend for offscreen rendering: check it before MuJoCo opens a context.

MuJoCo picks its backend from ``MUJOCO_GL`` when ``mujoco`` is first imported. A backend whose
libraries are missing fails with errors that do not say what to install (for osmesa, even
``import mujoco`` fails), so :func:`check_backend` looks for the libraries itself first and
:func:`open_renderer` turns whatever is left into a :class:`GLBackendError` with a remedy.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os

from .errors import GLBackendError

# backend -> (shared libraries, one of which must load; what to install)
_LIBRARIES = {
    "egl": (("libEGL.so.1", "libEGL.so"), "libEGL and Mesa's drivers: apt-get install libegl1 libgl1-mesa-dri"),
    "osmesa": (("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"), "OSMesa: apt-get install libosmesa6"),
    "glfw": ((), "a display (DISPLAY or WAYLAND_DISPLAY) and GLFW: apt-get install libglfw3"),
}
_ALIASES = {"": "glfw", "glx": "glfw", "enable": "glfw", "enabled": "glfw", "on": "glfw", "true": "glfw",
            "1": "glfw"}
_DISABLED = ("disable", "disabled", "off", "false", "0")
_ADVICE = ("set MUJOCO_GL=egl (headless, needs libEGL and Mesa: apt-get install libegl1 libgl1-mesa-dri) "
           "or MUJOCO_GL=osmesa (software, apt-get install libosmesa6)")


def _loads(names) -> bool:
    for name in names:
        try:
            ctypes.CDLL(name)
            return True
        except OSError:
            continue
    base = names[0].split(".so")[0].removeprefix("lib") if names else ""
    return bool(base and ctypes.util.find_library(base))


def backend_name(env=None) -> str:
    """The backend MuJoCo will use: 'egl', 'osmesa' or 'glfw' (raw ``MUJOCO_GL`` if unknown)."""
    raw = (env if env is not None else os.environ).get("MUJOCO_GL", "").lower().strip()
    return _ALIASES.get(raw, raw)


def check_backend(env=None) -> str:
    """Raise GLBackendError unless the ``MUJOCO_GL`` backend can work here; return its name."""
    env = env if env is not None else os.environ
    raw = env.get("MUJOCO_GL", "").lower().strip()
    name = backend_name(env)
    if raw in _DISABLED:
        raise GLBackendError(f"MUJOCO_GL={raw} disables MuJoCo's rendering; {_ADVICE}")
    if name not in _LIBRARIES:
        raise GLBackendError(f"MUJOCO_GL={raw!r} is not a backend MuJoCo knows on Linux "
                             f"(egl, osmesa, glfw); {_ADVICE}")
    libs, install = _LIBRARIES[name]
    if name == "glfw":
        if not (env.get("DISPLAY") or env.get("WAYLAND_DISPLAY")):
            what = "MUJOCO_GL is not set, so MuJoCo uses GLFW" if not raw else f"MUJOCO_GL={raw} (GLFW)"
            raise GLBackendError(f"{what}, which needs a display, and none is set (DISPLAY, "
                                 f"WAYLAND_DISPLAY); {_ADVICE}")
    elif not _loads(libs):
        raise GLBackendError(f"MUJOCO_GL={raw}: the library {libs[0]} is not installed; install {install}, "
                             f"or choose another backend: {_ADVICE}")
    return name


def open_renderer(model, height: int, width: int):
    """A ``mujoco.Renderer`` of ``width`` x ``height`` pixels, or a GLBackendError saying why not."""
    name = check_backend()
    # the model's offscreen buffer caps the frame size; raise it for this model copy only
    vg = model.vis.global_
    vg.offwidth = max(int(vg.offwidth), int(width))
    vg.offheight = max(int(vg.offheight), int(height))
    try:
        import mujoco
        return mujoco.Renderer(model, height=int(height), width=int(width))
    except Exception as exc:  # noqa: BLE001 - every backend fails in its own way (FatalError, ImportError, ...)
        _, install = _LIBRARIES.get(name, ((), ""))
        raise GLBackendError(f"MuJoCo could not open an offscreen OpenGL context with MUJOCO_GL="
                             f"{os.environ.get('MUJOCO_GL', '') or '(unset: glfw)'}: {exc}. This backend needs "
                             f"{install}; otherwise {_ADVICE}") from None
