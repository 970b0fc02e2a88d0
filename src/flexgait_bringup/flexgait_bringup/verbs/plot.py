"""``flexgait plot``: the standard figures of a recorded run as PNG files.

Write the standard figures of a recorded run: joint angles and muscle activations per stride
(mean +- SD, left and right), ground reaction forces over time, cadence and step length per step
against time with the commanded targets, and the gait in the cadence-step-length plane over the
normal human walking region. Needs /body_state in the bag.
"""
from __future__ import annotations

import sys

from . import add_recorded_run


def add_arguments(p) -> None:
    add_recorded_run(p, __doc__, "DIR", "directory for the PNG files (default: <bag>/figures)")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def main(args) -> int:
    from ..visual import VisualError, plot_bag
    from ..visual.errors import warnings_to_stderr

    try:
        with warnings_to_stderr("flexgait plot"):
            paths = plot_bag(args.bag, args.out)
    except VisualError as exc:
        print(f"flexgait plot: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        for p in paths:
            print(p)
    return 0
