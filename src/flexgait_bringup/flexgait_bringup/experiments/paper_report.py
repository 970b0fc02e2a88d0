"""Report: the experiments' results beside the paper's, in one markdown file.

    flexgait experiment report [--from out/experiments] [--out out/experiments/report.md]

Reads the ``summary.json`` that each experiment wrote under ``--from`` (one folder per run,
``<experiment>-<...>``), and writes a table with each run's one-line result, the paper's number,
the figure where there is one, and the command that reproduces it, with the code version.
"""
from __future__ import annotations

import json
import os
import pathlib


from . import code_version, report as _report   # the sub-commands' common ending

PAPER = {
    "transfer": "the original model: every basis point walks >= 100 s at its recorded gait",
    "generalization": "coarse: 12 of 19 stable; fine: 179 of 340, errors 0.0297 +- 0.0520 m, 0.96 +- 1.76 steps/min",
    "transitions": "six paths, no falls; mean (max) error 0.53 (4.60) cm, 0.25 (1.08) steps/min",
    "random-transitions": "success falls as the interval grows (fig. 7)",
    "pca": "two components below 65 %, four above 90 %",
}
COMMANDS = {
    "transfer": "flexgait experiment transfer --library {library}",
    "generalization": "flexgait experiment generalization --grid {grid} --library {library}{method}{switch}",
    "transitions": "flexgait experiment transitions --library {library}{points}{method}{blend}",
    "random-transitions": "flexgait experiment random-transitions --library {library}{method}",
    "pca": "flexgait experiment pca --library {library}",
}


class ReportInputError(ValueError):
    """A refused argument; the message names what was wrong and what is allowed."""


def _kind(folder: str) -> str | None:
    for k in sorted(PAPER, key=len, reverse=True):          # random-transitions before transitions
        if folder.startswith(k + "-"):
            return k
    return None


def collect(root: pathlib.Path) -> list[dict]:
    """One entry per experiment folder under ``root`` with a readable summary.json, by kind and name."""
    if not root.is_dir():
        raise ReportInputError(f"--from {root}: no such folder; run an experiment first (they write under "
                               f"out/experiments/ by default)")
    out = []
    for d in sorted(p for p in root.iterdir() if p.is_dir()):
        kind = _kind(d.name)
        f = d / "summary.json"
        if kind is None or not f.is_file():
            continue
        try:
            s = json.loads(f.read_text())
        except (OSError, ValueError) as e:
            out.append({"kind": kind, "folder": d.name, "line": f"unreadable summary.json: {e}", "summary": {}})
            continue
        line = s.get("line") or s.get("summary_line") or ""
        out.append({"kind": kind, "folder": d.name, "line": line, "summary": s,
                    "figure": next((str(p.name) for p in sorted(d.glob("*.png"))), None)})
    return out


PAPER_LIBRARY = "98 points, cadence 85-140 steps/min, step length 0.53-0.97 m, the short-slow region sparse"


def library_rows(names) -> list[str]:
    """One table row per library the runs used: its points and the gait range they span."""
    from .transfer import TransferInputError, load

    rows = []
    for name in sorted(set(names)):
        try:
            _, lib = load(name)
        except TransferInputError as e:
            rows.append(f"| {name} | not readable here: {e} | {PAPER_LIBRARY} |")
            continue
        g = lib.gait
        rows.append(f"| {name} | {len(g)} points, cadence {g[:, 0].min():.0f}-{g[:, 0].max():.0f} steps/min, step "
                    f"length {g[:, 1].min():.2f}-{g[:, 1].max():.2f} m | {PAPER_LIBRARY} |")
    return rows


def write(entries: list[dict], path: pathlib.Path, version: str, root: pathlib.Path | None = None) -> pathlib.Path:
    """The report: the libraries the runs used, then one row per run beside the paper's number.
    Figures are linked relative to the report, wherever it is written."""
    path.parent.mkdir(parents=True, exist_ok=True)
    here = path.parent.resolve()
    root = root if root is not None else here
    lines = ["# flexgait experiments against the paper", "",
             f"Report written by code `{version}`; each run names the code it came from. Ramadan, Meischein & Reimann (2022), doi:10.3389/fbioe.2022.959357.", "",
             "| library | here | the paper's |", "|---|---|---|",
             *library_rows(e["summary"].get("library", "original") for e in entries), "",
             "| experiment | run | result here | the paper | figure | to reproduce |", "|---|---|---|---|---|---|"]
    for e in entries:
        s = e["summary"]
        lib = s.get("library", "original")
        method = s.get("method") or "original"
        switch = (f" --switch-from {s['switch_from']} --switch-at {s['switch_at_s']:g}" if s.get("switch_from")
                  else "")
        # transitions through basis points take no method; runs before --points were interpolated
        points = s.get("points", "interpolated") if e["kind"] == "transitions" else ""
        cmd = COMMANDS[e["kind"]].format(library=lib, grid=s.get("grid", "coarse"), switch=switch,
                                         points=f" --points {points}" if points else "",
                                         blend=f" --blend {s['blend_s']:g}" if s.get("blend_s") is not None else "",
                                         method="" if method == "original" or points == "basis" else f" --method {method}")
        fig = ""
        if e.get("figure"):
            fig = f"![]({pathlib.Path(os.path.relpath(root / e['folder'] / e['figure'], here)).as_posix()})"
        run = f"{e['folder']} (code `{s['code']}`)" if s.get("code") else e["folder"]
        lines.append(f"| {e['kind']} | {run} | {e['line'].replace('|', '/')} | {PAPER[e['kind']]} | {fig} | "
                     f"`{cmd}` |")
    if not entries:
        lines.append("| (no experiment results found) | | | | | |")
    path.write_text("\n".join(lines) + "\n")
    return path


def run(source: str, out: str | None) -> dict:
    root = pathlib.Path(source)
    entries = collect(root)
    path = pathlib.Path(out) if out else root / "report.md"
    version = code_version()
    write(entries, path, version, root.resolve())
    return {"out": str(path.parent), "line": f"report: {len(entries)} experiment runs in {path}", "entries": len(entries)}


def add_arguments(p) -> None:
    p.add_argument("--from", dest="source", default="out/experiments", help="where the experiments wrote their runs")
    p.add_argument("--out", default=None, help="the report's path (default <from>/report.md)")


def main(args) -> int:
    return _report("report", lambda: run(args.source, args.out), ReportInputError, ("report.md",))
