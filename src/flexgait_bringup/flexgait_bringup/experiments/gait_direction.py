"""Shift a set's control parameters along the original model's gait-space direction and walk.

    python -m flexgait_bringup.experiments.gait_direction SET [SET ...] [--along cadence|step_length]
        [--alphas -0.5,0.5] [--duration 60] [--workers 2] [--json] [--start-control ALPHA]

The original model's 98-point library (``basis_library_original.csv``) tells how its control
parameters change across gaits. A least-squares fit of each control parameter p on the measured
gait of each row, p = b0 + b_c cadence + b_s step_length, gives two directions in control space:
``cadence``, the change per +10 steps/min at the same step length (10 b_c), and ``step_length``,
the change per +0.1 m at the same cadence (0.1 b_s). A set shifted by ``alpha`` times a
direction is a guess at the same body's gait ``alpha`` x 10 steps/min (or x 0.1 m) away, a start
for a target search (``flexgait optimize --start-control``, which ``--start-control ALPHA`` prints).
Each shifted set walks from rest for ``--duration`` s; a shift outside a parameter's allowed range
is listed as refused. Deterministic: the same arguments print the same table.
"""
from __future__ import annotations

import argparse
import json
import math

import numpy as np

from flexgait_supraspinal.control_parameters import ControlParameters

from ..inprocess import InProcessRunner
from ..parameter_set import ParameterSet
from . import experiment_parser, map_jobs, markdown_head

AXES = {"cadence": 10.0, "step_length": 0.1}     # the unit of each direction [steps/min, m]


def directions(library_csv=None) -> dict[str, dict[str, float]]:
    """{axis: {control field: change per unit of the axis}} from the least-squares fit
    p = b0 + b_c cadence + b_s step_length over a library's rows (default: the original model's
    98, the shipped reference file); a unit is 10 steps/min for ``cadence`` and 0.1 m for
    ``step_length``."""
    from flexgait_supraspinal.library import load_library

    lib = load_library(library_csv)
    if len(lib.points) < 3:
        raise ValueError(f"{lib.path}: a fit on two gait measures needs at least 3 rows, got {len(lib.points)}")
    params = [pt.parameters.to_dict() for pt in lib.points]
    names = list(params[0])
    P = np.array([[p[n] for n in names] for p in params])
    G = np.array([[1.0, pt.cadence_steps_per_min, pt.step_length_m] for pt in lib.points])
    B = np.linalg.lstsq(G, P, rcond=None)[0]
    return {axis: {n: float(B[1 + i, j] * unit) for j, n in enumerate(names)}
            for i, (axis, unit) in enumerate(AXES.items())}


def shifted(control: ControlParameters, direction: dict[str, float], alpha: float) -> ControlParameters:
    """``control`` + ``alpha`` x ``direction``; ControlParameterError (naming the field and its range)
    if a shifted value leaves its allowed range."""
    c = control.to_dict()
    return ControlParameters(**{n: c[n] + alpha * direction.get(n, 0.0) for n in c})


def walk(job) -> dict:
    name, axis, alpha, duration_s, max_turn_deg = job
    ps = ParameterSet.load(name)
    row = {"set": name, "along": axis, "alpha": alpha}
    try:
        ps.control = shifted(ps.control, directions()[axis], alpha)
    except ValueError as exc:
        return {**row, "refused": str(exc)}
    res = InProcessRunner(ps).run(duration_s)
    s = res.summary()
    turn = s["max_turn_deg"]
    return {**row, "fell": res.fell, "fall_time_s": res.fall_time_s if res.fell else None, "max_turn_deg": turn,
            "walks": bool(not res.fell and not (turn is not None and turn > max_turn_deg)),
            "cadence_steps_per_min": s["cadence_steps_per_min"], "step_length_m": s["step_length_m"],
            "speed_m_s": s["speed_m_s"]}


def _alphas(text: str) -> list[float]:
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--alphas: {text!r} is not a comma-separated list of numbers")
    if not values or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"--alphas: {text!r}: finite numbers expected")
    return values


def main(argv=None) -> int:
    ap = experiment_parser("gait_direction", __doc__)
    ap.add_argument("sets", nargs="+")
    ap.add_argument("--along", choices=sorted(AXES), default="cadence")
    ap.add_argument("--alphas", type=_alphas, default=[-0.5, 0.5],
                    help="shifts in units of the direction (10 steps/min or 0.1 m), comma-separated")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--max-turn-deg", type=float, default=45.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--start-control", type=float, default=None, metavar="ALPHA",
                    help="print the `flexgait optimize --start-control` flags of the first set shifted by ALPHA; "
                         "walk nothing")
    a = ap.parse_args(argv)
    if not (math.isfinite(a.duration) and a.duration > 0):
        ap.error(f"--duration: {a.duration} is not allowed (a positive number of seconds)")
    d = directions()[a.along]
    if a.start_control is not None:
        c = shifted(ParameterSet.load(a.sets[0]).control, d, a.start_control).to_dict()
        print(" ".join(f"--start-control {n}={c[n]:.9g}" for n in c if d.get(n, 0.0) != 0.0))
        return 0
    jobs = [(n, a.along, alpha, a.duration, a.max_turn_deg) for n in a.sets for alpha in a.alphas]
    rows = map_jobs(walk, jobs, a.workers)
    if a.json:
        print(json.dumps({"direction": d, "rows": rows}, indent=1))
        return 0
    unit = "10 steps/min" if a.along == "cadence" else "0.1 m"
    print(f"direction per {unit} of the original library's fit: "
          + ", ".join(f"{n} {v:+.4g}" for n, v in d.items() if v != 0.0))
    print(markdown_head("set", "alpha", "result", "cadence [steps/min]", "step length [m]", "speed [m/s]"))
    for r in rows:
        if "refused" in r:
            print(f"| {r['set']} | {r['alpha']:+g} | refused: {r['refused']} | | | |")
            continue
        what = "walks" if r["walks"] else (f"falls at {r['fall_time_s']:.1f} s" if r["fell"]
                                           else f"turns {r['max_turn_deg']:.0f} deg")
        print(f"| {r['set']} | {r['alpha']:+g} | {what} | {r['cadence_steps_per_min']:.1f} | "
              f"{r['step_length_m']:.3f} | {r['speed_m_s']:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
