"""Evaluate the shipped parameter sets again with the code as it is, as their optimization did.

    python -m flexgait_bringup.experiments.recheck_sets [--sets a,b] [--workers 2] [--json]

Per set: the 20 s evaluation its provenance records (the same stage, target and switch-in
schedule, ``evaluation_config``) and the optimizer's check, the same evaluation over 100 s (no
fall, no turn of more than 45 degrees off +x). A table shows the new numbers against the recorded
ones (test_shipped_sets requires them equal to the last bit).
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import yaml

from ..optimize.evaluation import EvalConfig, evaluate
from ..parameter_set import ParameterSet, shipped_path
from . import map_jobs

KEYS = ("cost", "x_fall_m", "speed_m_s", "cadence_steps_per_min", "step_length_m", "d_steady")


def recorded_measures(prov: dict) -> dict:
    """The 20 s evaluation a set's provenance records (``measures_20s`` or ``measures``)."""
    return prov.get("measures_20s") or prov.get("measures") or {}


def evaluation_config(prov: dict, duration_s: float = 20.0) -> EvalConfig:
    """The evaluation a set was optimized with, from its provenance (stage, target, switch-in)."""
    tgt = prov.get("target") or {}
    sw = prov.get("switch_in") or {}
    return EvalConfig(stage=prov.get("stage", "self-selected"), duration_s=float(duration_s),
                      cadence_target=float(tgt.get("cadence_steps_per_min") or math.nan),
                      step_length_target=float(tgt.get("step_length_m") or math.nan),
                      switch_from=str(sw.get("from") or ""), switch_at_s=tuple(sw.get("at_s") or ()),
                      switch_with_rest=bool(sw.get("with_rest", False)))


def shipped_sets() -> list[str]:
    return sorted(p.stem for p in shipped_path("x").parent.glob("*.yaml"))


def _one_job(job) -> dict:
    return _one(*job)


def _one(name: str, check_s: float) -> dict:
    raw = yaml.safe_load(shipped_path(name).read_text())
    prov = raw["provenance"]
    ps = ParameterSet.load(name)
    r20 = evaluate(ps.to_vector(), evaluation_config(prov), ps)
    r100 = evaluate(ps.to_vector(), evaluation_config(prov, check_s), ps)
    turn = r100.max_turn_deg
    return {"set": name, "recorded": {k: recorded_measures(prov).get(k) for k in KEYS},
            "now": {k: getattr(r20, k) for k in KEYS} | {"fell": r20.fell, "error": r20.error},
            "check": {"duration_s": check_s, "fell": r100.fell, "fall_time_s": r100.fall_time_s,
                      "max_turn_deg": turn, "walks": bool(not r100.fell and not (math.isfinite(turn) and turn > 45.0)),
                      "x_fall_m": r100.x_fall_m}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m flexgait_bringup.experiments.recheck_sets",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--sets", default="", help="comma-separated set names (default: every shipped set)")
    ap.add_argument("--check-duration", type=float, default=100.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    names = [s for s in args.sets.split(",") if s] or shipped_sets()
    unknown = [n for n in names if n not in shipped_sets()]
    if unknown:
        print(f"recheck_sets: not a shipped set: {', '.join(unknown)}; shipped: {', '.join(shipped_sets())}",
              file=sys.stderr)
        return 2
    rows = map_jobs(_one_job, [(n, args.check_duration) for n in names], args.workers)
    if args.json:
        print(json.dumps(rows, indent=1, default=float))
    else:
        print("| set | 20 s cost: recorded -> now | speed [m/s] | cadence [steps/min] | step length [m] | "
              f"{args.check_duration:g} s check |")
        print("|---|---|---|---|---|---|")
        for r in rows:
            a, b, c = r["recorded"], r["now"], r["check"]
            verdict = (f"falls at {c['fall_time_s']:.1f} s" if c["fell"] else
                       f"turns {c['max_turn_deg']:.0f} deg" if not c["walks"] else
                       f"walks ({c['max_turn_deg']:.0f} deg)")
            same = "same bits" if all(a[k] == b[k] for k in KEYS) else ""
            print(f"| {r['set']} | {a['cost']:.4f} -> {b['cost']:.4f} {same} | {a['speed_m_s']:.3f} -> "
                  f"{b['speed_m_s']:.3f} | {a['cadence_steps_per_min']:.2f} -> {b['cadence_steps_per_min']:.2f} | "
                  f"{a['step_length_m']:.3f} -> {b['step_length_m']:.3f} | {verdict} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
