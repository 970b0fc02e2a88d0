"""Gaits no optimization learned: what a library's interpolation gives, from rest and switched into.

    python -m flexgait_bringup.experiments.library_targets --library FILE \\
        --targets 110:0.68,108:0.62,105:0.65 [--set self_selected] [--times 8:38:2] [--json]

For each target (cadence in steps/min : step length in m) the library's interpolation (the
original method, as a target gait command uses it) gives a control section; with the spinal
parameters and gains of ``--set`` it is walked
* from rest for ``--duration`` s (in-process): fell or not, largest turn off +x over any 10 s,
  and the gait over the last 10 s, against the target;
* as a live switch from ``--set`` at each of ``--times`` (default 2 s transition), as
  ``switch_robustness`` does: how many walk on to the end without turning more than 45 degrees.
Deterministic: the same arguments print the same table.
"""
from __future__ import annotations

import json
import os
import sys

from ..inprocess import InProcessRunner
from ..parameter_set import ParameterSet, ParameterSetError
from . import experiment_parser, markdown_head, switch_robustness


def _targets(text: str) -> list[tuple[float, float]]:
    out = []
    for item in text.split(","):
        c, s = item.split(":")
        out.append((float(c), float(s)))
    return out


def evaluate(base: ParameterSet, library, cadence: float, step_length: float, times, transition_s=2.0,
             duration_s=100.0, max_turn_deg=45.0, workers=1) -> dict:
    """One target: the from-rest walk and the live switches (see the module docstring)."""
    res = library.interpolate(cadence, step_length, method=base.library_method)
    ps = ParameterSet(spinal=base.spinal, planner=base.planner, control=res.parameters,
                      name=f"target_{cadence:g}_{step_length:g}", library=base.library,
                      library_method=base.library_method)
    walk = InProcessRunner(ps).run(duration_s)
    s = walk.summary()
    turn = s.get("max_turn_deg")
    rows = switch_robustness.run(base, ps, times, [transition_s], duration_s=duration_s,
                                 max_turn_deg=max_turn_deg, workers=workers)
    return {"cadence_target": cadence, "step_length_target": step_length,
            "rest_fell": bool(walk.fell), "rest_end_s": walk.duration_s, "rest_max_turn_deg": turn,
            "rest_walks": (not walk.fell) and (turn is None or turn <= max_turn_deg),
            "rest_cadence": s.get("cadence_steps_per_min"), "rest_step_length_m": s.get("step_length_m"),
            "rest_speed_m_s": s.get("speed_m_s"),
            "switches_ok": sum(r["ok"] for r in rows), "switches": len(rows)}


def main(argv=None) -> int:
    p = experiment_parser("library_targets", __doc__)
    p.add_argument("--library", default=None, help="library CSV (default: the one --set names)")
    p.add_argument("--set", dest="base", default="self_selected")
    p.add_argument("--targets", required=True, help="CADENCE:STEP_LENGTH,... (steps/min : m)")
    p.add_argument("--times", default="8:38:2", help="switch times [s]: A:B:STEP or a comma list")
    p.add_argument("--transition", type=float, default=2.0)
    p.add_argument("--duration", type=float, default=100.0)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    try:
        base = ParameterSet.load(args.base)
    except ParameterSetError as e:
        print(f"library_targets: {e}", file=sys.stderr)
        return 2
    from flexgait_supraspinal.library import GaitLibrary

    library = GaitLibrary.load(args.library) if args.library else base.gait_library()
    times = switch_robustness.parse_times(args.times)
    from flexgait_supraspinal.library import GaitTargetError

    rows = []
    for c, s in _targets(args.targets):
        try:
            rows.append(evaluate(base, library, c, s, times, args.transition, args.duration, workers=args.workers))
        except GaitTargetError as e:      # outside the covered region: said, not walked
            rows.append({"cadence_target": c, "step_length_target": s, "refused": str(e)})
    if args.json:
        print(json.dumps({"library": str(library.path), "rows": rows}))
        return 0
    print(f"library {library.path} ({len(library)} points), set {base.name}")
    print(markdown_head("target", "from rest", "last 10 s: cadence, step length, speed", "switches that walk on"))
    for r in rows:
        if "refused" in r:
            print(f"| {r['cadence_target']:g}, {r['step_length_target']:g} | outside the library's region | - | - |")
            continue
        if r["rest_fell"]:
            rest = f"falls at {r['rest_end_s']:.1f} s"
        else:
            rest = f"{'walks' if r['rest_walks'] else 'turns'} ({r['rest_max_turn_deg']:.0f} deg)"
        gait = (f"{r['rest_cadence']:.1f}, {r['rest_step_length_m']:.3f} m, {r['rest_speed_m_s']:.3f} m/s"
                if r["rest_walks"] else "-")
        print(f"| {r['cadence_target']:g}, {r['step_length_target']:g} | {rest} | {gait} | "
              f"{r['switches_ok']}/{r['switches']} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
