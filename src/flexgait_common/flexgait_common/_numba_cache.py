"""Point numba's on-disk cache at a folder keyed by the source of every flexgait core package.

numba's own cache invalidation looks only at the file that defines a compiled function, not at
the compiled functions it calls from other modules: after an edit to muscles.py, a cached
plant kernel would silently keep the old muscle code. Keying the folder by a hash of all core
sources makes any edit start a fresh cache.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import pathlib

CORE_PACKAGES = ("flexgait_common", "flexgait_sim", "flexgait_spinal", "flexgait_supraspinal")


def _source_hash() -> str:
    """Hash of every core module that holds compiled code (imports numba or the project's
    ``compiled.kernel`` decorator); edits elsewhere (the nodes, the CLI) keep the cache."""
    h = hashlib.sha256()
    for name in CORE_PACKAGES:
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError):
            spec = None
        if spec is None or not spec.submodule_search_locations:
            continue
        for loc in spec.submodule_search_locations:
            for f in sorted(pathlib.Path(loc).rglob("*.py")):
                text = f.read_bytes()
                if b"numba" not in text and b"import kernel" not in text:
                    continue
                h.update(str(f.relative_to(loc)).encode())
                h.update(text)
    return h.hexdigest()[:16]


def configure() -> None:
    base = os.environ.get("FLEXGAIT_NUMBA_CACHE") or os.environ.get("NUMBA_CACHE_DIR")
    if not base:
        base = str(pathlib.Path.home() / ".cache" / "flexgait" / "numba")
    path = str(pathlib.Path(base) / _source_hash())
    os.environ["NUMBA_CACHE_DIR"] = path
    import numba  # noqa: E402  (read the setting now that it is final)

    numba.config.CACHE_DIR = path
