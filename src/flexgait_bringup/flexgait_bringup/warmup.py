"""Compile every model kernel once and store it in numba's cache, so that nodes and tests start
in a second instead of compiling for tens of seconds each (ros2_ws/setup.sh runs this; the graph
launcher runs it first when the cache of the current code is not warm yet).

    python -m flexgait_bringup.warmup [--if-needed]

The cache folder is keyed by the kernels' sources (flexgait_common/_numba_cache.py), so a code change
starts a cold one. A warm-up that finished leaves a marker in the folder: a folder that merely holds
some kernels (a unit test compiled them) is not warm, because the node processes would each compile
the rest at start-up, all at once.
"""
from __future__ import annotations

import argparse
import os
import pathlib
import subprocess
import sys
import time

MARKER = ".flexgait-warm"


def cache_dir() -> pathlib.Path:
    import flexgait_common.compiled  # noqa: F401  (configures NUMBA_CACHE_DIR for this code version)

    return pathlib.Path(os.environ["NUMBA_CACHE_DIR"])


def is_warm() -> bool:
    """Whether a warm-up of the current code's kernels has finished."""
    return (cache_dir() / MARKER).is_file()


def ensure_warm(say=print) -> None:
    """Run the warm-up in a child process unless the cache is warm already (a child, so that the
    caller does not load every model core)."""
    if is_warm():
        return
    say("[flexgait] compiling the model kernels for this code version once (about a minute; "
        "ros2_ws/setup.sh does it at set-up)")
    subprocess.run([sys.executable, "-m", "flexgait_bringup.warmup"], check=True)


def warm() -> float:
    t0 = time.time()
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet

    for method in ("network", "exact"):
        ps = ParameterSet.reference()
        ps.planner = ps.planner.with_constants(force_sharing=method)
        for form in ("original", "paper"):
            InProcessRunner(ps, spinal_form=form).run(0.05)
        for tb in ("textbook",):
            ps.planner = ps.planner.with_constants(minjerk_form=tb)
            InProcessRunner(ps).run(0.02)
    from flexgait_bringup.inprocess import two_thread_refusal, usable_cpus
    from flexgait_common.delays import Pathways

    # the two-thread loop's kernels (threads=2 is refused on one processor and on the shipped
    # table, which has no efferent delay: warmed on a table that allows it)
    if usable_cpus() >= 2:
        pw = Pathways.load()
        if two_thread_refusal(pw):
            pw = Pathways.load(overrides={"efferent": pw.tick_s,
                                          **{f"afferent.{k}": 2 * pw.tick_s for k in ("spindle", "joint", "trunk")}})
        InProcessRunner(ParameterSet.reference(), pathways=pw, threads=2).run(0.02)
    from flexgait_sim.plant import Plant

    Plant(sagittal=True).step(__import__("numpy").full(22, 0.05), 0.01)
    folder = cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    (folder / MARKER).write_text(f"warmed {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
    return time.time() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m flexgait_bringup.warmup", description=__doc__.split("\n\n")[0])
    ap.add_argument("--if-needed", action="store_true", help="do nothing if the cache of this code is warm")
    args = ap.parse_args(argv)
    if args.if_needed and is_warm():
        return 0
    took = warm()
    print(f"[warmup] model kernels compiled and cached in {took:.1f} s ({cache_dir()})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
