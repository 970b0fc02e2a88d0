"""Reports of a walk: the run manifest, the per-stride table, the summary, the stride figure."""
from __future__ import annotations

import datetime
import json
import math
import os
import pathlib
import secrets
import subprocess


def json_default(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    try:
        return float(x)
    except (TypeError, ValueError):
        return str(x)


def new_run_id() -> str:
    """A run's id: its UTC start time and 4 random hex digits (two runs in one second differ)."""
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y%m%dT%H%M%SZ") + "-" + secrets.token_hex(2)


def bag_folder(record: str | None) -> pathlib.Path:
    """Where a run's bag goes: ``--record DIR``, else ``bags/`` of the project (FLEXGAIT_ROOT or cwd)."""
    if record:
        return pathlib.Path(record)
    return pathlib.Path(os.environ.get("FLEXGAIT_ROOT", pathlib.Path.cwd())) / "bags"


def code_version() -> str:
    try:
        root = pathlib.Path(__file__).resolve()
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=root.parent, capture_output=True,
                             text=True, timeout=5)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def run_manifest(ps, model, args, run_id: str, schedule: list) -> dict:
    """What reproduces the run: parameters, model file (its full text), seed, schedule, code version."""
    return {
        "run_id": run_id,
        "runner": getattr(args, "runner", None),
        "pace": getattr(args, "pace", None),
        "duration_s": getattr(args, "duration", None),
        "seed": getattr(args, "seed", 0),
        "exact_links": bool(getattr(args, "exact_links", False)),
        "code_version": code_version(),
        "model": {"name": model.name, "path": str(model.path), "digest": model.digest(),
                  "sagittal": model.sagittal, "yaml": pathlib.Path(model.path).read_text()},
        "parameter_set": {"name": ps.name, "provenance": ps.provenance,
                          "spinal": dict(zip(ps.spinal.names, map(float, ps.spinal.to_vector()))),
                          "gains": dict(zip(ps.planner.names, map(float, ps.planner.to_vector()))),
                          "planner_constants": ps.planner.constants,
                          "control": ps.control.to_dict(),
                          # where and how its gait targets were interpolated (the schedule below
                          # holds what each resolved to)
                          "library": ps.library, "library_method": ps.library_method},
        "schedule": [{"t_s": c.t_s, "cadence": c.resolved.target_cadence,
                      "step_length": c.resolved.target_step_length, "control": c.control.to_dict()}
                     for c in schedule],
    }


def append_manifest(bag, update: dict) -> None:
    p = pathlib.Path(bag) / "manifest.json"
    if not p.exists():
        return
    doc = json.loads(p.read_text())
    doc.update(json.loads(json.dumps(update, default=json_default)))
    tmp = p.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(doc, indent=1))
    tmp.replace(p)


def _finite(x) -> bool:
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def stride_table(steps: list[dict]) -> str:
    rows = ["step   t [s]  leg  step length [m]  step time [s]  cadence [steps/min]  speed [m/s]"]
    for s in steps:
        st = s.get("step_time_s")
        cad = 60.0 / st if _finite(st) and st > 0 else float("nan")
        rows.append(f"{s['index']:4d} {s['t_s']:7.3f}  {'LR'[s['leg']]}    {s['step_length_m']:10.3f}   "
                    f"{st if _finite(st) else float('nan'):10.3f}   {cad:14.1f}   {s.get('speed_m_s', float('nan')):10.3f}")
    return "\n".join(rows)


def summary_text(s: dict) -> str:
    fell = s.get("fell")
    head = (f"FELL at {s.get('fall_time_s'):.2f} s ({s.get('fall_reason')})" if fell
            else "walked without falling" if fell is False else "run did not complete")

    def f(key, unit, fmt="{:.3f}"):
        v = s.get(key)
        return (fmt.format(v) + unit) if _finite(v) else "n/a"

    return (f"{head}; simulated {f('duration_s', ' s', '{:.2f}')}, distance {f('distance_m', ' m', '{:.2f}')}\n"
            f"last 10 s: cadence {f('cadence_steps_per_min', ' steps/min', '{:.1f}')}, step length "
            f"{f('step_length_m', ' m')}, speed {f('speed_m_s', ' m/s')} along +x, "
            f"{f('heading_speed_m_s', ' m/s')} along the heading\n"
            f"heading: direction of travel at most {f('max_turn_deg', ' deg', '{:.0f}')} off +x over any 10 s"
            f"{'; ' + str(s['recontacts']) + ' same-foot re-contacts (not counted as steps)' if s.get('recontacts') else ''}\n"
            f"bag: {s.get('bag') or 'not recorded'}")
