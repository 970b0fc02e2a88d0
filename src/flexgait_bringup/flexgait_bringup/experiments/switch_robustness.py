"""How often does a live gait switch keep the model walking?

    python -m flexgait_bringup.experiments.switch_robustness --to target_115_0.75 \\
        --times 8:38:2 --transitions 0,2,5,10 [--from self_selected] [--duration 100] [--json]

For each transition time (the planner constant ``gait_transition_s``) and each switch time, one
in-process run of ``--duration`` s that starts with the ``--from`` set and switches to the
control section of the ``--to`` set. A run succeeds if it neither falls nor its direction of
travel leaves +x by more than ``--max-turn-deg`` over any 10 s. Deterministic: the same
arguments print the same table.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from ..inprocess import InProcessRunner, ScheduledCommand
from ..parameter_set import ParameterSet, ParameterSetError


def _times(text: str) -> list[float]:
    if ":" in text:
        a, b, step = (float(x) for x in text.split(":"))
        return [float(x) for x in np.arange(a, b + 1e-9, step)]
    return [float(x) for x in text.split(",")]


def run(start: ParameterSet, target: ParameterSet, times, transitions, duration_s=100.0, max_turn_deg=45.0):
    """Rows of {transition_s, switch_s, fell, end_s, max_turn_deg, ok}."""
    control = target.control.replace(initial_speed_m_s=start.control.initial_speed_m_s)
    rows = []
    for tr in transitions:
        ps = ParameterSet(spinal=start.spinal, planner=start.planner.with_constants(gait_transition_s=float(tr)),
                          control=start.control, name=start.name, library=start.library)
        runner = InProcessRunner(ps)
        for t in times:
            res = runner.run(duration_s, [ScheduledCommand(t, control, label=target.name)])
            turn = res.summary()["max_turn_deg"]
            ok = (not res.fell) and (turn is None or turn <= max_turn_deg)
            rows.append({"transition_s": float(tr), "switch_s": float(t), "fell": bool(res.fell),
                         "end_s": res.duration_s, "max_turn_deg": turn, "ok": bool(ok)})
    return rows


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m flexgait_bringup.experiments.switch_robustness",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--from", dest="start", default="self_selected")
    p.add_argument("--to", dest="target", required=True)
    p.add_argument("--times", default="8:38:2", help="switch times [s]: A:B:STEP or a comma list")
    p.add_argument("--transitions", default="0,2,5", help="transition times [s], comma list")
    p.add_argument("--duration", type=float, default=100.0)
    p.add_argument("--max-turn-deg", type=float, default=45.0)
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
    times, transitions = _times(a.times), [float(x) for x in a.transitions.split(",")]
    if not all(0 <= t < a.duration for t in times):
        print(f"switch_robustness: --times must lie in [0, {a.duration}) s", file=sys.stderr)
        return 2
    rows = run(start, target, times, transitions, a.duration, a.max_turn_deg)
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
