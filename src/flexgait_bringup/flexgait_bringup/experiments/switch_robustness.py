"""How often does a live gait switch keep the model walking?

    python -m flexgait_bringup.experiments.switch_robustness --to original_row_91 \\
        --times 8:38:2 --transitions 0,2,5,10 [--from self_selected] [--duration 100] [--json]

For each transition time (the planner constant ``gait_transition_s``) and each switch time, one
in-process run of ``--duration`` s that starts with the ``--from`` set and switches to the
control section of the ``--to`` set. A run succeeds if it neither falls nor its direction of
travel leaves +x by more than ``--max-turn-deg`` over any 10 s. Deterministic: the same
arguments print the same table, whatever ``--workers``: the walk before the switches is walked
once per worker and transition, and each switch resumes from a snapshot of it (bit-identical to
walking it again, test_runner_snapshot).
"""
from __future__ import annotations

import json
import os
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from flexgait_supraspinal.gait_commands import ScheduledCommand

from ..inprocess import InProcessRunner
from ..parameter_set import ParameterSet, ParameterSetError
from . import experiment_parser


def parse_times(text: str) -> list[float]:
    """Times [s] from a comma list or a range ``from:to:step`` (both ends included)."""
    if ":" in text:
        a, b, step = (float(x) for x in text.split(":"))
        return [float(x) for x in np.arange(a, b + 1e-9, step)]
    return [float(x) for x in text.split(",")]


def _rows(job):
    """One transition time and some of the switch times, on one runner."""
    start, target, tr, times, duration_s, max_turn_deg = job
    control = target.control.replace(initial_speed_m_s=start.control.initial_speed_m_s)
    ps = ParameterSet(spinal=start.spinal, planner=start.planner.with_constants(gait_transition_s=float(tr)),
                      control=start.control, name=start.name, library=start.library)
    runner = InProcessRunner(ps)
    snaps = runner.snapshots_at(times, name=start.name)
    rows = []
    for t in times:
        res = runner.run(duration_s, [ScheduledCommand.explicit(t, control, label=target.name)], resume=snaps[t])
        turn = res.summary()["max_turn_deg"]
        ok = (not res.fell) and (turn is None or turn <= max_turn_deg)
        rows.append({"transition_s": float(tr), "switch_s": float(t), "fell": bool(res.fell),
                     "end_s": res.duration_s, "max_turn_deg": turn, "ok": bool(ok)})
    return rows


def run(start: ParameterSet, target: ParameterSet, times, transitions, duration_s=100.0, max_turn_deg=45.0,
        workers: int = 1):
    """Rows of {transition_s, switch_s, fell, end_s, max_turn_deg, ok}, ordered by transition, then
    switch time as given."""
    times = [float(t) for t in times]
    n = max(1, min(int(workers), len(times)))
    # every worker takes every n-th switch time, so each gets early and late switches alike
    jobs = [(start, target, tr, times[i::n], duration_s, max_turn_deg) for tr in transitions for i in range(n)]
    if n == 1 and len(transitions) == 1:
        parts = [_rows(jobs[0])]
    else:
        with ProcessPoolExecutor(max(1, int(workers))) as ex:
            parts = list(ex.map(_rows, jobs))
    rows = [r for part in parts for r in part]
    order = {(float(tr), t): (i, j) for i, tr in enumerate(transitions) for j, t in enumerate(times)}
    return sorted(rows, key=lambda r: order[(r["transition_s"], r["switch_s"])])


def main(argv=None) -> int:
    p = experiment_parser("switch_robustness", __doc__)
    p.add_argument("--from", dest="start", default="self_selected")
    p.add_argument("--to", dest="target", required=True)
    p.add_argument("--times", default="8:38:2", help="switch times [s]: A:B:STEP or a comma list")
    p.add_argument("--transitions", default="0,2,5", help="transition times [s], comma list")
    p.add_argument("--duration", type=float, default=100.0)
    p.add_argument("--max-turn-deg", type=float, default=45.0)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="parallel runs (default: all cores)")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    try:
        start, target = ParameterSet.load(a.start), ParameterSet.load(a.target)
    except ParameterSetError as exc:
        print(f"switch_robustness: {exc}", file=sys.stderr)
        return 2
    if not start.same_body_and_gains(target):
        print(f"switch_robustness: {a.target} is not a set of the body of {a.start}", file=sys.stderr)
        return 2
    times, transitions = parse_times(a.times), [float(x) for x in a.transitions.split(",")]
    if not all(0 <= t < a.duration for t in times):
        print(f"switch_robustness: --times must lie in [0, {a.duration}) s", file=sys.stderr)
        return 2
    rows = run(start, target, times, transitions, a.duration, a.max_turn_deg, a.workers)
    if a.json:
        print(json.dumps(rows))
        return 0
    for tr in transitions:
        r = [x for x in rows if x["transition_s"] == tr]
        cells = " ".join(f"{x['switch_s']:g}:" + ("ok" if x["ok"] else f"fell@{x['end_s']:.0f}" if x["fell"]
                                                   else f"turned{x['max_turn_deg']:.0f}") for x in r)
        print(f"transition {tr:g} s: {sum(x['ok'] for x in r)}/{len(r)} walk {a.duration:g} s  {cells}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
