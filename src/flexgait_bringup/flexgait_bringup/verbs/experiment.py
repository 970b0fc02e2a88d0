"""``flexgait experiment``: scripted studies on the in-process runner, one sub-command each.

  flexgait experiment transfer [--library original|FILE] [--rows 1,5,7-9] [--duration 20]
                               [--out DIR] [--workers N]
  flexgait experiment generalization [--grid coarse|fine] [--library original|FILE] [--duration 20]
  flexgait experiment transitions [--library original|FILE] [--segment 20]
  flexgait experiment random-transitions [--library original|FILE] [--walks 12] [--duration 120]
  flexgait experiment report [--from out/experiments] [--out FILE]
  flexgait experiment pca [--library original|FILE] [--normalize raw|range|zscore|all] [--out DIR]

Each sub-command is a module ``flexgait_bringup.experiments.<module>`` with
``add_arguments(parser)`` and ``main(args) -> int``; add an experiment by adding it to
:data:`EXPERIMENTS`. An experiment module imports the simulator only when it runs.
"""
from __future__ import annotations

import importlib

# sub-command -> (module under flexgait_bringup.experiments, one-line help)
EXPERIMENTS = {
    "transfer": ("transfer", "walk each basis gait of a gait library on this body; CSV, figure and summary"),
    "generalization": ("generalization", "walk interpolated gaits on the paper's lattice over the human region "
                       "(figs. 3-4): stable count and errors"),
    "transitions": ("transitions", "six paths of seven gaits switched in real time (figs. 5-6): falls and errors"),
    "random-transitions": ("random_transitions", "random gait jumps every 20 s within +-1 ... +-10 (fig. 7): "
                           "success rate per interval"),
    "report": ("paper_report", "one markdown table of the experiments' results beside the paper's"),
    "pca": ("pca", "explained variance of a gait library's control parameters per principal component (fig. 8)"),
}


def _load(module: str):
    return importlib.import_module(f"flexgait_bringup.experiments.{module}")


def add_arguments(p) -> None:
    sub = p.add_subparsers(dest="experiment", metavar="EXPERIMENT")
    sub.required = True
    for name, (module, help_text) in EXPERIMENTS.items():
        sp = sub.add_parser(name, help=help_text, description=help_text)
        sp.set_defaults(experiment_module=module)
        # the experiment modules import their heavy dependencies inside functions, so adding
        # every sub-command's arguments stays cheap
        _load(module).add_arguments(sp)


def main(args) -> int:
    return int(_load(args.experiment_module).main(args) or 0)
