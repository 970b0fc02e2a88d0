"""Compile every model kernel once and store it in numba's cache, so that nodes and tests start
in a second instead of compiling for tens of seconds each (ros2_ws/setup.sh runs this).

    python -m flexgait_bringup.warmup
"""
from __future__ import annotations

import os
import time


def main() -> int:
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
    from flexgait_sim.plant import Plant

    Plant(sagittal=True).step(__import__("numpy").full(22, 0.05), 0.01)
    print(f"[warmup] model kernels compiled and cached in {time.time() - t0:.1f} s "
          f"({os.environ.get('NUMBA_CACHE_DIR')})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
