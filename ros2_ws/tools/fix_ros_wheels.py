#!/usr/bin/env python3
"""Rewrite the wheel build machine's paths in the installed ROS CMake exports.

The ros-jazzy wheels were built in a manylinux container; about 20
`share/*/cmake/*Export.cmake` files name `/opt/python/cp311-cp311/include/python3.11` and
`/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include`. CMake refuses to
generate any interface package against them ("Imported target ... includes non-existent path").
This script substitutes this interpreter's include directory and numpy's, in place.
It is idempotent: files already fixed are left alone. Run it after every reinstall of the wheels
(ros2_ws/setup.sh does).

Usage: python fix_ros_wheels.py <venv prefix>
"""
import pathlib
import sys
import sysconfig

import numpy

WHEEL_PY_INCLUDE = "/opt/python/cp311-cp311/include/python3.11"
WHEEL_NUMPY_INCLUDE = "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include"


def main(prefix: str) -> int:
    share = pathlib.Path(prefix) / "share"
    if not share.is_dir():
        print(f"[fix_ros_wheels] no share/ under {prefix}: are the ROS wheels installed?", file=sys.stderr)
        return 1
    local_py = sysconfig.get_path("include")
    local_np = numpy.get_include()
    fixed = 0
    for path in share.glob("*/cmake/*Export.cmake"):
        text = path.read_text()
        if "/opt/python/cp311-cp311" not in text:
            continue
        # numpy first: its path contains the python prefix
        new = text.replace(WHEEL_NUMPY_INCLUDE, local_np).replace(WHEEL_PY_INCLUDE, local_py)
        if new != text:
            path.write_text(new)
            fixed += 1
    left = [p for p in share.glob("*/cmake/*Export.cmake") if "/opt/python/cp311-cp311" in p.read_text()]
    if left:
        print(f"[fix_ros_wheels] unexpected wheel paths remain in {len(left)} files, e.g. {left[0]}", file=sys.stderr)
        return 1
    print(f"[fix_ros_wheels] rewrote {fixed} CMake export files (include: {local_py}, numpy: {local_np})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else sys.prefix))
