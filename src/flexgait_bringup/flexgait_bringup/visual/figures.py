"""The standard figures of a recorded run (PNG, matplotlib without pyplot: no global state).

    joint_angles.png            internal joint angles per stride, mean +- SD, left and right
    muscle_activations.png      muscle activations per stride, mean +- SD, left and right
    ground_reaction_forces.png  ground reaction force per foot over time (x, y, z)
    cadence_step_length.png     cadence and step length of every step against time, with targets
    gait_region.png             the steps in the cadence-step-length plane over the human region
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .errors import VisualError
from .run import LEG_NAMES
from .strides import Kinematics, heel_strikes, mean_sd, normalize, step_table, strides

DPI = 110
LEG_COLOURS = ("#1f5fbf", "#d0342c")     # left blue, right red
FIGURES = ("joint_angles", "muscle_activations", "ground_reaction_forces", "cadence_step_length", "gait_region")
JOINT_LABELS = {"hip_flex": "hip flexion-extension (180 = straight, larger = extended)",
                "hip_abd": "hip ab-/adduction (0 = neutral, positive = abduction)",
                "knee": "knee (180 = straight)",
                "ankle": "ankle (90 = neutral, larger = plantarflexed)"}


def _figure(w: float, h: float, **margins):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    # fixed margins in inches: a layout engine would triple the drawing time
    fig = Figure(figsize=(w, h), dpi=DPI)
    FigureCanvasAgg(fig)
    m = {"left": 0.8 / w, "right": 1 - 0.25 / w, "bottom": 0.6 / h, "top": 1 - 0.55 / h, "hspace": 0.45,
         "wspace": 0.3}
    m.update(margins)
    fig.subplots_adjust(**m)
    return fig


def _save(fig, path: Path) -> Path:
    fig.savefig(path, dpi=DPI)
    return path


def _title(fig, run, what: str) -> None:
    fig.suptitle(f"{what} - run {run.run_id}", fontsize=11)


def _stride_spans(run):
    b = run.body
    hs = heel_strikes(run)
    return [strides(hs[leg], float(b.t[0]), float(b.t[-1])) for leg in (0, 1)]


def _cycle_panel(ax, run, spans, series_of_leg, ylabel: str) -> None:
    """Mean +- SD over the strides of each leg; ``series_of_leg(leg)`` gives (n,) samples."""
    x = np.linspace(0.0, 100.0, 101)
    drawn = False
    for leg in (0, 1):
        y = series_of_leg(leg)
        if not spans[leg] or y is None or not np.isfinite(y).any():
            continue
        m, sd = mean_sd(normalize(run.body.t, y, spans[leg]))
        ax.fill_between(x, m - sd, m + sd, color=LEG_COLOURS[leg], alpha=0.2, linewidth=0)
        ax.plot(x, m, color=LEG_COLOURS[leg], lw=1.6, label=f"{LEG_NAMES[leg]} (n = {len(spans[leg])})")
        drawn = True
    if not drawn:
        ax.text(0.5, 0.5, "no complete stride recorded", ha="center", va="center", transform=ax.transAxes,
                color="0.4")
    ax.set_xlim(0, 100)
    ax.set_ylabel(ylabel, fontsize=8)
    ax.grid(alpha=0.3)
    ax.tick_params(labelsize=8)


def fig_joint_angles(run, path: Path, kin: Kinematics | None = None) -> Path:
    """Internal joint angles [deg] over the gait cycle, per joint type, mean +- SD per leg."""
    kin = kin or Kinematics(run.params)
    phi = np.degrees(kin.joint_angles(run.body.qpos))
    spans = _stride_spans(run)
    lay = kin.layout
    types = [jt for jt in lay.joint_types if kin.present[lay.joint(f"{jt}_l")]]
    fig = _figure(10, 2.3 * len(types) + 0.8)
    axes = fig.subplots(len(types), 1, sharex=True, squeeze=False)[:, 0]
    for ax, jt in zip(axes, types):
        _cycle_panel(ax, run, spans, lambda leg, jt=jt: phi[:, lay.joint(f"{jt}_{'lr'[leg]}")], "angle [deg]")
        ax.set_title(JOINT_LABELS.get(jt, jt), fontsize=9, loc="left")
    if axes[0].get_legend_handles_labels()[0]:
        axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("gait cycle [% of stride, heel strike to heel strike of the same leg]")
    _title(fig, run, "Joint angles per stride (mean +- SD, internal convention)")
    return _save(fig, path)


def fig_activations(run, path: Path) -> Path:
    """Muscle activations over the gait cycle, one panel per muscle type, mean +- SD per leg."""
    from flexgait_common.layout import Layout

    lay = Layout.from_params(run.params)
    act = run.body.activation
    spans = _stride_spans(run)
    types = lay.muscle_types
    cols = 3
    rows = int(math.ceil(len(types) / cols))
    fig = _figure(12, 2.0 * rows + 0.8)
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False).ravel()
    for i, mt in enumerate(types):
        ax = axes[i]
        if act.shape[1]:
            _cycle_panel(ax, run, spans, lambda leg, mt=mt: act[:, lay.muscle(f"{mt}_{'lr'[leg]}")], "activation")
        ax.set_ylim(-0.02, 1.02)
        ax.set_title(mt, fontsize=9, loc="left")
        if i >= len(types) - cols:
            ax.set_xlabel("gait cycle [%]", fontsize=8)
    for ax in axes[len(types):]:
        ax.set_visible(False)
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        axes[0].legend(handles, labels, fontsize=7, loc="upper right")
    _title(fig, run, "Muscle activations per stride (mean +- SD)")
    return _save(fig, path)


def fig_grf(run, path: Path) -> Path:
    """Ground reaction force per foot against time: fore-aft, lateral, vertical [N]."""
    from flexgait_sim import mjcf

    b = run.body
    weight = float(mjcf.build_model(run.params).body_mass.sum()) * float(run.params.section("world")["gravity_m_s2"])
    fig = _figure(11, 7)
    axes = fig.subplots(3, 1, sharex=True)
    names = ("x (forward)", "y (left)", "z (vertical)")
    for k, ax in enumerate(axes):
        for leg in (0, 1):
            ax.plot(b.t, b.grf[:, 3 * leg + k], color=LEG_COLOURS[leg], lw=1.0, label=LEG_NAMES[leg])
        ax.set_ylabel(f"{names[k]} [N]", fontsize=9)
        ax.grid(alpha=0.3)
    z = axes[2]
    z.plot(b.t, b.grf[:, 2] + b.grf[:, 5], color="0.3", lw=0.8, ls=":", label="sum")
    z.axhline(weight, color="0.5", lw=0.8, ls="--", label=f"body weight {weight:.0f} N")
    for leg in (0, 1):
        # contact intervals as bands along the bottom of the axes (axes-fraction heights)
        z.fill_between(b.t, 0.04 * leg, 0.04 * (leg + 1), where=b.contact[:, leg], step="post",
                       color=LEG_COLOURS[leg], alpha=0.45, linewidth=0, transform=z.get_xaxis_transform())
    z.legend(fontsize=8, loc="upper right", ncol=4)
    axes[-1].set_xlabel("time [s] (bands at the bottom: foot contact, left lower, right upper)")
    _title(fig, run, "Ground reaction forces")
    return _save(fig, path)


def _target_series(run, t_end: float):
    """Step functions of the commanded targets: lists of (t0, t1, cadence, step length, source)."""
    out = []
    for i, a in enumerate(run.active):
        t1 = run.active[i + 1]["t"] if i + 1 < len(run.active) else t_end
        out.append((a["t"], max(t1, a["t"]), a["target_cadence_steps_per_min"], a["target_step_length_m"],
                    a["source"]))
    return out


def fig_targets(run, path: Path, steps: list[dict] | None = None) -> Path:
    """Cadence and step length of every step against time, with the commanded targets."""
    steps = step_table(run) if steps is None else steps
    b = run.body
    fig = _figure(10, 6)
    axes = fig.subplots(2, 1, sharex=True)
    keys = (("cadence_steps_per_min", "cadence [steps/min]", 2), ("step_length_m", "step length [m]", 3))
    targets = _target_series(run, b.t_end)
    for ax, (key, label, ti) in zip(axes, keys):
        for leg in (0, 1):
            pts = [(s["t"], s[key]) for s in steps if s["leg"] == leg and math.isfinite(s[key])]
            if pts:
                tt, vv = zip(*pts)
                ax.plot(tt, vv, "o-", color=LEG_COLOURS[leg], ms=4, lw=0.8, label=f"{LEG_NAMES[leg]} heel strike")
        first = True
        for t0, t1, c, s, src in targets:
            v = (c, s)[ti - 2]
            if math.isfinite(v):
                ax.plot([t0, t1], [v, v], color="k", lw=1.8, label="target" if first else None)
                first = False
            elif key == "cadence_steps_per_min":
                ax.axvspan(t0, t1, color="0.85", alpha=0.5, lw=0)
                ax.text(t0, 1.0, f" explicit ({src})" if src else " explicit", transform=ax.get_xaxis_transform(),
                        va="top", fontsize=7, color="0.35")
        if not any(math.isfinite(s[key]) for s in steps):
            ax.text(0.5, 0.5, "no step measured", ha="center", va="center", transform=ax.transAxes, color="0.4")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="lower right")
    axes[0].set_xlim(float(b.t[0]), b.t_end)
    axes[-1].set_xlabel("time [s] (each point: the step ending at that heel strike)")
    _title(fig, run, "Cadence and step length per step, with the commanded targets")
    return _save(fig, path)


def fig_region(run, path: Path, steps: list[dict] | None = None) -> Path:
    """The steps in the cadence-step-length plane over the normal human walking region."""
    from flexgait_supraspinal.gait_region import HUMAN_REGION_POLYGON, HUMAN_SPEED_M_S

    steps = step_table(run) if steps is None else steps
    pts = np.array([(s["cadence_steps_per_min"], s["step_length_m"], s["t"]) for s in steps
                    if math.isfinite(s["cadence_steps_per_min"]) and math.isfinite(s["step_length_m"])]).reshape(-1, 3)
    fig = _figure(8, 6.5, right=1 - 0.3 / 8)
    ax = fig.subplots()
    poly = np.array(HUMAN_REGION_POLYGON)
    ax.fill(poly[:, 0], poly[:, 1], color="#7fbf7f", alpha=0.35, lw=1.2, ec="#3c8c3c",
            label="normal human walking (Inman 1981; MODEL_REFERENCE 7.3)")
    xlo, xhi, ylo, yhi = 80.0, 145.0, 0.5, 1.0
    if len(pts):
        xlo, xhi = min(xlo, pts[:, 0].min() - 5), max(xhi, pts[:, 0].max() + 5)
        ylo, yhi = min(ylo, pts[:, 1].min() - 0.05), max(yhi, pts[:, 1].max() + 0.05)
        xlo, ylo = max(xlo, 0.0), max(ylo, 0.0)
    c = np.linspace(max(xlo, 1.0), xhi, 200)
    for v in HUMAN_SPEED_M_S:
        ax.plot(c, 60.0 * v / c, ls="--", lw=0.8, color="0.45")
        ax.text(xhi - 0.5, 60.0 * v / (xhi - 0.5), f"{v:g} m/s ", fontsize=7, color="0.35", ha="right",
                va="bottom", clip_on=True)
    if len(pts):
        sc = ax.scatter(pts[:, 0], pts[:, 1], c=pts[:, 2], cmap="viridis", s=22, zorder=3, ec="k", lw=0.3,
                        label="steps")
        fig.colorbar(sc, ax=ax, label="time [s]")
    else:
        ax.text(0.5, 0.5, "no step measured", ha="center", va="center", transform=ax.transAxes, color="0.4")
    tg = {(a["target_cadence_steps_per_min"], a["target_step_length_m"]) for a in run.active
          if math.isfinite(a["target_cadence_steps_per_min"]) and math.isfinite(a["target_step_length_m"])}
    for i, (tc, ts) in enumerate(sorted(tg)):
        ax.plot(tc, ts, "X", mfc="none", mec="k", mew=1.5, ms=12, zorder=4, label="target" if i == 0 else None)
    ax.set_xlim(xlo, xhi)
    ax.set_ylim(ylo, yhi)
    ax.set_xlabel("cadence [steps/min]")
    ax.set_ylabel("step length [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    _title(fig, run, "Gait in the cadence-step-length plane")
    return _save(fig, path)


def _as_run(bag_or_run):
    from .run import Run, load_run

    return bag_or_run if isinstance(bag_or_run, Run) else load_run(bag_or_run)


def default_plot_dir(run) -> Path:
    """``<bag>/figures`` (next to the .mcap file for a bare file)."""
    p = Path(run.path)
    return (p.parent if p.is_file() else p) / "figures"


def plot_bag(bag, out_dir=None) -> list[Path]:
    """Write the standard figures of a run (see the module docstring); returns their paths."""
    run = _as_run(bag)
    out = Path(out_dir) if out_dir is not None else default_plot_dir(run)
    if out.exists() and not out.is_dir():
        raise VisualError(f"--out {out} is a file; name a directory for the figures")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise VisualError(f"cannot create the figure directory {out}: {exc.strerror}") from None
    kin = Kinematics(run.params)
    steps = step_table(run, kin)
    return [fig_joint_angles(run, out / "joint_angles.png", kin),
            fig_activations(run, out / "muscle_activations.png"),
            fig_grf(run, out / "ground_reaction_forces.png"),
            fig_targets(run, out / "cadence_step_length.png", steps),
            fig_region(run, out / "gait_region.png", steps)]


def plot_targets(bag, out=None) -> Path:
    """The PNG of cadence and step length per step against time with the targets; default
    ``<bag>/<run-id>_cadence_step_length.png``."""
    run = _as_run(bag)
    if out is None:
        p = Path(run.path)
        out = (p.parent if p.is_file() else p) / f"{run.run_id}_cadence_step_length.png"
    out = Path(out)
    if not out.parent.is_dir():
        raise VisualError(f"output {out}: the directory {out.parent} does not exist")
    return fig_targets(run, out)
