"""A basis library of this body: eq. 15 per target over the normal walking region (paper 3.2, fig. 2).

    flexgait library build --out DIR [--margin 0.10] [--spacing 5,0.03] [--from SET]
                           [--start-library FILE] [--workers N | --ray [ADDRESS]]
                           [--budget-evals 400] [--seed S] [--resume] [--max-targets N]
                           [--target C,S ...] [--warm-start recombination|best]

Targets: lattice points (91 + i dc, 0.625 + j ds) inside the MODEL_REFERENCE 7.3 polygon with
its edges moved outward by ``margin`` (range-normalized units), or the given ``--target``s, taken
one at a time, the pending one nearest to a known point first. Per target: the optimizer of
``flexgait optimize`` (stage target, eq. 15), warm-started from the five-nearest recombination of
the known points (the paper's), or with ``--warm-start best`` from the cheapest of that
recombination, the simplex one and the five nearest points' own sets; its result must walk 100 s
(no fall, at most 45 degrees off +x) or the target counts as failed. Files, resume and compute:
docs/GAIT_LIBRARY.md, "Building a library".
"""
from __future__ import annotations

import dataclasses
import datetime
import hashlib
import json
import math
import os
import pathlib
import sys
import time

import numpy as np

STATE = "campaign.json"
CHECKPOINT = "target.ckpt"
LIBRARY = "library.csv"
PROVENANCE = "library.provenance.json"
FORMAT = "flexgait-library-campaign/1"
REGIONS = ("normal",)
WARM_STARTS = ("recombination", "best")
EVAL_S, CHECK_S, MAX_TURN_DEG = 20.0, 100.0, 45.0
SMOKE_S = 11.0      # --smoke: evaluations and checks this long (the measures need 10 s)


class CampaignInputError(ValueError):
    """A refused argument or campaign folder; the message says what and what is allowed."""


# ---------------------------------------------------------------------------------- region


def offset_polygon(poly: np.ndarray, margin: float) -> np.ndarray:
    """A convex polygon (n, 2) with every edge moved outward by ``margin`` (its own units), the
    corners where the moved edges meet; same orientation and vertex order."""
    p = np.asarray(poly, float)
    if margin == 0:
        return p.copy()
    sign = 1.0 if polygon_area(p) > 0 else -1.0    # outward normal: right of a ccw edge
    n = len(p)
    lines = []
    for i in range(n):
        d = p[(i + 1) % n] - p[i]
        normal = sign * np.array([d[1], -d[0]]) / math.hypot(d[0], d[1])
        lines.append((p[i] + margin * normal, d))
    out = []
    for i in range(n):
        (a1, d1), (a2, d2) = lines[i - 1], lines[i]
        t = np.linalg.solve(np.array([d1, -d2]).T, a2 - a1)[0]
        out.append(a1 + t * d1)
    return np.array(out)


def polygon_area(poly: np.ndarray) -> float:
    """Signed area (shoelace): positive counter-clockwise."""
    x, y = np.asarray(poly, float).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def clip_convex(subject: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """The intersection of two convex polygons (Sutherland-Hodgman), counter-clockwise."""
    def ccw(p):
        p = np.asarray(p, float)
        return p if polygon_area(p) >= 0 else p[::-1]

    out = [tuple(v) for v in ccw(subject)]
    c = ccw(clip)
    for i in range(len(c)):
        a, b = c[i], c[(i + 1) % len(c)]
        side = lambda q: (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])  # noqa: E731
        pts, out = out, []
        for j in range(len(pts)):
            p, q = np.array(pts[j - 1]), np.array(pts[j])
            sp, sq = side(p), side(q)
            if sq >= 0:
                if sp < 0:
                    out.append(tuple(p + (q - p) * sp / (sp - sq)))
                out.append(tuple(q))
            elif sp >= 0:
                out.append(tuple(p + (q - p) * sp / (sp - sq)))
        if not out:
            return np.zeros((0, 2))
    return np.array(out)


def region_polygon(margin: float, region: str = "normal") -> np.ndarray:
    """(cadence, step length) vertices of the region: the MODEL_REFERENCE 7.3 polygon, edges moved
    outward by ``margin`` widths of the human intervals (margin 0.1: cadence edges by 4.4
    steps/min, step-length edges by 0.03 m, the speed chords by 0.1 normalized units)."""
    from flexgait_supraspinal.gait_region import HUMAN_REGION_POLYGON, denormalize_gait, normalize_gait

    check_margin(margin)
    if region not in REGIONS:
        raise CampaignInputError(f"--region {region!r}: allowed {', '.join(REGIONS)}")
    poly = normalize_gait(*np.array(HUMAN_REGION_POLYGON).T)
    c, s = denormalize_gait(offset_polygon(poly, margin))
    return np.stack([c, s], axis=1)


def check_margin(margin) -> float:
    if not (isinstance(margin, (int, float)) and math.isfinite(margin) and 0 <= margin <= 1):
        raise CampaignInputError(f"--margin {margin}: allowed a number in [0, 1] (a fraction of the human "
                                 f"intervals' widths; the paper's is 0.10)")
    return float(margin)


def lattice_targets(margin: float, spacing: tuple[float, float], region: str = "normal") -> list[tuple[float, float]]:
    """Lattice points (91 + i dc, 0.625 + j ds) inside the region (boundary included), step length
    then cadence ascending."""
    from flexgait_supraspinal.gait_region import (HUMAN_CADENCE_STEPS_PER_MIN, HUMAN_STEP_LENGTH_M, normalize_gait,
                                                  points_in_polygon)

    dc, ds = spacing
    if not all(isinstance(x, (int, float)) and math.isfinite(x) and x > 0 for x in (dc, ds)):
        raise CampaignInputError(f"--spacing {dc},{ds}: allowed two numbers > 0 (steps/min, m)")
    poly = region_polygon(margin, region)
    c0, s0 = HUMAN_CADENCE_STEPS_PER_MIN[0], HUMAN_STEP_LENGTH_M[0]
    eps = 1e-9
    ic = range(math.ceil((poly[:, 0].min() - c0) / dc - eps), math.floor((poly[:, 0].max() - c0) / dc + eps) + 1)
    js = range(math.ceil((poly[:, 1].min() - s0) / ds - eps), math.floor((poly[:, 1].max() - s0) / ds + eps) + 1)
    if len(ic) * len(js) > 100_000:
        raise CampaignInputError(f"--spacing {dc},{ds}: {len(ic) * len(js)} lattice points; allowed at most 100000")
    pts = [(round(c0 + i * dc, 9), round(s0 + j * ds, 9)) for j in js for i in ic]
    if not pts:
        return []
    arr = np.array(pts)
    inside = points_in_polygon(normalize_gait(arr[:, 0], arr[:, 1]), normalize_gait(poly[:, 0], poly[:, 1]), 1e-9)
    return [p for p, k in zip(pts, inside) if k]


def covered_fraction(gaits, margin: float, region: str = "normal") -> float:
    """Fraction of the region's area inside the convex hull of ``gaits`` ((n, 2) cadence, step
    length); 0 for fewer than three points or collinear ones. Areas in normalized coordinates
    (a fraction of areas does not depend on the axes' scales)."""
    from flexgait_supraspinal.gait_region import convex_hull, normalize_gait

    g = np.asarray(gaits, float).reshape(-1, 2)
    if len(g) < 3:
        return 0.0
    try:
        hull = convex_hull(normalize_gait(g[:, 0], g[:, 1]))
    except ValueError:
        return 0.0
    reg = region_polygon(margin, region)
    reg = normalize_gait(reg[:, 0], reg[:, 1])
    inter = clip_convex(hull, reg)
    return abs(polygon_area(inter)) / abs(polygon_area(reg)) if len(inter) >= 3 else 0.0


# ------------------------------------------------------------------------------ warm start


def warm_start(pool, cadence: float, step_length: float):
    """(ControlParameters, description) for a target: the original method's recombination of the
    five nearest points of ``pool`` (a GaitLibrary), extrapolating if needed; the nearest point's set
    when the pool has fewer than three points or the recombination leaves a parameter's range."""
    from flexgait_supraspinal.control_parameters import ControlParameterError
    from flexgait_supraspinal.library import MIN_POINTS

    why = f"{len(pool)} known points"
    if len(pool) >= MIN_POINTS:
        try:
            ip = pool.interpolate(cadence, step_length, method="original", allow_extrapolation=True)
            return ip.parameters, {"method": "original", "rows": list(ip.neighbour_rows),
                                   "coefficients": list(ip.coefficients), "extrapolated": ip.extrapolated}
        except ControlParameterError as e:
            why = f"the recombination leaves a range ({e.field})"
    rows, _ = pool.nearest(cadence, step_length, k=1)
    return pool.points[int(rows[0])].parameters, {"method": "nearest", "rows": [int(rows[0])], "why": why}


def warm_start_candidates(pool, cadence: float, step_length: float) -> list:
    """[(ControlParameters, description)] for ``--warm-start best``: :func:`warm_start`'s
    recombination, the simplex recombination (extrapolating if needed) and the five nearest
    points' own sets, in that order, each set once. Near the region's edges the recombinations
    extrapolate from neighbours that lie to one side; a neighbour's own set then often walks
    where they fall."""
    from flexgait_supraspinal.control_parameters import ControlParameterError
    from flexgait_supraspinal.library import MIN_POINTS, N_NEIGHBOURS

    out = [warm_start(pool, cadence, step_length)]
    if len(pool) >= MIN_POINTS:
        try:
            ip = pool.interpolate(cadence, step_length, method="simplex", allow_extrapolation=True)
            out.append((ip.parameters, {"method": "simplex", "rows": list(ip.neighbour_rows),
                                        "coefficients": list(ip.coefficients), "extrapolated": ip.extrapolated}))
        except ControlParameterError:
            pass
    rows, _ = pool.nearest(cadence, step_length, k=min(N_NEIGHBOURS, len(pool)))
    out += [(pool.points[int(r)].parameters, {"method": "nearest", "rows": [int(r)]}) for r in rows]
    unique, seen = [], set()
    for control, desc in out:
        key = control.to_library_vector().tobytes()
        if key not in seen:
            seen.add(key)
            unique.append((control, desc))
    return unique


def best_warm_start(camp, cadence: float, step_length: float, evaluators):
    """(ControlParameters, description, evaluations): the cheapest by eq. 15 of
    :func:`warm_start_candidates` (the first of equal costs), each walked once."""
    cands = warm_start_candidates(camp.pool(), cadence, step_length)
    jobs = []
    for control, _ in cands:
        start = dataclasses.replace(camp.body.base, control=control, provenance={})
        objective = camp.body.objective(cadence, step_length, start)
        jobs.append((objective, objective.layout.normalize(start.to_vector())))
    results = evaluators.evaluate_each(jobs)
    costs = [float(r.cost) for r in results]
    best = int(np.argmin(costs))
    desc = {"method": "best", "chosen": best,
            "candidates": [{**d, "cost": cst} for (_, d), cst in zip(cands, costs)]}
    return cands[best][0], desc, len(jobs)


# ---------------------------------------------------------------------------------- bodies


class WalkBody:
    """The real body: eq. 15 on ``eval_s`` walks of ``base`` with a candidate control section; a
    result must also walk ``check_s`` without falling or turning more than ``max_turn_deg``."""

    def __init__(self, base, eval_s: float = EVAL_S, check_s: float = CHECK_S, max_turn_deg: float = MAX_TURN_DEG):
        self.base, self.eval_s, self.check_s, self.max_turn_deg = base, eval_s, check_s, max_turn_deg

    def objective(self, cadence: float, step_length: float, start):
        from ..optimize.evaluation import EvalConfig
        from ..optimize.layout import StageLayout
        from ..optimize.objective import WalkObjective

        cfg = EvalConfig(stage="target", duration_s=self.eval_s, cadence_target=cadence, step_length_target=step_length)
        return WalkObjective(cfg, start, StageLayout.build("target", start))

    def check(self, objective, z) -> dict:
        from ..optimize.evaluation import evaluate
        from ..verbs.optimize import _turned

        r = evaluate(objective.full_vector(z), dataclasses.replace(objective.cfg, duration_s=self.check_s),
                     objective.base)
        turned = _turned(r, self.max_turn_deg)
        verdict = (f"falls at {r.fall_time_s:.1f} s" if r.fell else f"turns {r.max_turn_deg:.0f} deg" if turned
                   else f"walks {self.check_s:g} s, at most {r.max_turn_deg:.0f} deg off +x")
        return {"passed": not r.fell and not turned, "verdict": verdict, "duration_s": self.check_s,
                "distance_m": r.x_fall_m, "max_turn_deg": r.max_turn_deg}

    def describe(self) -> str:
        return (f"flexgait in-process: eq. 15 on a {self.eval_s:g} s walk (original measures, last 10 s); "
                f"accepted: walks {self.check_s:g} s, at most {self.max_turn_deg:g} deg off +x")


def _evaluate(job):
    objective, z = job
    return objective(z)


class _TargetBackend:
    """The campaign's pool (or the serial backend) evaluating one target's objective."""

    def __init__(self, backend, objective):
        self.backend, self.objective, self.workers, self.name = backend, objective, backend.workers, backend.name

    def map(self, vectors) -> list:
        return self.backend.run(_evaluate, [(self.objective, v) for v in vectors])


# ---------------------------------------------------------------------------------- campaign


# settings that say where a thing was, not what it is: the start library counts by its content
# (start_library_digest), so a campaign resumes in another clone or folder
WHERE_NOT_WHAT = ("start_library",)


@dataclasses.dataclass
class Settings:
    """What determines a campaign's result (a resume must match it; workers and backend do not)."""

    region: str = "normal"
    margin: float = 0.10
    spacing: tuple = (5.0, 0.03)
    base_set: str = ""
    base_digest: str = ""
    start_library: str = ""
    start_library_digest: str = ""
    budget_evals: int = 400
    popsize: int = 10
    sigma: float = 0.05
    seed: int = 1
    target_cost: float = 127.0
    eval_s: float = EVAL_S
    check_s: float = CHECK_S
    max_turn_deg: float = MAX_TURN_DEG
    smoke: bool = False
    warm_start: str = "recombination"
    targets: tuple | None = None      # explicit targets instead of the lattice

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["spacing"] = list(self.spacing)
        d["targets"] = None if self.targets is None else [list(t) for t in self.targets]
        return d


# settings added after campaigns were run: what a state without them meant
SETTINGS_BEFORE = {"warm_start": "recombination", "targets": None}


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def _write_atomic(path: pathlib.Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def cma_seed(seed: int, index: int) -> int:
    """The CMA seed of target ``index`` (pycma treats 0 as 'from the clock', so never 0)."""
    return 1000 * int(seed) + int(index) + 1


class Campaign:
    """The state in ``folder``: settings, targets and one record per finished target."""

    def __init__(self, folder: pathlib.Path, settings: Settings, start_pool, body, resume: bool, command: str):
        self.folder, self.settings, self.start_pool, self.body = folder, settings, start_pool, body
        path = folder / STATE
        if path.exists() and not resume:
            raise CampaignInputError(f"{folder} already holds a campaign ({STATE}); --resume continues it, or "
                                     f"choose another --out")
        if resume and path.exists():
            try:
                st = json.loads(path.read_text())
            except (OSError, json.JSONDecodeError) as e:
                raise CampaignInputError(f"{path}: unreadable campaign state ({e})") from None
            if st.get("format") != FORMAT:
                raise CampaignInputError(f"{path}: not a campaign state of this version ({st.get('format')!r})")
            want = settings.to_dict()
            had = {**SETTINGS_BEFORE, **st["settings"]}
            diff = [f"{k}: {had.get(k)!r} there, {want[k]!r} now" for k in want
                    if k not in WHERE_NOT_WHAT and had.get(k) != want[k]]
            if diff:
                raise CampaignInputError(f"{folder}: --resume with other settings than the campaign's: "
                                         + "; ".join(diff))
            self.state = st
        else:
            if resume:
                raise CampaignInputError(f"--resume: {path} is not there (no campaign to continue in {folder})")
            targets = (list(settings.targets) if settings.targets is not None else
                       lattice_targets(settings.margin, tuple(settings.spacing), settings.region))
            if not targets:
                raise CampaignInputError(f"--spacing {settings.spacing[0]},{settings.spacing[1]}: no lattice "
                                         f"point lies in the region")
            self.state = {"format": FORMAT, "settings": settings.to_dict(), "targets": [list(t) for t in targets],
                          "records": [], "current": None, "sessions": []}
        self.state["sessions"].append({"command": command, "started": _now(), "code_version": _code_version()})
        self.save()

    # -- bookkeeping
    @property
    def targets(self) -> list:
        return self.state["targets"]

    @property
    def records(self) -> list:
        return self.state["records"]

    def accepted(self) -> list:
        return [r for r in self.records if r["status"] == "accepted"]

    def save(self) -> None:
        _write_atomic(self.folder / STATE, json.dumps(self.state, indent=1))

    def pool(self):
        """The known points: the start library's, then the accepted ones."""
        from flexgait_supraspinal.library import library_from_points

        pts = list(self.start_pool.points) if self.start_pool is not None else []
        return library_from_points(pts + self.basis_points())

    def basis_points(self) -> list:
        from flexgait_supraspinal.control_parameters import ControlParameters
        from flexgait_supraspinal.library import BasisPoint

        out = []
        for r in self.accepted():
            c = r["control"]
            out.append(BasisPoint(ControlParameters.from_library_vector(c), r["gait"][0], r["gait"][1],
                                  source=f"campaign:{self.folder.name}#{r['index']}",
                                  measurement=f"{self.body.describe()}; code {r['code_version']}",
                                  date=r["date"],
                                  notes=(f"target {r['target'][0]:g} steps/min {r['target'][1]:g} m; seed "
                                         f"{self.settings.seed} (CMA {r['cma_seed']}); {r['evaluations']} evaluations "
                                         f"+ {r['checks']} checks; wall {r['wall_s']:.0f} s; "
                                         f"{r['core_hours']:.4f} core-h; {PROVENANCE}")))
        return out

    def next_target(self) -> int | None:
        """The pending target nearest to a known point (normalized distance), lattice order on ties."""
        from flexgait_supraspinal.gait_region import normalize_gait

        done = {r["index"] for r in self.records}
        pending = [k for k in range(len(self.targets)) if k not in done]
        if not pending:
            return None
        pool = self.pool()
        if len(pool) == 0:
            return pending[0]
        t = np.array([self.targets[k] for k in pending])
        tn = normalize_gait(t[:, 0], t[:, 1])
        d = np.sqrt(((tn[:, None, :] - pool.gait_normalized[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
        return pending[int(np.argmin(d))]

    def covered(self, with_start: bool = False) -> float:
        g = [r["gait"] for r in self.accepted()]
        if with_start and self.start_pool is not None:
            g = [list(x) for x in self.start_pool.gait] + g
        return covered_fraction(g, self.settings.margin, self.settings.region)

    def write_library(self) -> pathlib.Path | None:
        from flexgait_supraspinal.library import library_from_points

        pts = self.basis_points()
        if not pts:
            return None
        path = self.folder / LIBRARY
        tmp = path.with_name(path.name + ".tmp")
        library_from_points(pts).write(tmp)
        os.replace(tmp, path)
        return path

    def compute(self) -> dict:
        recs = self.records
        n_t, n_a = len(self.targets), len(self.accepted())
        ch = sum(r["core_hours"] for r in recs)
        wall = sum(r["wall_s"] for r in recs)
        evals = sum(r["evaluations"] for r in recs)
        per_target = ch / len(recs) if recs else float("nan")
        return {"targets": n_t, "done": len(recs), "accepted": n_a, "evaluations": evals, "wall_s": wall,
                "core_hours": ch, "core_hours_per_target": per_target,
                "core_hours_per_accepted_point": ch / n_a if n_a else float("nan"),
                "projected_core_hours_all_targets": per_target * n_t if recs else float("nan"),
                "evaluations_per_s": evals / wall if wall > 0 else float("nan"),
                "covered_fraction": self.covered(),
                "covered_fraction_with_start_library": self.covered(with_start=True),
                "definitions": "core-hours = wall time x worker processes; covered = fraction of the region's area "
                               "inside the convex hull of the accepted points' measured gaits (with_start_library: "
                               "and the start library's); projected = core-hours "
                               "per finished target x all targets"}

    def write_provenance(self) -> None:
        versions = sorted({s["code_version"] for s in self.state["sessions"]})
        prov = {"library": LIBRARY, "state": STATE, "commands": [s["command"] for s in self.state["sessions"]],
                "sessions": self.state["sessions"], "code_versions": versions, "seed": self.settings.seed,
                "settings": self.settings.to_dict(), "written": _now(), "compute": self.compute(),
                "points": [{k: r[k] for k in ("index", "target", "gait", "cost", "evaluations", "checks", "wall_s",
                                               "core_hours", "cma_seed", "code_version", "date", "check")}
                           for r in self.accepted()],
                "smoke": self.settings.smoke}
        _write_atomic(self.folder / PROVENANCE, json.dumps(prov, indent=1, default=float))


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _code_version() -> str:
    from ..report import code_version

    return code_version()


def _fmt_h(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    if seconds >= 5400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 60:.0f} min" if seconds >= 90 else f"{seconds:.0f} s"


def run_target(camp: Campaign, k: int, evaluators, *, log=print, verbose: bool = False) -> dict:
    """Optimize target ``k`` (resuming its checkpoint if the campaign was interrupted in it) and
    return its record."""
    from ..optimize.cmaes import CMAOptimizer

    st_set = camp.settings
    c, s = camp.targets[k]
    t_warm = time.perf_counter()
    if st_set.warm_start == "best":
        # deterministic, so a resumed target chooses again the same start
        control, warm, n_warm = best_warm_start(camp, c, s, evaluators)
    else:
        (control, warm), n_warm = warm_start(camp.pool(), c, s), 0
    t_warm = time.perf_counter() - t_warm
    start = dataclasses.replace(camp.body.base, control=control, provenance={})
    objective = camp.body.objective(c, s, start)
    ckpt = camp.folder / CHECKPOINT
    resume = camp.state["current"] == k and ckpt.exists()
    if not resume:
        ckpt.unlink(missing_ok=True)
        camp.state["current"] = k
        camp.save()
    seed = cma_seed(st_set.seed, k)
    opt = CMAOptimizer(objective.layout.normalize(start.to_vector()), st_set.sigma, seed=seed, popsize=st_set.popsize,
                       checkpoint=ckpt, resume=resume, log=log if verbose else (lambda *_: None))
    if not resume:
        # the warm start itself is the first candidate (the CMA mean is never evaluated otherwise)
        opt.es.inject([np.array(opt.es.mean)], force=True)
    generations = max(1, math.ceil(st_set.budget_evals / opt.es.popsize))
    # the checks so far of this target (saved with the campaign after every generation, so a
    # resumed target neither walks them again nor loses their count)
    prog = camp.state.get("current_checks") if resume else None
    prog = prog or {"n": 0, "wall_s": 0.0, "verdicts": {}}
    checks = {bytes.fromhex(h): v for h, v in prog["verdicts"].items()}
    t_checks = [prog["wall_s"], prog["n"]]

    def save_checks(st, g):
        camp.state["current_checks"] = {"n": t_checks[1], "wall_s": t_checks[0],
                                        "verdicts": {z.hex(): v for z, v in checks.items()}}
        camp.save()

    def accept(z, result):
        if result.fell:
            return False
        t0 = time.perf_counter()
        v = camp.body.check(objective, z)
        t_checks[0] += time.perf_counter() - t0
        t_checks[1] += 1
        checks[z.tobytes()] = v
        if verbose:
            log(f"  check: {v['verdict']} (cost {result.cost:.4f})")
        return v["passed"]

    st = opt.state
    if len(st.history) < generations and not st.es.stop() and not st.best_cost <= st_set.target_cost:
        backend = evaluators.open(objective)
        try:
            st = opt.run(generations, backend, target_cost=st_set.target_cost, progress=False, accept=accept,
                         on_generation=save_checks)
        finally:
            evaluators.done(backend)
        cores = backend.workers
    else:
        cores = getattr(evaluators.shared, "workers", None) or evaluators.workers or 1
    from ..optimize.costs import C2

    rec = {"index": k, "target": [c, s], "cma_seed": seed, "warm_start": warm, "evaluations": st.evaluations + n_warm,
           "generations": len(st.history), "checks": t_checks[1], "rejected_by_check": st.rejected,
           "code_version": _code_version(), "date": datetime.date.today().isoformat(),
           "cores": cores}
    pool = camp.pool()
    known = None if st.best_z is None else _known_row(pool, objective.parameter_set(st.best_z).control)
    if known is not None:
        # the search never beat its start, a known point's own set: a second row of one set adds
        # no gait to the library (and merging would refuse it)
        g = pool.points[known]
        rec.update(status="failed", cost=float(st.best_result.cost), within_margins=False, gait=None, control=None,
                   check=None, why=f"its best candidate is known point {known}'s own set "
                                   f"({g.cadence_steps_per_min:.1f} steps/min, {g.step_length_m:.3f} m)")
    elif st.best_z is not None:
        v = checks.get(st.best_z.tobytes())
        if v is None:      # checked in an interrupted session: deterministic, so walk it again
            v = camp.body.check(objective, st.best_z)
        r = st.best_result
        ps = objective.parameter_set(st.best_z)
        rec.update(status="accepted", cost=float(r.cost), within_margins=bool(r.cost < C2),
                   gait=[float(r.cadence_steps_per_min), float(r.step_length_m)],
                   speed_m_s=float(r.speed_m_s), control=[float(x) for x in ps.control.to_library_vector()], check=v)
    else:
        rec.update(status="failed", cost=None, within_margins=False, gait=None, control=None, check=None)
    rec["wall_s"] = st.wall_s + t_checks[0] + t_warm
    rec["core_hours"] = rec["wall_s"] * cores / 3600.0
    return rec


def _known_row(pool, control) -> int | None:
    """The first row of ``pool`` whose set is ``control``, equal but for the rounding of the
    search's normalization round trip (1e-9 per parameter); None if there is none."""
    if len(pool) == 0:
        return None
    rows = np.flatnonzero(np.all(np.abs(pool.parameter_matrix - control.to_library_vector()) <= 1e-9, axis=1))
    return int(rows[0]) if len(rows) else None


def progress_line(camp: Campaign, rec: dict) -> str:
    comp = camp.compute()
    c, s = rec["target"]
    if rec["status"] == "accepted":
        what = (f"accepted at {rec['gait'][0]:.1f} steps/min {rec['gait'][1]:.3f} m (cost {rec['cost']:.2f}, "
                f"{rec['check']['verdict']})")
    else:
        what = f"failed ({rec.get('why', 'no candidate walked the check')})"
    left = (comp["targets"] - comp["done"]) * comp["wall_s"] / max(comp["done"], 1)
    return (f"[{comp['done']:3d}/{comp['targets']}] target {c:g} steps/min {s:g} m: {what}; {rec['evaluations']} "
            f"evaluations, {rec['wall_s']:.0f} s | accepted {comp['accepted']}, region covered "
            f"{100 * comp['covered_fraction']:.1f} % ({100 * comp['covered_fraction_with_start_library']:.1f} % with "
            f"the start library), {comp['evaluations_per_s']:.2f} evaluations/s, "
            f"left ~{_fmt_h(left)}")


def summary_lines(camp: Campaign) -> list[str]:
    comp = camp.compute()
    w = max((r["cores"] for r in camp.records), default=1)
    near = sum(r["within_margins"] for r in camp.records)
    lines = [f"library build {camp.folder}: {comp['done']} of {comp['targets']} targets done, {comp['accepted']} "
             f"accepted ({near} within eq. 15's speed and cadence margins of their targets), region covered "
             f"{100 * comp['covered_fraction']:.1f} %"
             + (" (SMOKE: short walks, not a basis library)" if camp.settings.smoke else "")]
    if comp["done"]:
        lines.append(f"compute: {comp['core_hours']:.3f} core-h in all, {comp['core_hours_per_target']:.4f} per "
                     f"target, "
                     f"{comp['core_hours_per_accepted_point']:.4f} per accepted point; projected "
                     f"{comp['projected_core_hours_all_targets']:.2f} core-h for all {comp['targets']} targets "
                     f"(~{_fmt_h(comp['projected_core_hours_all_targets'] * 3600 / w)} on {w} "
                     f"core{'s' if w != 1 else ''})")
    return lines


def run(camp: Campaign, evaluators, *, max_targets: int | None = None, log=print, verbose: bool = False) -> Campaign:
    """Finish targets until none is pending (or ``max_targets`` in this call)."""
    n = 0
    while max_targets is None or n < max_targets:
        k = camp.next_target()
        if k is None:
            break
        rec = run_target(camp, k, evaluators, log=log, verbose=verbose)
        camp.records.append(rec)
        camp.state["current"] = None
        camp.state.pop("current_checks", None)
        if rec["status"] == "accepted":
            camp.write_library()
        camp.save()
        camp.write_provenance()
        (camp.folder / CHECKPOINT).unlink(missing_ok=True)
        log(progress_line(camp, rec))
        n += 1
    return camp


# ---------------------------------------------------------------------------------------- CLI


def add_arguments(bp) -> None:
    """The campaign's options of ``flexgait library build`` (without SET arguments)."""
    bp.add_argument("--region", default="normal", help="the region to fill: normal (MODEL_REFERENCE 7.3, default)")
    bp.add_argument("--margin", type=float, default=0.10,
                    help="campaign: widen the region's edges by this fraction of the human intervals (default 0.10)")
    bp.add_argument("--spacing", default="5,0.03", metavar="DC,DS",
                    help="campaign: lattice spacing in steps/min and m (default 5,0.03)")
    bp.add_argument("--from", dest="base", default=None, metavar="SET",
                    help="campaign: the body (spinal section and gains) whose control sections are optimized "
                         "(default: the shipped default set)")
    bp.add_argument("--start-library", default=None, metavar="FILE",
                    help="campaign: known points for the first warm starts (default: the --from set's library)")
    bp.add_argument("--workers", type=int, default=None, help="campaign: evaluation processes (default: usable CPUs)")
    bp.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                    help="campaign: evaluate on Ray ('local' or a cluster address) instead of the local pool")
    bp.add_argument("--budget-evals", type=int, default=400,
                    help="campaign: eq. 15 evaluations per target, whole generations (default 400)")
    bp.add_argument("--popsize", type=int, default=10, help="campaign: CMA population (default 10, pycma's for 9)")
    bp.add_argument("--sigma", type=float, default=0.05, help="campaign: initial CMA step, in units of each box")
    bp.add_argument("--target-cost", type=float, default=127.0,
                    help="campaign: stop a target at an accepted candidate costing at most this (default 127)")
    bp.add_argument("--seed", type=int, default=1, help="campaign: seed (default 1)")
    bp.add_argument("--resume", action="store_true", help="campaign: continue the campaign in --out")
    bp.add_argument("--max-targets", type=int, default=None, help="campaign: stop after this many targets")
    bp.add_argument("--target", action="append", default=None, metavar="C,S", dest="targets",
                    help="campaign: a target gait (steps/min, m) instead of the lattice, e.g. to fill a hole "
                         "(repeatable)")
    bp.add_argument("--warm-start", choices=WARM_STARTS, default="recombination",
                    help="campaign: recombination (the paper's: the five nearest known points), or best: the "
                         "cheapest by eq. 15 of both recombinations and the five nearest points' own sets "
                         "(near the region's edges, where the recombinations extrapolate)")
    bp.add_argument("--verbose", action="store_true", help="campaign: one line per CMA generation and check too")
    bp.add_argument("--smoke", action="store_true",
                    help=f"campaign, test only: {SMOKE_S:g} s evaluations and {SMOKE_S:g} s checks instead of 20 "
                         f"and 100 s; the library is marked SMOKE and is no basis library")


def _parse_spacing(text: str) -> tuple[float, float]:
    try:
        dc, ds = (float(x) for x in str(text).split(","))
    except ValueError:
        raise CampaignInputError(f"--spacing {text!r}: allowed DC,DS, two numbers > 0 (steps/min, m)") from None
    if not all(math.isfinite(x) and x > 0 for x in (dc, ds)):
        raise CampaignInputError(f"--spacing {text!r}: allowed DC,DS, two numbers > 0 (steps/min, m)")
    return dc, ds


def _parse_targets(texts) -> tuple | None:
    from flexgait_supraspinal.library import check_target

    if texts is None:
        return None
    out = []
    for text in texts:
        try:
            c, s = (float(x) for x in str(text).split(","))
            out.append(tuple(check_target(c, s)))
        except ValueError as e:
            raise CampaignInputError(f"--target {text!r}: allowed C,S, a cadence and a step length ({e})") from None
    if len(set(out)) != len(out):
        raise CampaignInputError("--target: a target is given twice")
    return tuple(out)


def prepare(args, command: str, body_factory=WalkBody) -> Campaign:
    """Check the arguments, load the body and the start library, open (or resume) the campaign."""
    from flexgait_supraspinal.library import LibraryFileError, load_library

    from ..parameter_set import ParameterSet, ParameterSetError
    from ..verbs.walk import default_parameter_set

    check_margin(args.margin)
    spacing = _parse_spacing(args.spacing)
    targets = _parse_targets(getattr(args, "targets", None))
    if args.region not in REGIONS:
        raise CampaignInputError(f"--region {args.region!r}: allowed {', '.join(REGIONS)}")
    for name, v, lo in (("--budget-evals", args.budget_evals, 1), ("--popsize", args.popsize, 2),
                        ("--seed", args.seed, 0), ("--workers", args.workers, 1),
                        ("--max-targets", args.max_targets, 1)):
        if v is not None and not lo <= v <= 1_000_000:
            raise CampaignInputError(f"{name} {v}: allowed a whole number in [{lo}, 1000000]")
    if not (math.isfinite(args.sigma) and 0 < args.sigma <= 1):
        raise CampaignInputError(f"--sigma {args.sigma}: allowed a number in (0, 1]")
    if not math.isfinite(args.target_cost):
        raise CampaignInputError(f"--target-cost {args.target_cost}: allowed a finite number")
    try:
        base = ParameterSet.load(args.base or default_parameter_set())
    except ParameterSetError as e:
        raise CampaignInputError(f"--from: {e}") from None
    lib_path = args.start_library or base.library or None
    if lib_path is None:
        raise CampaignInputError(f"--start-library: the set {base.name} names no gait library; give one")
    try:
        pool = load_library(lib_path)
    except LibraryFileError as e:
        raise CampaignInputError(f"--start-library: {e}") from None
    eval_s, check_s = (SMOKE_S, SMOKE_S) if args.smoke else (EVAL_S, CHECK_S)
    settings = Settings(region=args.region, margin=float(args.margin), spacing=spacing, base_set=base.name,
                        base_digest=_digest(base.to_vector().tobytes()),
                        start_library=str(pathlib.Path(lib_path).resolve()),
                        start_library_digest=_digest(pathlib.Path(lib_path).read_bytes()),
                        budget_evals=args.budget_evals, popsize=args.popsize, sigma=float(args.sigma), seed=args.seed,
                        target_cost=float(args.target_cost), eval_s=eval_s, check_s=check_s, smoke=bool(args.smoke),
                        warm_start=getattr(args, "warm_start", "recombination"), targets=targets)
    folder = pathlib.Path(args.out)
    if folder.suffix.lower() in (".csv", ".yaml", ".yml"):
        raise CampaignInputError(f"--out {folder}: a campaign writes a folder (its library is DIR/{LIBRARY}); "
                                 f"to measure given sets, name them: library build SET ... --out FILE")
    if folder.exists() and not folder.is_dir():
        raise CampaignInputError(f"--out {folder}: exists and is not a folder")
    folder.mkdir(parents=True, exist_ok=True)
    body = body_factory(base, eval_s, check_s, MAX_TURN_DEG)
    return Campaign(folder, settings, pool, body, args.resume, command)


def _terminated(signum, frame):
    raise KeyboardInterrupt(f"signal {signum}")


def stop_on_terminate() -> None:
    """SIGTERM (and SIGINT, which a shell ignores in commands it starts with ``&``) end the
    campaign as Ctrl-C does: the state stays as last written and ``--resume`` continues it."""
    import signal

    signal.signal(signal.SIGTERM, _terminated)
    signal.signal(signal.SIGINT, _terminated)


def main(args) -> int:
    command = "flexgait " + " ".join(sys.argv[1:]) if sys.argv[1:] else "flexgait library build"
    try:
        camp = prepare(args, command)
    except CampaignInputError as e:
        print(f"flexgait library build: {e}", file=sys.stderr)
        return 2
    s = camp.settings
    print(f"library build {camp.folder}: {len(camp.targets)} targets (region {s.region} + {100 * s.margin:g} %, "
          f"spacing {s.spacing[0]:g} steps/min x {s.spacing[1]:g} m), {len(camp.records)} done; body {s.base_set}; "
          f"start library {s.start_library} ({len(camp.start_pool)} points); {s.budget_evals} evaluations per target"
          + ("; SMOKE durations" if s.smoke else ""), flush=True)
    evaluators = Evaluators(args.workers, args.ray)
    stop_on_terminate()
    try:
        run(camp, evaluators, max_targets=args.max_targets, verbose=args.verbose)
    except KeyboardInterrupt:
        print(f"flexgait library build: interrupted; --resume continues from {camp.folder / STATE}", file=sys.stderr)
        return 130
    finally:
        evaluators.close()
    for line in summary_lines(camp):
        print(line)
    if camp.accepted():
        print(f"wrote {camp.folder / LIBRARY} ({len(camp.accepted())} points), {camp.folder / PROVENANCE}")
    return 0


class Evaluators:
    """Where a target's evaluations run: one local pool (or the serial backend) for the whole
    campaign, the target's objective travelling with its jobs; or Ray actors per target (they hold
    the target's objective; campaign-long actors would hold the CPUs Ray's tasks need)."""

    def __init__(self, workers: int | None = None, ray_address: str | None = None):
        from ..inprocess import usable_cpus
        from ..optimize.backends import LocalPoolBackend, SerialBackend

        self.ray_address, self.workers = ray_address, workers
        self.shared = None
        if not ray_address:
            n = workers or usable_cpus()
            self.shared = SerialBackend(None) if n == 1 else LocalPoolBackend(None, n)

    def evaluate_each(self, jobs) -> list:
        """[objective(z) for (objective, z) in jobs], in parallel where the backend allows."""
        if self.shared is not None:
            return self.shared.run(_evaluate, list(jobs))
        out = []
        for objective, z in jobs:
            backend = self.open(objective)
            try:
                out += backend.map([z])
            finally:
                self.done(backend)
        return out

    def open(self, objective):
        if self.shared is not None:
            return _TargetBackend(self.shared, objective)
        from ..optimize.backends import RayBackend

        return RayBackend(objective, self.ray_address, self.workers)

    def done(self, backend) -> None:
        if self.shared is None:
            backend.close()

    def close(self) -> None:
        if self.shared is not None:
            self.shared.close()
