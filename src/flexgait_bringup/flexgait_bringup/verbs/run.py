"""``flexgait run PACKAGE EXECUTABLE [ARGS...]``: run one node executable, as `ros2 run` does.

    flexgait run flexgait_sim plant --ros-args -p pace:=realtime
"""
from __future__ import annotations

import os
import sys


def add_arguments(p) -> None:
    p.add_argument("package")
    p.add_argument("executable")
    p.add_argument("args", nargs="...", help="arguments passed through (e.g. --ros-args -p name:=value)")


def main(args) -> int:
    from ..graph import executable

    try:
        path = executable(args.package, args.executable)
    except FileNotFoundError as exc:
        print(f"flexgait run: {exc}", file=sys.stderr)
        return 2
    os.execv(path, [path] + list(args.args))
    return 0  # not reached
