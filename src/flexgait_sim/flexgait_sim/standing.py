"""Quiet standing under a constant stimulation pattern: a first check that muscles and contacts
make sense (no reflexes, no planner; only the muscles' intrinsic stiffness and damping).

``python -m flexgait_sim.standing --search`` runs a small CMA-ES search for a constant,
left-right symmetric pattern of 11 stimulation levels that keeps the 3D body standing, and
writes it to ``config/standing_pattern.yaml``; ``python -m flexgait_sim.standing`` replays it.
"""
from __future__ import annotations

import argparse
import math
import pathlib
import time
from importlib import resources

import numpy as np
import yaml

from .plant import Plant

PATTERN_FILE = pathlib.Path(str(resources.files("flexgait_sim") / "config" / "standing_pattern.yaml"))


def standing_posture(knee_deg: float = 170.0, ankle_deg: float = 90.0, hip_deg: float = 180.0) -> dict:
    """Internal joint angles [rad] of a symmetric upright posture (knees slightly flexed)."""
    return {f"{j}_{leg}": math.radians(v) for leg in "lr"
            for j, v in (("hip_flex", hip_deg), ("hip_abd", 0.0), ("knee", knee_deg), ("ankle", ankle_deg))}


def reset_standing(plant: Plant, posture: dict | None = None) -> None:
    """Upright trunk at rest, feet flat on the ground, no initial push."""
    plant.reset(joint_angles=posture or standing_posture(), trunk_velocity=[0.0, 0.0, 0.0],
                trunk_position=[0.0, 0.0, 1.4], trunk_rpy=[0.0, 0.0, 0.0], place_on_ground=True, push=False)


def standing_time(plant: Plant, stim11, duration_s: float = 5.0, posture: dict | None = None) -> tuple[float, float]:
    """Simulate quiet standing with the per-leg pattern ``stim11`` held on both legs.

    Returns (time standing before a fall or ``duration_s``, mean trunk-height drop [m]).
    """
    stim = np.tile(np.asarray(stim11, float), 2)
    reset_standing(plant, posture)
    z0 = plant.body_point("trunk_ref")[2]
    n = int(round(duration_s / plant.dt))
    drop = 0.0
    for _ in range(n):
        sample = plant.tick(stim)
        drop += z0 - sample[plant.afferent_layout.trunk_pos][2]
        if plant.fallen:
            break
    return plant.time, drop / max(plant.tick_index, 1)


def search(duration_s: float = 6.0, generations: int = 150, seed: int = 1) -> dict:
    """CMA-ES over the 11 stimulation levels (log scale) and the posture (hip, knee, ankle) for
    the longest, stillest stand; the score asks for ``duration_s`` (longer than the 5 s check)."""
    import cma

    plant = Plant()
    lo = np.r_[np.full(11, math.log(0.001)), 160.0, 75.0, 165.0]
    hi = np.r_[np.zeros(11), 175.0, 110.0, 200.0]
    x0 = np.r_[np.full(11, math.log(0.08)), 170.0, 90.0, 180.0]
    if PATTERN_FILE.exists():  # start from the current pattern
        stim, _ = load_pattern()
        pd = yaml.safe_load(PATTERN_FILE.read_text())["posture_deg"]
        x0 = np.r_[np.log(np.maximum(stim, 0.001)), pd["knee"], pd["ankle"], pd["hip_flex"]]
    scale = hi - lo

    def decode(z):
        x = lo + np.clip(z, 0.0, 1.0) * scale
        return np.exp(x[:11]), standing_posture(knee_deg=x[11], ankle_deg=x[12], hip_deg=x[13]), x[11:]

    def cost(z):
        stim, posture, _ = decode(z)
        t, drop = standing_time(plant, stim, duration_s, posture)
        return (duration_s - t) * 100.0 + abs(drop)

    es = cma.CMAEvolutionStrategy((x0 - lo) / scale, 0.15, {"seed": seed, "maxiter": generations, "verbose": -9,
                                                          "bounds": [0.0, 1.0]})
    t0 = time.time()
    while not es.stop():
        zs = es.ask()
        es.tell(zs, [cost(z) for z in zs])
        print(f"gen {es.countiter}: best cost {es.result.fbest:.4f}", flush=True)
        if es.result.fbest < 0.02:
            break
    stim, posture, ang = decode(es.result.xbest)
    t, drop = standing_time(plant, stim, duration_s, posture)
    return {"stimulation": {m: float(v) for m, v in zip(plant.layout.muscle_types, stim)},
            "posture_deg": {"hip_flex": float(ang[2]), "hip_abd": 0.0, "knee": float(ang[0]), "ankle": float(ang[1])},
            "found_by": f"CMA-ES (pycma), seed {seed}, {es.countevals} evaluations, {time.time() - t0:.0f} s",
            "standing_time_s": float(t), "mean_trunk_drop_m": float(drop), "duration_s": duration_s}


def load_pattern(path: pathlib.Path = PATTERN_FILE) -> tuple[np.ndarray, dict]:
    data = yaml.safe_load(path.read_text())
    from .params import load_model

    types = [m.name for m in load_model().muscles]
    stim = np.array([data["stimulation"][m] for m in types])
    pd = data["posture_deg"]
    return stim, standing_posture(knee_deg=pd["knee"], ankle_deg=pd["ankle"], hip_deg=pd["hip_flex"])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--search", action="store_true", help="search a new pattern and write it")
    ap.add_argument("--search-duration", type=float, default=6.0, help="standing time the search aims for [s]")
    ap.add_argument("--generations", type=int, default=150)
    ap.add_argument("--duration", type=float, default=5.0, help="replay duration [s]")
    args = ap.parse_args()
    if args.search:
        result = search(args.search_duration, args.generations)
        PATTERN_FILE.write_text("# Constant stimulation pattern (both legs) with which the 3D body stands.\n"
                                "# Written by `python -m flexgait_sim.standing --search`.\n"
                                + yaml.safe_dump(result, sort_keys=False))
        print(yaml.safe_dump(result, sort_keys=False))
    stim, posture = load_pattern()
    t, drop = standing_time(Plant(), stim, args.duration, posture)
    print(f"stood {t:.3f} s of {args.duration} s, mean trunk drop {drop * 1000:.1f} mm")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
