"""``flexgait optimize``: CMA-ES on the walking model (paper section 3; MODEL_REFERENCE 6).

    flexgait optimize --stage self-selected --generations 200 --out self_selected.yaml
    flexgait optimize --stage target --cadence 115 --step-length 0.75 --from self_selected.yaml --out t115.yaml
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import pathlib
import sys
import time


def add_arguments(p) -> None:
    p.add_argument("--stage", choices=["self-selected", "target"], required=True,
                   help="self-selected: all 43 parameters, eq. 14; target: the 8 control parameters, eq. 15")
    p.add_argument("--cadence", type=float, help="target cadence [steps/min] (stage target)")
    p.add_argument("--step-length", type=float, help="target step length [m] (stage target)")
    p.add_argument("--from", dest="start", default=None, help="starting parameter set (default: shipped default)")
    p.add_argument("--start-control", action="append", default=[], metavar="NAME=VALUE",
                   help="change one control parameter of the starting set before the search (repeatable), e.g. "
                        "swing_duration_s=0.58: a start shifted toward another gait, reproducible from the command line")
    p.add_argument("--workers", type=int, default=None, help="parallel evaluations (default: all cores)")
    p.add_argument("--ray-address", default=None, help="evaluate on Ray: 'local' or a cluster address")
    p.add_argument("--generations", type=int, default=100)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--sigma", type=float, default=0.1, help="initial CMA step size, in units of each search box")
    p.add_argument("--popsize", type=int, default=None, help="CMA population (default 4 + 3 ln n)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated seconds per evaluation (default 20)")
    p.add_argument("--check-duration", type=float, default=100.0,
                   help="a candidate becomes the result only if it also walks this many simulated seconds "
                        "without falling (default 100, as the paper's accepted sets; 0 turns the check off)")
    p.add_argument("--max-turn-deg", type=float, default=45.0,
                   help="the check also refuses a walk whose direction of travel over any 10 s leaves +x by "
                        "more than this (default 45 deg): eqs. 14-15 measure speed along the body's heading, "
                        "so a model that walks in circles would otherwise pass")
    p.add_argument("--switch-from", default=None, metavar="SET",
                   help="stage target: switch-in evaluations; walk with SET, switch to the candidate at each "
                        "--switch-at time, measure --duration s after each switch; the worst switch counts")
    p.add_argument("--switch-at", default="9,13,17", metavar="T1,T2,...",
                   help="switch times [s] of the switch-in evaluations (default 9,13,17)")
    p.add_argument("--switch-with-rest", action="store_true",
                   help="with --switch-from: the candidate's own walk from rest is one more run of the worst-of "
                        "(the set must meet its target from rest and be reachable by a switch)")
    p.add_argument("--check-all-switches", action="store_true",
                   help="with --switch-from: the check walks --check-duration s after every --switch-at time "
                        "(and from rest with --switch-with-rest), not only after the first")
    p.add_argument("--check-ensemble", type=int, default=0, metavar="N",
                   help="the check also walks N (even) more times with the initial speed scaled by factors "
                        "spread evenly over +-0.5 %% (it acts in the first second only), and every walk must pass: "
                        "a gait that walks on one rounding of its start and falls on another is refused "
                        "(not with --switch-from, whose walks start from the other set)")
    p.add_argument("--check-periods", type=int, default=0, metavar="N",
                   help="the check also walks the candidate 10 s at its planner period and at half and double "
                        "it, each with the initial speed x 1 and x N (even) factors over +-0.5 %%, and refuses it "
                        "if the halved or doubled period has more falls or moves the ensemble mean of cadence by "
                        "more than 2 steps/min or of the heading speed by more than 0.02 m/s, one standard error "
                        "of the difference added (the gait must not "
                        "hang on the planner's discretization; docs/PLANNER.md). The walks start from rest: with "
                        "--switch-from only together with --switch-with-rest")
    p.add_argument("--resume", action="store_true", help="continue from OUT.ckpt")
    p.add_argument("--target-cost", type=float, default=None, help="stop once the best cost is at or below this")
    p.add_argument("--model", default="human_3d")
    p.add_argument("--sagittal", action="store_true", help="optimize the sagittal-plane variant")
    p.add_argument("--out", required=True, help="result parameter-set file (.yaml)")


def ensemble_factors(n: int) -> list[float]:
    """``n`` (even) initial-speed factors spread evenly over [0.995, 1.005], ends included; an even
    count leaves 1 itself, the nominal walk, out."""
    if n <= 0:
        return []
    if n % 2:
        raise ValueError(f"ensemble_factors: {n} is odd; an even count keeps the nominal walk out")
    return [0.995 + 0.01 * k / (n - 1) for k in range(n)]


def _turned(r, max_turn_deg: float) -> bool:
    """Whether a check walk turned more than ``max_turn_deg`` off +x over some 10 s."""
    return math.isfinite(r.max_turn_deg) and r.max_turn_deg > max_turn_deg


def _check_ensemble(check_objective, z, n: int, max_turn_deg: float, nominal):
    """(every perturbed walk passes, the first failing walk's result or ``nominal``)."""
    from ..optimize.evaluation import evaluate

    ps = check_objective.parameter_set(z)
    c0 = ps.control
    for f in ensemble_factors(n):
        ps.control = c0.replace(initial_speed_m_s=c0.initial_speed_m_s * f)
        r = evaluate(ps.to_vector(), check_objective.cfg, check_objective.base)
        if r.fell or _turned(r, max_turn_deg):
            print(f"  check ensemble: v_init x {f:.4f} fails", flush=True)
            return False, r
    return True, nominal


def _check_periods(check_objective, z, n: int, nominal, verdicts: dict, run=None):
    """(the gait passes the planner-period check, ``nominal``); the verdict goes into ``verdicts``;
    ``run(fn, jobs)`` maps the check's walks (the backend's, whose workers wait between generations)."""
    from ..optimize.rate_check import SELECTION_SE_FACTOR, rate_check

    v = rate_check(check_objective.parameter_set(z), ensemble_factors(n), run=run, se_factor=SELECTION_SE_FACTOR)
    verdicts[z.tobytes()] = {"members_per_period": n + 1, "se_factor": SELECTION_SE_FACTOR, **v.to_dict()}
    d = ", ".join(f"{p * 1e3:g} ms {v.d_cadence[p]:+.2f} steps/min {v.d_heading_speed_m_s[p]:+.4f} m/s"
                  for p in v.d_cadence)
    print(f"  check periods ({n + 1} walks each): {'passes' if v.ok else 'fails: ' + v.reason} ({d}; falls "
          + ", ".join(f"{p * 1e3:g} ms {f}/{m}" for p, (f, m) in v.falls.items()) + ")", flush=True)
    return v.ok, nominal


def main(args) -> int:
    from ..optimize.backends import make_backend
    from ..optimize.cmaes import CMAOptimizer, convergence_plot
    from ..optimize.evaluation import EvalConfig
    from ..optimize.layout import StageLayout
    from ..optimize.objective import WalkObjective
    from ..parameter_set import ParameterSet, ParameterSetError
    from ..report import code_version
    from .walk import default_parameter_set
    from flexgait_supraspinal.control_parameters import ControlParameterError

    version = code_version()      # the code the run started with (the tree may change while it runs)
    out = pathlib.Path(args.out)
    if out.suffix not in (".yaml", ".yml"):
        print("flexgait optimize: --out must name a .yaml file", file=sys.stderr)
        return 2
    if args.stage == "target":
        for name, v, lo, hi in (("--cadence", args.cadence, 30, 250), ("--step-length", args.step_length, 0.1, 2.0)):
            if v is None or not math.isfinite(v) or not lo <= v <= hi:
                print(f"flexgait optimize: {name}: {v} is not allowed for stage target (a number in [{lo}, {hi}])",
                      file=sys.stderr)
                return 2
    try:
        start = ParameterSet.load(args.start or default_parameter_set())
    except ParameterSetError as exc:
        print(f"flexgait optimize: {exc}", file=sys.stderr)
        return 2
    started_from = str(args.start or "default")
    if args.start_control:
        changes = {}
        for item in args.start_control:
            name, _, value = item.partition("=")
            try:
                changes[name.strip()] = float(value)
            except ValueError:
                print(f"flexgait optimize: --start-control: '{item}' is not allowed (NAME=VALUE, a control parameter "
                      f"name and a number)", file=sys.stderr)
                return 2
        try:
            start.control = start.control.replace(**changes)
        except (ControlParameterError, ValueError) as exc:
            print(f"flexgait optimize: --start-control: {exc}", file=sys.stderr)
            return 2
        started_from += " with " + ", ".join(f"{k}={v!r}" for k, v in changes.items())
    switch_at: tuple = ()
    frozen: tuple = ()
    if args.switch_from:
        try:
            switch_at = tuple(float(x) for x in args.switch_at.split(","))
            if not switch_at or not all(math.isfinite(t) and t > 0 for t in switch_at):
                raise ValueError
        except ValueError:
            print(f"flexgait optimize: --switch-at: '{args.switch_at}' is not allowed (comma-separated times > 0 s)",
                  file=sys.stderr)
            return 2
        try:
            frm = ParameterSet.load(args.switch_from)
        except ParameterSetError as exc:
            print(f"flexgait optimize: --switch-from: {exc}", file=sys.stderr)
            return 2
        if args.stage != "target" or not frm.same_body_and_gains(start):
            print("flexgait optimize: --switch-from needs stage target and a set with the same body, spinal and "
                  "planner sections as --from (a live switch changes the control section only)", file=sys.stderr)
            return 2
        frozen = ("control.initial_speed_m_s",)
    elif args.switch_with_rest:
        print("flexgait optimize: --switch-with-rest needs --switch-from SET", file=sys.stderr)
        return 2
    if args.check_all_switches and not args.switch_from:
        print("flexgait optimize: --check-all-switches needs --switch-from SET", file=sys.stderr)
        return 2
    if args.check_ensemble and (args.switch_from or args.check_ensemble < 0 or args.check_ensemble % 2
                                or not args.check_duration):
        print(f"flexgait optimize: --check-ensemble: {args.check_ensemble} is not allowed here (an even count "
              f">= 0, with the check on and without --switch-from)", file=sys.stderr)
        return 2
    if args.check_periods and ((args.switch_from and not args.switch_with_rest) or args.check_periods < 0
                               or args.check_periods % 2 or not args.check_duration):
        print(f"flexgait optimize: --check-periods: {args.check_periods} is not allowed here (an even count "
              f">= 0, with the check on, and with --switch-from only with --switch-with-rest: it walks the "
              f"candidate from rest)", file=sys.stderr)
        return 2
    if args.check_periods:
        from ..optimize.rate_check import check_periods_of
        try:
            check_periods_of(start)
        except ValueError as exc:
            print(f"flexgait optimize: --check-periods: {exc}", file=sys.stderr)
            return 2
    cfg = EvalConfig(stage=args.stage, duration_s=args.duration, model=args.model, sagittal=args.sagittal,
                     cadence_target=args.cadence if args.cadence else float("nan"),
                     step_length_target=args.step_length if args.step_length else float("nan"),
                     switch_from=str(args.switch_from or ""), switch_at_s=switch_at,
                     switch_with_rest=bool(args.switch_with_rest))
    layout = StageLayout.build(args.stage, start, frozen=frozen)
    objective = WalkObjective(cfg, start, layout)
    if not (math.isfinite(args.check_duration) and args.check_duration >= 0):
        print(f"flexgait optimize: --check-duration: {args.check_duration} is not allowed (seconds >= 0)",
              file=sys.stderr)
        return 2
    checks: dict = {}
    period_verdicts: dict = {}
    accept = None
    if args.check_duration > 0:
        # a switch-in optimization checks the first switch (or, with --check-all-switches, every
        # one): check_duration s of walking after it
        check_at = cfg.switch_at_s if args.check_all_switches else cfg.switch_at_s[:1]
        check_objective = WalkObjective(dataclasses.replace(cfg, duration_s=args.check_duration,
                                                            switch_at_s=check_at), start, layout)

        def accept(z, result):
            if result.fell:      # a fall in the evaluation is a fall; nothing to check
                return True
            r = check_objective(z)
            checks[z.tobytes()] = r
            turned = _turned(r, args.max_turn_deg)
            ok = not r.fell and not turned
            if ok and args.check_ensemble:
                ok, r = _check_ensemble(check_objective, z, args.check_ensemble, args.max_turn_deg, r)
                checks[z.tobytes()] = r
                turned = _turned(r, args.max_turn_deg)
            period_fail = False
            if ok and args.check_periods:
                ok, r = _check_periods(check_objective, z, args.check_periods, r, period_verdicts, backend.run)
                period_fail = not ok
            verdict = (f"falls at {r.fall_time_s:.1f} s" if r.fell else
                       f"turns {r.max_turn_deg:.0f} deg off +x" if turned else
                       f"walks (at most {r.max_turn_deg:.0f} deg off +x)"
                       + (", but its gait hangs on the planner's period" if period_fail else ""))
            print(f"  check {args.check_duration:g} s: {verdict} (cost {result.cost:.4f})", flush=True)
            return ok
    out.parent.mkdir(parents=True, exist_ok=True)
    ckpt = out.with_suffix(".ckpt")
    opt = CMAOptimizer(layout.normalize(start.to_vector()), args.sigma, seed=args.seed, popsize=args.popsize,
                       checkpoint=ckpt, resume=args.resume)
    backend = make_backend(objective, args.workers, args.ray_address)
    print(f"flexgait optimize: stage {args.stage}, {len(layout.free)} free parameters, population "
          f"{opt.es.popsize}, backend {backend.name} x {backend.workers}, {args.duration:g} s per evaluation")
    hist_path = out.with_suffix(".history.json")

    def save_result(st, g=None):
        if st.best_z is None:
            return
        ps = objective.parameter_set(st.best_z)
        ps.name = out.stem
        ps.provenance = {}     # the starting set's provenance describes the start, not this result
        r = st.best_result
        ps.save(out, stage=args.stage, cost=st.best_cost, measures=r.to_dict() if hasattr(r, "to_dict") else None,
                seed=args.seed, evaluations=st.evaluations, generations=len(st.history), wall_s=st.wall_s,
                cores=backend.workers, backend=backend.name, code_version=version,
                check=(checks[st.best_z.tobytes()].to_dict() if st.best_z.tobytes() in checks else None),
                rejected_by_check=st.rejected, check_ensemble=args.check_ensemble,
                check_periods=period_verdicts.get(st.best_z.tobytes()) if args.check_periods else None,
                started_from=started_from, sigma0=args.sigma,
                target={"cadence_steps_per_min": args.cadence, "step_length_m": args.step_length}
                if args.stage == "target" else None, sagittal=args.sagittal,
                switch_in={"from": str(args.switch_from), "at_s": list(switch_at), "with_rest": bool(args.switch_with_rest),
                           "check_all_switches": bool(args.check_all_switches)}
                if args.switch_from else None)
        hist_path.write_text(json.dumps([vars(h) for h in st.history]))

    t0 = time.time()
    try:
        st = opt.run(args.generations, backend, target_cost=args.target_cost, on_generation=save_result,
                     accept=accept)
    except KeyboardInterrupt:
        print("flexgait optimize: interrupted; the checkpoint allows --resume", file=sys.stderr)
        st = opt.state
    finally:
        backend.close()
    save_result(st)
    if st.history:
        convergence_plot(st.history, out.with_suffix(".convergence.png"),
                         f"{args.stage} ({len(layout.free)} parameters), seed {args.seed}")
    r = st.best_result
    print(f"best cost {st.best_cost:.4f} after {st.evaluations} evaluations in {time.time() - t0:.0f} s "
          f"({st.evaluations / max(st.wall_s, 1e-9):.2f} evaluations/s on {backend.workers} workers)")
    if r is not None and hasattr(r, "to_dict"):
        print(json.dumps(r.to_dict(), default=float))
    print(f"wrote {out}")
    return 0
