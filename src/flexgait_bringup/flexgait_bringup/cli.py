"""The ``flexgait`` command: the verbs people would use ``ros2`` for, and the project's own.

Each verb lives in its own module ``flexgait_bringup.verbs.<verb>`` with two functions,
``add_arguments(parser)`` and ``main(args) -> int``; modules are imported only when their verb
runs, so ``flexgait --help`` stays fast.
"""
from __future__ import annotations

import argparse
import importlib
import sys

# verb -> its one-line help; the verb's code is the module flexgait_bringup.verbs.<verb>
VERBS = {
    "walk": "run the node set (or the in-process runner), walk, record, report",
    "graph": "start the node set and keep it running for an operator",
    "gait": "send a gait command to a running graph and report the planner's answer",
    "bag": "inspect, replay or export a recorded run (info, play, export)",
    "library": "the gait library: interpolate control parameters for a target gait, show, build",
    "experiment": "scripted studies on the in-process runner (transfer: walk a gait library)",
    "optimize": "CMA-ES optimization of a walking parameter set",
    "render": "render a recorded run to a video",
    "plot": "the standard figures of a recorded run",
    "delays": "print the conduction-delay table of every pathway",
    "run": "run one node executable (what `ros2 run <package> <executable>` does)",
    "model": "inspect the model: export the generated MJCF, list muscles and joints",
}


def _load(verb: str):
    return importlib.import_module(f"flexgait_bringup.verbs.{verb}")


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("verb", nargs="?")
    known, _ = parser.parse_known_args(argv)
    full = argparse.ArgumentParser(prog="flexgait", description="flexgait: a ROS 2 neuromechanical model of "
                                   "flexible human walking (Ramadan, Meischein & Reimann 2022).")
    sub = full.add_subparsers(dest="verb", metavar="VERB")
    for verb, help_text in VERBS.items():
        p = sub.add_parser(verb, help=help_text, description=help_text)
        if known.verb == verb:
            _load(verb).add_arguments(p)
    args = full.parse_args(argv)
    if not getattr(args, "verb", None):
        full.print_help()
        return 0
    try:
        return int(_load(args.verb).main(args) or 0)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # the reader went away (`flexgait ... | head`): stop quietly, as Unix tools do
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(main())
