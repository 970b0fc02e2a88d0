"""Drive flexgait's plant with the original's own muscle stimulations, open loop, from the
original's state: does the body (MuJoCo, the muscles, the contact at the tick) move as the
original's does under the same commands?

    python tools/original_model/replay.py [--row N] [--duration 3.5] [--window 0.1] [--starts 0.25]

The original walks (its generated code, RK4 at --dt) and is logged once per flexgait tick: its
Simscape state, activations, fibre lengths and its stimulation averaged over the tick (cached in
--cache). Then, from each window start t0, flexgait's plant is put into the original's state
(Plant.set_state) and ticked with the logged stimulations; the table gives how far it has moved
from the original after 20, 50 and 100 ms (largest joint-angle difference, trunk position and
pitch). A plant that is the original's stays close for a window much shorter than the gait's
instability grows; where it parts, the phase of the gait says which part of the body to look at.

--controller: the other half. flexgait's whole nervous system (cord and planner, in-process)
runs with the plant held on the original's trajectory (after every tick the plant is put into the
original's state of that time), and the stimulation it sends each tick is compared with the
original's: per --every seconds, the largest difference of any muscle's mean stimulation and the
RMS over all muscles.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from original import OriginalModel, internal_angles, mujoco_state, simscape_state  # noqa: E402

JOINTS = ["hip_l", "abd_l", "knee_l", "ankle_l", "hip_r", "abd_r", "knee_r", "ankle_r"]


def log_original(om, duration, dt, tick):
    """The original's state at every tick, and its stimulation averaged over each tick."""
    per = int(round(tick / dt))
    n = int(round(duration / tick))
    out = {k: [] for k in ("t", "simscape", "A", "l_ce", "stim")}

    def snap():
        out["t"].append(om.time)
        out["simscape"].append(om.simscape())
        out["A"].append(np.r_[om.signal("kechf2ivsi"), om.signal("lrzue3yrkc")])
        out["l_ce"].append(np.r_[om.signal("pkuadbdmxx"), om.signal("lx5byknqr0")])
    snap()
    for _ in range(n):
        acc = np.zeros(22)
        for _ in range(per):
            if om.step(dt):
                return {k: np.array(v) for k, v in out.items()}, True
            acc += np.r_[om.signal("kxslemvzfa"), om.signal("cwowbdqa5y")]
        out["stim"].append(acc / per)
        snap()
    return {k: np.array(v) for k, v in out.items()}, False


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--row", type=int, default=None, help="basis gait of the original library (1-98)")
    ap.add_argument("--duration", type=float, default=3.5)
    ap.add_argument("--dt", type=float, default=1e-5, help="RK4 step of the original [s]")
    ap.add_argument("--window", type=float, default=0.1)
    ap.add_argument("--starts", type=float, default=0.25, help="spacing of the window starts [s]")
    ap.add_argument("--tick", type=float, default=None, help="flexgait's tick [s] (default: the model file's)")
    ap.add_argument("--cache", default=None, help="npz of the original's log (written if missing)")
    ap.add_argument("--controller", action="store_true", help="compare the nervous system instead of the body")
    ap.add_argument("--every", type=float, default=0.25, help="--controller: table rows every this many seconds")
    ap.add_argument("--dump", default=None, help="--controller: save both stimulations (npz)")
    ap.add_argument("--exact-links", action="store_true", help="--controller: no descending and efferent delay "
                    "(Pathways.exact)")
    args = ap.parse_args(argv)

    from compare import basis_gait
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_sim.plant import Plant

    ps = ParameterSet.reference()
    om = OriginalModel()
    rtp = {}
    if args.row is not None:
        ps, rtp = basis_gait(ps, args.row)
    from flexgait_common.delays import Pathways

    runner = InProcessRunner(ps, pathways=Pathways.exact() if args.exact_links else None)
    tick0 = runner.plant.dt
    cache = pathlib.Path(args.cache) if args.cache else None
    if cache and cache.exists():
        log = dict(np.load(cache))
        stopped = bool(log.pop("stopped"))
    else:
        om.set_parameters(**rtp)
        om.start(simscape_state(runner.plant))
        log, stopped = log_original(om, args.duration, args.dt, tick0)
        if cache:
            np.savez(cache, stopped=stopped, **log)
    n_log = len(log["t"])
    print(f"# the original: {'stops' if stopped else 'walks'} to {log['t'][-1]:.3f} s; flexgait tick {tick0 * 1e3:g} ms")

    if args.controller:
        return compare_controller(runner, log, args.every, args.dump)
    overrides = {"world": {"timestep_s": args.tick}} if args.tick else None
    from flexgait_sim.params import load_model
    plant = Plant(load_model("human_3d", overrides=overrides) if overrides else "human_3d")
    plant.push_enabled = False
    sub = int(round(tick0 / plant.dt))
    marks = [0.02, 0.05, args.window]
    print("| t0 [s] | " + " | ".join(f"after {m * 1e3:.0f} ms: joint [deg], trunk x/z [mm], pitch [deg]" for m in marks) + " |")
    print("|---|" + "---|" * len(marks))
    t0 = args.starts
    while True:
        k0 = int(round(t0 / tick0))
        kw = int(round(args.window / tick0))
        if k0 + kw >= n_log:
            break
        qpos, qvel = mujoco_state(plant, log["simscape"][k0])
        plant.set_state(qpos, qvel, log["A"][k0], log["l_ce"][k0], t0)
        cells = []
        for k in range(1, kw + 1):
            for _ in range(sub):
                plant.tick(log["stim"][k0 + k - 1])
            if plant.fallen:
                cells.append(f"falls: {plant.fallen}")
                break
            if any(abs(k * tick0 - m) < 1e-9 for m in marks):
                so = log["simscape"][k0 + k]
                dphi = np.degrees(plant.phi - internal_angles(so))
                j = int(np.argmax(np.abs(dphi)))
                mine = simscape_state(plant)
                dx, dz = (mine[0] - so[0]) * 1e3, (mine[1] - so[1]) * 1e3
                pitch = np.degrees(_pitch(mine[3:7]) - _pitch(so[3:7]))
                cells.append(f"{dphi[j]:+.2f} ({JOINTS[j]}), {dx:+.1f}/{dz:+.1f}, {pitch:+.2f}")
        print(f"| {t0:.2f} | " + " | ".join(cells) + " |", flush=True)
        t0 += args.starts
    return 0


def compare_controller(runner, log, every, dump=None):
    """The nervous system on the original's trajectory: the stimulation it applies each tick
    against the original's (its mean over the same tick)."""
    plant = runner.plant
    names = plant.layout.muscles
    n_log = len(log["t"])
    applied = []

    def hold_on_original(run, sample):
        k = run.plant.tick_index
        applied.append(run.plant.stimulation.copy())
        if k < n_log:
            qpos, qvel = mujoco_state(run.plant, log["simscape"][k])
            run.plant.set_state(qpos, qvel, log["A"][k], log["l_ce"][k], k * run.plant.dt)

    runner.run((n_log - 1) * plant.dt, on_tick=hold_on_original, stop_on_fall=False)
    mine = np.array(applied)
    theirs = log["stim"][:len(mine)]
    if dump:
        np.savez(dump, flexgait=mine, original=theirs, muscles=np.array(names))
    per = int(round(every / plant.dt))
    print("| t [s] | largest mean difference (muscle): flexgait - original | RMS over muscles and ticks |")
    print("|---|---|---|")
    for k0 in range(0, len(mine) - per + 1, per):
        d = mine[k0:k0 + per] - theirs[k0:k0 + per]
        m = d.mean(axis=0)
        j = int(np.argmax(np.abs(m)))
        print(f"| {k0 * plant.dt:.2f}-{(k0 + per) * plant.dt:.2f} | {m[j]:+.3f} ({names[j]}; original "
              f"{theirs[k0:k0 + per, j].mean():.3f}) | {np.sqrt(np.mean(d ** 2)):.3f} |", flush=True)
    return 0


def _pitch(q):
    """Forward lean of the trunk [rad] from a Simscape quaternion (rotation about its z, right)."""
    w, x, y, z = q
    return -np.arcsin(np.clip(2 * (w * z + x * y), -1, 1))


if __name__ == "__main__":
    sys.exit(main())
