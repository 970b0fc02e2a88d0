"""Each basis point of a library reached by a live switch from each of its nearest neighbours.

    python tools/neighbour_switches.py [LIBRARY] [--neighbours 3] [--workers 2]

LIBRARY: 'own' (default), 'original' or a library CSV. For every point i and each of its k
nearest points j (normalized gait space, the library's own distance): walk j's set from rest,
switch to i's set at 10 s (j's initial speed kept, as a gait command does), 25 s in all.
Prints one JSON line per switch (i, j 1-based, fell, fall time) and a summary line. A diagnostic
of how far the basins of neighbouring sets overlap (docs/EXPERIMENTS.md).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from concurrent.futures import ProcessPoolExecutor

SWITCH_AT_S, DURATION_S = 10.0, 25.0


def _walk(job):
    from flexgait_bringup.experiments.transfer import load
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_supraspinal.gait_commands import ScheduledCommand

    library, i, j = job
    _, lib = load(library)
    src = lib.points[j].parameters
    dst = lib.points[i].parameters.replace(initial_speed_m_s=src.initial_speed_m_s)
    res = InProcessRunner(dataclasses.replace(ParameterSet.reference(), control=src)).run(
        DURATION_S, [ScheduledCommand.explicit(SWITCH_AT_S, dst, "to the neighbour")])
    return i + 1, j + 1, bool(res.fell), float(res.fall_time_s) if res.fell else None


def main(argv=None) -> int:
    from flexgait_bringup.experiments.transfer import load

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("library", nargs="?", default="own")
    ap.add_argument("--neighbours", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    _, lib = load(a.library)
    jobs = []
    for i in range(len(lib)):
        rows, _ = lib.nearest(*lib.gait[i], k=a.neighbours + 1)
        jobs += [(a.library, i, int(j)) for j in rows if j != i][:a.neighbours]
    out = []
    with ProcessPoolExecutor(a.workers) as ex:
        for r in ex.map(_walk, jobs, chunksize=4):
            print(json.dumps(r), flush=True)
            out.append(r)
    falls = {}
    for i, _, fell, _ in out:
        falls[i] = falls.get(i, False) or fell
    print(f"{a.library}: {sum(not r[2] for r in out)} of {len(out)} switches from a nearest neighbour walk on "
          f"({DURATION_S:g} s, switched at {SWITCH_AT_S:g} s); {sum(not f for f in falls.values())} of {len(falls)} "
          f"points reached from all {a.neighbours}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
