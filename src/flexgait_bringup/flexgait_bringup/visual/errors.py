"""Errors of the visualization package; each message names what was wrong and what is allowed."""
from __future__ import annotations

import sys
import warnings
from contextlib import contextmanager


class VisualError(ValueError):
    """A bag or an argument that cannot be rendered or plotted."""


class GLBackendError(RuntimeError):
    """No usable OpenGL backend for offscreen rendering."""


class VisualWarning(UserWarning):
    """Something odd but usable (e.g. a bag without its model parameter file)."""


@contextmanager
def warnings_to_stderr(prefix: str):
    """Print VisualWarnings raised inside the block as ``<prefix>: warning: ...`` on stderr;
    other warnings are re-issued as they were. Printing happens after the block, when the
    recording of warnings has ended (printing inside it would record the print itself)."""
    caught: list = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", VisualWarning)
            yield
    finally:
        for w in caught:
            if issubclass(w.category, VisualWarning):
                print(f"{prefix}: warning: {w.message}", file=sys.stderr)
            else:
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
