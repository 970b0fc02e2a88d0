"""Evaluate the shipped parameter sets again with the code as it is, as their optimization did.

    python -m flexgait_bringup.experiments.recheck_sets [--sets a,b] [--workers 2] [--json]
        [--write --why "what changed in the model"]

Per set: the 20 s evaluation its provenance records (the same stage, target and switch-in
schedule, ``evaluation_config``) and the optimizer's check, the same evaluation over 100 s (no
fall, no turn of more than 45 degrees off +x). A table shows the new numbers against the recorded
ones (test_shipped_sets requires them equal to the last bit).

After a deliberate model change, ``--write`` records the new 20 s evaluation and 100 s check in
each set's provenance (the previous ones kept under ``rechecked``, with the date, the code version
and ``--why``), so that test_shipped_sets holds again; a set that falls or turns in its check is
not rewritten (it must be re-optimized or retired), and the command then exits 1.
"""
from __future__ import annotations

import json
import math
import sys

import yaml

from ..optimize.evaluation import EvalConfig, evaluate
from ..parameter_set import ParameterSet, shipped_path
from . import experiment_parser, map_jobs, markdown_head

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
    return {"set": name, "eval20": r20.to_dict(), "eval_check": r100.to_dict(),
            "recorded": {k: recorded_measures(prov).get(k) for k in KEYS},
            "now": {k: getattr(r20, k) for k in KEYS} | {"fell": r20.fell, "error": r20.error},
            "check": {"duration_s": check_s, "fell": r100.fell, "fall_time_s": r100.fall_time_s,
                      "max_turn_deg": turn, "walks": bool(not r100.fell and not (math.isfinite(turn) and turn > 45.0)),
                      "x_fall_m": r100.x_fall_m}}


def main(argv=None) -> int:
    ap = experiment_parser("recheck_sets", __doc__)
    ap.add_argument("--sets", default="", help="comma-separated set names (default: every shipped set)")
    ap.add_argument("--check-duration", type=float, default=100.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write", action="store_true", help="record the new evaluations in the sets' provenance")
    ap.add_argument("--why", default="", help="with --write: the model change that made the re-check necessary")
    args = ap.parse_args(argv)
    if args.write and not args.why.strip():
        print("recheck_sets: --write needs --why \"the model change\" (it goes into each set's provenance)",
              file=sys.stderr)
        return 2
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
        print(markdown_head("set", "20 s cost: recorded -> now", "speed [m/s]", "cadence [steps/min]",
                            "step length [m]", f"{args.check_duration:g} s check"))
        for r in rows:
            a, b, c = r["recorded"], r["now"], r["check"]
            verdict = (f"falls at {c['fall_time_s']:.1f} s" if c["fell"] else
                       f"turns {c['max_turn_deg']:.0f} deg" if not c["walks"] else
                       f"walks ({c['max_turn_deg']:.0f} deg)")
            same = "same bits" if all(a[k] == b[k] for k in KEYS) else ""
            print(f"| {r['set']} | {a['cost']:.4f} -> {b['cost']:.4f} {same} | {a['speed_m_s']:.3f} -> "
                  f"{b['speed_m_s']:.3f} | {a['cadence_steps_per_min']:.2f} -> {b['cadence_steps_per_min']:.2f} | "
                  f"{a['step_length_m']:.3f} -> {b['step_length_m']:.3f} | {verdict} |")
    if args.write:
        refused = [r["set"] for r in rows if not r["check"]["walks"]]
        for r in rows:
            if r["set"] not in refused:
                write_recheck(r, args.why)
        if refused:
            print(f"recheck_sets: not rewritten, their check does not walk: {', '.join(refused)}", file=sys.stderr)
            return 1
    return 0


def write_recheck(row: dict, why: str) -> None:
    """Record a re-check in the set's file: the new 20 s evaluation where the provenance keeps its
    recorded one, the new check, and the previous ones under ``rechecked`` (newest first)."""
    import datetime
    import subprocess

    path = shipped_path(row["set"])
    text = path.read_text()
    head = "".join(line + "\n" for line in text.splitlines() if line.startswith("#"))
    raw = yaml.safe_load(text)
    prov = raw["provenance"]
    key = "measures_20s" if "measures_20s" in prov else "measures"
    try:
        version = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True,
                                 cwd=path.parent, timeout=10).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        version = "unknown"
    entry = {"date": datetime.date.today().isoformat(), "why": why, "code_version": version,
             f"previous_{key}": prov.get(key), "previous_check": prov.get("check")}
    prov["rechecked"] = [entry] + list(prov.get("rechecked") or [])
    prov[key] = {k: v for k, v in row["eval20"].items() if k != "wall_s"}
    prov["check"] = {k: v for k, v in row["eval_check"].items() if k != "wall_s"}
    if "cost_eq14_20s" in prov:
        prov["cost_eq14_20s"] = row["eval20"]["cost"]
    path.write_text(head + yaml.safe_dump(raw, sort_keys=False, allow_unicode=True))


if __name__ == "__main__":
    raise SystemExit(main())
