"""PCA: how many directions the control parameters of a gait library really use (paper fig. 8).

    flexgait experiment pca --library original [--normalize raw|range|zscore|all] [--out DIR]

The control parameters are the library's parameter columns without the initial speed (not a
control parameter, paper section 3) and without exact copies of another column (the original
library stores the one swing-ankle target twice): the paper's eight. The explained variance of
each principal component is the share of its singular value squared, sum s_k^2, of the centred
matrix. The paper does not say how it scaled the parameters, so all three usual ways are given:
raw (radians, seconds, m/s^2 as they are), range (each column mapped to [0, 1]) and zscore (unit
standard deviation). The paper's figure: the first two components below 65 %, four above 90 %.
"""
from __future__ import annotations

import csv
import json
import pathlib

import numpy as np

from . import report
from .transfer import LIBRARY_HELP

NORMALIZATIONS = ("raw", "range", "zscore")
PAPER = {"two_components_below": 0.65, "four_components_above": 0.90}


class PcaInputError(ValueError):
    """A refused argument or library; the message names what was wrong and what is allowed."""


def control_matrix(library) -> tuple[np.ndarray, list[str]]:
    """(rows x parameters, their names): the library's control parameters (see the module docstring)."""
    from flexgait_supraspinal.control_parameters import LIBRARY_PARAMETER_COLUMNS

    X = np.array([bp.parameters.to_library_vector() for bp in library.points], dtype=float)
    keep: list[int] = []
    for j, name in enumerate(LIBRARY_PARAMETER_COLUMNS):
        if name == "v_init" or any(np.array_equal(X[:, j], X[:, k]) for k in keep):
            continue
        keep.append(j)
    return X[:, keep], [LIBRARY_PARAMETER_COLUMNS[j] for j in keep]


def explained_variance(X: np.ndarray, normalize: str) -> np.ndarray:
    """Explained-variance ratio of each principal component of X (rows are observations)."""
    if normalize not in NORMALIZATIONS:
        raise PcaInputError(f"--normalize {normalize!r}: allowed {', '.join(NORMALIZATIONS)} or all")
    if X.shape[0] < 2:
        raise PcaInputError(f"a PCA needs at least 2 library rows, got {X.shape[0]}")
    Z = X - X.mean(axis=0)
    spread = Z.std(axis=0) if normalize == "zscore" else X.max(axis=0) - X.min(axis=0)
    if normalize != "raw":
        # a constant column carries no variance in any scaling: leave it at 0 instead of 0/0
        Z = Z / np.where(spread > 0, spread, 1.0)
    s = np.linalg.svd(Z, compute_uv=False)
    total = float(np.sum(s ** 2))
    if total == 0.0:
        raise PcaInputError("the library's control parameters do not vary: no principal components")
    ratio = s ** 2 / total
    return np.concatenate([ratio, np.zeros(X.shape[1] - len(ratio))]) if len(ratio) < X.shape[1] else ratio


def run(library: str, normalize: str, out: str | None) -> dict:
    from .transfer import TransferInputError, load

    try:
        name, lib = load(library)
    except TransferInputError as e:
        raise PcaInputError(str(e)) from None
    chosen = NORMALIZATIONS if normalize == "all" else (normalize,)
    X, names = control_matrix(lib)
    ratios = {n: explained_variance(X, n) for n in chosen}
    folder = pathlib.Path(out) if out else pathlib.Path("out") / "experiments" / f"pca-{name}"
    folder.mkdir(parents=True, exist_ok=True)
    with (folder / "pca.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["component"] + [f"{n}_{k}" for n in chosen for k in ("explained", "cumulative")])
        for i in range(X.shape[1]):
            w.writerow([i + 1] + [f"{v:.6f}" for n in chosen for v in (ratios[n][i], np.cumsum(ratios[n])[i])])
    _plot(ratios, folder / "pca.png", f"{name}: control parameters of {X.shape[0]} basis points")
    summary = {"library": name, "rows": int(X.shape[0]), "parameters": names, "paper": PAPER,
               "cumulative": {n: np.cumsum(r).round(6).tolist() for n, r in ratios.items()}}
    summary["line"] = (f"pca {name} ({len(names)} control parameters, {X.shape[0]} rows): two components "
                       + " / ".join(f"{np.cumsum(ratios[n])[1] * 100:.1f} % ({n})" for n in chosen)
                       + ", four " + " / ".join(f"{np.cumsum(ratios[n])[3] * 100:.1f} %" for n in chosen)
                       + "; paper: two below 65 %, four above 90 %")
    (folder / "summary.json").write_text(json.dumps(summary, indent=1))
    summary["out"] = str(folder)
    return summary


def _plot(ratios: dict, path: pathlib.Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    k = np.arange(1, len(next(iter(ratios.values()))) + 1)
    width = 0.8 / len(ratios)
    for i, (n, r) in enumerate(ratios.items()):
        ax.bar(k + (i - (len(ratios) - 1) / 2) * width, r * 100, width, label=f"{n}: explained")
        ax.plot(k, np.cumsum(r) * 100, marker="o", label=f"{n}: cumulative")
    ax.axhline(65, color="0.5", ls=":", lw=0.8)
    ax.axhline(90, color="0.5", ls="--", lw=0.8)
    ax.set_xlabel("principal component")
    ax.set_ylabel("variance explained [%]")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def add_arguments(p) -> None:
    p.add_argument("--library", default="original", help=LIBRARY_HELP)
    p.add_argument("--normalize", default="all", help=f"{', '.join(NORMALIZATIONS)} or all (default)")
    p.add_argument("--out", default=None, help="output folder (default out/experiments/pca-<library>)")


def main(args) -> int:
    return report("pca", lambda: run(args.library, args.normalize, args.out), PcaInputError, ("pca.csv", "pca.png", "summary.json"))
