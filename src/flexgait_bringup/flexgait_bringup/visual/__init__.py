"""Seeing a recorded run: videos (MuJoCo offscreen rendering) and the standard figures.

    from flexgait_bringup.visual import render_bag, plot_bag, plot_targets
    render_bag(bag)                  # <bag>/<run-id>.mp4, camera following the trunk
    plot_bag(bag)                    # <bag>/figures/*.png
    plot_targets(bag)                # <bag>/<run-id>_cadence_step_length.png

Importing this package does not import MuJoCo (see gl.py: the OpenGL backend is checked
first). docs/VISUALIZATION.md describes the videos and figures.
"""
from __future__ import annotations

from .errors import GLBackendError, VisualError, VisualWarning

__all__ = ["GLBackendError", "VisualError", "VisualWarning", "load_run", "plot_bag", "plot_targets",
           "render_bag"]


def render_bag(bag, out=None, fps: float = 30.0, width: int = 640, height: int = 480, camera: str = "follow",
               t_from: float | None = None, t_to: float | None = None, **kwargs):
    """Render a bag's body state to a video; returns its path (see replay.render_bag)."""
    from .replay import render_bag as _render

    return _render(bag, out, fps=fps, width=width, height=height, camera=camera, t_from=t_from, t_to=t_to,
                   **kwargs)


def plot_bag(bag, out_dir=None):
    """The standard figures of a run as PNGs; returns their paths (see figures.plot_bag)."""
    from .figures import plot_bag as _plot

    return _plot(bag, out_dir)


def plot_targets(bag, out=None):
    """Cadence and step length per step against time with the targets, as one PNG; returns its path."""
    from .figures import plot_targets as _plot

    return _plot(bag, out)


def load_run(bag):
    """A bag's body state, gait events, metrics, commands and model (see run.load_run)."""
    from .run import load_run as _load

    return _load(bag)
