"""How robust a set's walk from rest is: the same walk with the initial speed scaled slightly.

    python -m flexgait_bringup.experiments.start_ensemble SET [SET ...] [--duration 100]
        [--members 17] [--low 0.9957] [--workers 2] [--json]

The initial speed acts only in the first second (the initial push), so scaling it by a factor
close to 1 starts the same gait from a slightly different state. A gait with a wide basin of
attraction walks on for every member; a fragile one walks for some and falls (or turns more than
45 degrees off +x over 10 s) for others. Members: the unscaled walk and ``members - 1`` factors
spread evenly over [low, 2 - low]. Deterministic: the same arguments print the same table.
"""
from __future__ import annotations

import json
import math

import numpy as np

from ..inprocess import InProcessRunner
from ..parameter_set import ParameterSet
from . import experiment_parser, map_jobs


def factors(members: int, low: float) -> list[float]:
    """The unscaled walk first, then ``members - 1`` factors evenly over [low, 2 - low]."""
    return [1.0] + [float(f) for f in np.linspace(low, 2.0 - low, members - 1)] if members > 1 else [1.0]


def walk(job) -> dict:
    name, factor, duration_s, max_turn_deg = job
    ps = ParameterSet.load(name)
    ps.control = ps.control.replace(initial_speed_m_s=ps.control.initial_speed_m_s * factor)
    res = InProcessRunner(ps).run(duration_s)
    s = res.summary()
    turn = s["max_turn_deg"]
    return {"set": name, "factor": factor, "fell": res.fell, "fall_time_s": res.fall_time_s if res.fell else None,
            "max_turn_deg": turn, "walks": bool(not res.fell and not (turn is not None and turn > max_turn_deg)),
            "speed_m_s": s["speed_m_s"], "cadence_steps_per_min": s["cadence_steps_per_min"],
            "step_length_m": s["step_length_m"]}


def main(argv=None) -> int:
    ap = experiment_parser("start_ensemble", __doc__)
    ap.add_argument("sets", nargs="+")
    ap.add_argument("--duration", type=float, default=100.0)
    ap.add_argument("--members", type=int, default=17)
    ap.add_argument("--low", type=float, default=0.9957, help="lowest factor (the highest is 2 - low)")
    ap.add_argument("--max-turn-deg", type=float, default=45.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.members < 1 or not (0.9 <= a.low <= 1.0) or not (math.isfinite(a.duration) and a.duration > 0):
        ap.error("--members >= 1, --low in [0.9, 1] and a positive --duration are allowed")
    jobs = [(n, f, a.duration, a.max_turn_deg) for n in a.sets for f in factors(a.members, a.low)]
    rows = map_jobs(walk, jobs, a.workers)
    if a.json:
        print(json.dumps(rows, indent=1))
        return 0
    for name in a.sets:
        mine = [r for r in rows if r["set"] == name]
        print(f"{name}: {sum(r['walks'] for r in mine)} of {len(mine)} walks of {a.duration:g} s walk on")
        for r in mine:
            # the heading needs a 10 s window: shorter walks have none (None)
            turn = "-" if r["max_turn_deg"] is None else f"{r['max_turn_deg']:.0f} deg"
            what = (f"falls at {r['fall_time_s']:.1f} s" if r["fell"] else
                    f"turns {turn}" if not r["walks"] else f"walks ({turn})")
            print(f"  x {r['factor']:.5f}: {what}; last 10 s {r['cadence_steps_per_min']:.1f} steps/min, "
                  f"{r['step_length_m']:.3f} m, {r['speed_m_s']:.3f} m/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
