"""No module reads another object's private attributes (issue 23): what one part needs of another
is a named accessor of its owner, so that an owner can change its insides without breaking a
reader it does not know of (the fused loop once read ~60 of them, e.g. ``pt._kargs[21][11, :nj]``).
Tests may look inside; the shipped code (src/, bench/, tools/) may not."""
from __future__ import annotations

import ast
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCANNED = ("src", "bench", "tools")
PRIVATE = re.compile(r"^_[A-Za-z]")          # _name, not a __dunder__
# public APIs of other libraries that happen to start with an underscore
ALLOWED = {
    "os._exit",          # the standard library's exit without clean-up, for a forked child
    "_replace",          # namedtuple's documented copy-with-changes
    "obj._address",      # MuJoCo's documented C address of an MjModel / MjData (mujoco_native.address)
}


def _sources():
    for top in SCANNED:
        for f in sorted((ROOT / top).rglob("*.py")):
            parts = f.relative_to(ROOT).parts
            if any(p in ("test", "tests", "__pycache__") or p.startswith(".") for p in parts):
                continue
            yield f


def _offenders(source: str, where: str):
    for node in ast.walk(ast.parse(source, where)):
        if not (isinstance(node, ast.Attribute) and PRIVATE.match(node.attr)):
            continue
        if isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"):
            continue
        text = ast.unparse(node)
        if text in ALLOWED or node.attr in ALLOWED:
            continue
        yield f"{where}:{node.lineno}: {text}"


def test_no_module_reads_another_objects_private_attributes():
    files = list(_sources())
    assert len(files) > 50, "the scan found too few sources: wrong root?"
    found = [o for f in files for o in _offenders(f.read_text(), str(f.relative_to(ROOT)))]
    assert not found, "private attributes of other objects read (add a named accessor to the owner):\n" + "\n".join(found)


def test_the_scan_finds_a_private_read():
    # the check itself: a read through another name is found, self's own and a dunder are not
    source = "x = plant._kargs[21]\ny = self._own\nz = a.__class__\n# pt._sd in a comment\n"
    assert list(_offenders(source, "probe.py")) == ["probe.py:1: plant._kargs"]


def test_the_fused_loop_keeps_only_threads_job_board_and_orchestration():
    # issue 23: the owners export their ticks, so the fused loop stays small (under 300 lines);
    # a restated planner or measures step would bring it back to its former 700
    n = len((ROOT / "src/flexgait_bringup/flexgait_bringup/fused_loop.py").read_text().splitlines())
    assert n < 300, f"fused_loop.py has {n} lines: move tick logic to its owner (plant, cord, planner, measures)"
