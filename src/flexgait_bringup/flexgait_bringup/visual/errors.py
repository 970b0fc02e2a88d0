"""Errors of the visualization package; each message names what was wrong and what is allowed."""
from __future__ import annotations


class VisualError(ValueError):
    """A bag or an argument that cannot be rendered or plotted."""


class GLBackendError(RuntimeError):
    """No usable OpenGL backend for offscreen rendering."""


class VisualWarning(UserWarning):
    """Something odd but usable (e.g. a bag without its model parameter file)."""
