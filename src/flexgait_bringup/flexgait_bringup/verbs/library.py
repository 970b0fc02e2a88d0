"""``flexgait library``: interpolate control parameters for a target gait, or summarize a library.

  flexgait library interpolate --cadence C --step-length S [--library FILE]
                               [--method original|paper|nearest|simplex] [--allow-extrapolation] [--json]
  flexgait library merge A.csv B.csv ... --out FILE
  flexgait library show [--library FILE] [--json]
  flexgait library build SET [SET ...] --out FILE [--duration 20]
  flexgait library build --out DIR [--margin 0.10] [--spacing 5,0.03] [--workers N | --ray] [--resume] ...

A refused target (not a finite positive number, or outside the library's covered region
without --allow-extrapolation) or an unreadable library exits with code 2 and the reason on
stderr.
"""
from __future__ import annotations

import json
import sys

EXIT_REFUSED = 2


def add_arguments(p) -> None:
    sub = p.add_subparsers(dest="action", metavar="ACTION")
    sub.required = True
    ip = sub.add_parser("interpolate", help="control parameters for a target cadence and step length",
                        description="Interpolate the control parameters for a target gait from the gait library "
                                    "(docs/GAIT_LIBRARY.md).")
    ip.add_argument("--cadence", type=float, required=True, metavar="C", help="target cadence [steps/min]")
    ip.add_argument("--step-length", type=float, required=True, metavar="S", help="target step length [m]")
    ip.add_argument("--library", default=None, metavar="FILE", help="library CSV (default: the shipped one)")
    ip.add_argument("--method", default="original", choices=("original", "paper", "nearest", "simplex"),
                    help="original: LinearCombinationsNN.m of the original code (default); paper: appendix A2; "
                         "nearest: the nearest basis point; simplex: barycentric weights on the triangle of basis "
                         "points that holds the target")
    ip.add_argument("--allow-extrapolation", action="store_true",
                    help="accept targets outside the convex hull of the library's gait points")
    ip.add_argument("--json", action="store_true", help="print one JSON object (parameter names as keys)")
    sp = sub.add_parser("show", help="summary of a library: points, ranges, how many in the human region")
    sp.add_argument("--library", default=None, metavar="FILE", help="library CSV (default: the shipped one)")
    sp.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    mp = sub.add_parser("merge", help="one library from several of the same body (e.g. a campaign's points added "
                                      "to the library it started from)",
                        description="Concatenate library CSVs in the order given, each row keeping its source "
                                    "columns, and write one CSV. Refuses a gait point that two rows share (the "
                                    "interpolation needs unique points). The libraries must be of one body: the "
                                    "same spinal parameters and gains (a CSV does not record them).")
    mp.add_argument("libraries", nargs="+", metavar="FILE", help="library CSVs")
    mp.add_argument("--out", required=True, metavar="FILE", help="the library CSV to write")
    bp = sub.add_parser("build", help="a library of one body: measure given sets, or (no SET) optimize one per "
                                      "target over the normal walking region",
                        description="With SETs: walk each parameter set in-process, measure its gait (the original "
                                    "measures at the end of the walk) and write one library row per set. All sets "
                                    "must share spinal parameters and gains: a library belongs to one body. "
                                    "Without SETs: a resumable campaign in the folder --out that fills the normal "
                                    "walking region plus a margin with basis points of the --from body, eq. 15 per "
                                    "lattice target, warm-started from the five nearest known points, each accepted "
                                    "only if it walks 100 s (docs/GAIT_LIBRARY.md).")
    bp.add_argument("sets", nargs="*", metavar="SET", help="parameter sets (shipped names or .yaml paths)")
    bp.add_argument("--out", required=True, metavar="FILE|DIR",
                    help="with SETs: the library CSV to write; without: the campaign folder")
    bp.add_argument("--duration", type=float, default=None, help="with SETs: simulated seconds per walk (default "
                    "20, the optimization's; the gait is measured over its last 10 s)")
    from ..experiments import library_build

    campaign = _Recording(bp)
    library_build.add_arguments(campaign)
    _CAMPAIGN_DEFAULTS.update({a.dest: (a.default, a.option_strings[0]) for a in campaign.actions})


class _Recording:
    """A parser's add_argument that keeps the actions it makes (argparse lists a parser's actions
    only in a private attribute): the campaign's options, refused with SETs."""

    def __init__(self, parser):
        self.parser, self.actions = parser, []

    def add_argument(self, *args, **kwargs):
        action = self.parser.add_argument(*args, **kwargs)
        self.actions.append(action)
        return action


_CAMPAIGN_DEFAULTS: dict = {}


def main(args) -> int:
    from flexgait_supraspinal.control_parameters import FIELDS, GaitRequestError
    from flexgait_supraspinal.library import LibraryFileError, load_library

    if args.action == "build" and not args.sets:
        if args.duration is not None:
            print("flexgait library build: --duration is for SETs; a campaign walks 20 s per evaluation and 100 s "
                  "per check", file=sys.stderr)
            return EXIT_REFUSED
        from ..experiments import library_build

        return library_build.main(args)
    if args.action == "build":
        given = [opt for k, (v, opt) in _CAMPAIGN_DEFAULTS.items() if getattr(args, k, v) != v]
        if given:
            print(f"flexgait library build: {', '.join(given)}: campaign "
                  f"options, not allowed with SETs", file=sys.stderr)
            return EXIT_REFUSED
        if args.duration is None:
            args.duration = 20.0
        return _build(args)
    if args.action == "merge":
        return _merge(args.libraries, args.out)
    try:
        lib = load_library(args.library)
        if args.action == "show":
            return _show(lib, args.json)
        result = lib.interpolate(args.cadence, args.step_length, method=args.method,
                                 allow_extrapolation=args.allow_extrapolation)
    except (GaitRequestError, LibraryFileError) as e:
        print(f"flexgait library: {e}", file=sys.stderr)
        return EXIT_REFUSED
    if args.json:
        print(json.dumps(result.to_dict()))
        return 0
    print(f"target      cadence {result.target_cadence_steps_per_min:g} steps/min, "
          f"step length {result.target_step_length_m:g} m   (method {result.method})")
    print(f"library     {result.library}")
    print("neighbours  rows " + " ".join(str(r) for r in result.neighbour_rows)
          + "  (0-based)   weights " + " ".join(f"{c:+.4f}" for c in result.coefficients))
    print(f"predicted   cadence {result.predicted_cadence_steps_per_min:.3f} steps/min, "
          f"step length {result.predicted_step_length_m:.4f} m")
    flags = []
    if result.extrapolated:
        flags.append("EXTRAPOLATED: outside the library's covered region")
    flags.append("inside" if result.inside_human_region else "outside")
    print("region      " + "; ".join(flags[:-1] + [f"{flags[-1]} the normal human walking region"]))
    values = result.parameters.to_dict()
    for spec in FIELDS:
        print(f"  {spec.name:<30} {values[spec.name]:12.6f} {spec.unit:<6} {'/'.join(spec.library_columns)}")
    return 0


def _merge(paths: list[str], out: str) -> int:
    """``flexgait library merge``: the rows of ``paths`` in order, into ``out``."""
    import pathlib

    from flexgait_supraspinal.library import LibraryFileError, load_library, merge_libraries

    target = pathlib.Path(out)
    if target.resolve() in {pathlib.Path(p).resolve() for p in paths}:
        print(f"flexgait library merge: --out {out} is one of the libraries merged; write a new file",
              file=sys.stderr)
        return EXIT_REFUSED
    try:
        merged = merge_libraries([load_library(p) for p in paths])
    except LibraryFileError as e:
        print(f"flexgait library merge: {e}", file=sys.stderr)
        return EXIT_REFUSED
    merged.write(target)
    print(f"wrote {target}: {len(merged)} points from {len(paths)} libraries")
    return 0


def _show(lib, as_json: bool) -> int:
    s = lib.summary()
    if as_json:
        print(json.dumps(s))
        return 0
    print(f"library     {s['library']}")
    print(f"points      {s['points']}")
    print(f"human region  {s['inside_human_region_polygon']} inside the polygon, "
          f"{s['inside_human_region_exact']} inside the exact interval intersection")
    print(f"covered region  convex hull with {s['covered_region_vertices']} vertices")
    print(f"speed       {s['speed_m_s'][0]:.3f} - {s['speed_m_s'][1]:.3f} m/s")
    print("ranges")
    for name, (lo, hi) in s["ranges"].items():
        print(f"  {name:<24} {lo:12.6f} {hi:12.6f}")
    print("sources")
    for src, n in s["sources"].items():
        print(f"  {n:4d}  {src}")
    return 0


def _build(args) -> int:
    import datetime
    import math

    from flexgait_supraspinal.library import BasisPoint, library_from_points

    from ..inprocess import InProcessRunner
    from ..parameter_set import ParameterSet, ParameterSetError
    from ..report import code_version

    if not (math.isfinite(args.duration) and args.duration >= 11.0):
        print(f"flexgait library build: --duration {args.duration} is not allowed (at least 11 s: the gait is "
              f"measured over the last 10 s)", file=sys.stderr)
        return EXIT_REFUSED
    try:
        sets = [ParameterSet.load(n) for n in args.sets]
    except ParameterSetError as e:
        print(f"flexgait library build: {e}", file=sys.stderr)
        return EXIT_REFUSED
    for n, ps in zip(args.sets[1:], sets[1:]):
        if not sets[0].same_body_and_gains(ps):
            print(f"flexgait library build: {n} has other spinal parameters or gains than {args.sets[0]}; a "
                  f"library holds the gaits of one body", file=sys.stderr)
            return EXIT_REFUSED
    runner = InProcessRunner(sets[0])
    version, today = code_version(), datetime.date.today().isoformat()
    points = []
    for n, ps in zip(args.sets, sets):
        runner.set_parameters(ps)
        res = runner.run(args.duration)
        if res.fell:
            print(f"flexgait library build: {n} falls at {res.fall_time_s:.2f} s; a library point must walk",
                  file=sys.stderr)
            return EXIT_REFUSED
        m = res.measures
        tgt = ps.provenance.get("target") or {}
        note = (f"optimized for {tgt.get('cadence_steps_per_min'):g} steps/min, {tgt.get('step_length_m'):g} m"
                if tgt.get("cadence_steps_per_min") else str(ps.provenance.get("stage", "")))
        points.append(BasisPoint(ps.control, m.cadence_steps_per_min, m.mean_step_length_m, source=f"set:{ps.name}",
                                 measurement=f"flexgait in-process {args.duration:g} s walk, original measures "
                                             f"(10 s moving averages) at its end, code {version}",
                                 date=today, notes=note))
        print(f"{ps.name:<28} cadence {m.cadence_steps_per_min:7.2f} steps/min  step length "
              f"{m.mean_step_length_m:.3f} m  speed {m.mean_speed_m_s:.3f} m/s")
    lib = library_from_points(points)
    out = lib.write(args.out)
    print(f"wrote {out} ({len(points)} points)")
    return 0
