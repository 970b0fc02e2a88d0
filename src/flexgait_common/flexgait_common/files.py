"""Finding and reading the packages' data files: parameter files by name or path, arrays in .npz.

The body (flexgait_sim.params), the cord (flexgait_spinal.parameters) and the planner's force
sharing read their files the same way; each passes its own error class, so that a caller still
catches the error of the package whose file it asked for.
"""
from __future__ import annotations

import pathlib
from importlib import resources

import numpy as np


def parameter_file(name_or_path: str | pathlib.Path, package: str, folder: str, *, prefix: str = "",
                   error: type[Exception], file_kind: str, set_kind: str) -> pathlib.Path:
    """The parameter file ``name_or_path`` stands for: itself when it is a path (it ends in .yaml
    or .yml, or exists), else the shipped file ``<prefix><name>.yaml`` in ``folder`` of
    ``package``. Raises ``error``: "<file_kind> not found: <path>" for a path that is not a file,
    "unknown <set_kind> '<name>': ..." with the shipped names for a name that has no file."""
    p = pathlib.Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if not p.is_file():
            raise error(f"{file_kind} not found: {p}")
        return p
    shipped = pathlib.Path(str(resources.files(package) / folder))
    path = shipped / f"{prefix}{name_or_path}.yaml"
    if not path.is_file():
        known = sorted(q.stem[len(prefix):] for q in shipped.glob(f"{prefix}*.yaml"))
        raise error(f"unknown {set_kind} '{name_or_path}': expected a .yaml path or one of {known}")
    return path


def read_npz(path: pathlib.Path, error: type[Exception], what: str) -> dict:
    """The arrays of the .npz file ``path`` by name, read without pickles (a data file runs no
    code); ``error`` ("cannot read <what> <path>: ...") when it cannot be read."""
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except (OSError, ValueError) as exc:
        raise error(f"cannot read {what} {path}: {exc}") from exc
