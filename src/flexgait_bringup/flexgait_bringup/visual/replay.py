"""``render_bag``: a recorded run as a video, replayed into the model of the run's own manifest."""
from __future__ import annotations

import math
import time
from pathlib import Path

from .errors import VisualError
from .renderer import CAMERAS, QUALITIES, FrameRenderer, StateSampler, frame_times
from .video import VideoWriter, check_output

GIF_MAX_BYTES = 2 * 1024 ** 3      # a GIF is assembled in memory (Pillow writes it in one go)


def default_output(run) -> Path:
    """``<bag>/<run-id>.mp4`` for a bag directory, ``<file without _0.mcap>.mp4`` for a .mcap file."""
    p = Path(run.path)
    return (p.parent if p.is_file() else p) / f"{run.run_id}.mp4"


def time_window(body, t_from: float | None, t_to: float | None) -> tuple[float, float]:
    """The rendered interval [t_from, t_to) in bag time, checked against the recording."""
    start, end = float(body.t[0]), body.t_end
    lo = start if t_from is None else float(t_from)
    hi = end if t_to is None else float(t_to)
    span = f"the body state covers {start:.3f} s to {end:.3f} s (simulated time)"
    for name, v in (("--from", lo), ("--to", hi)):
        if not math.isfinite(v):
            raise VisualError(f"{name} {v} is not a finite time; {span}")
    if lo < start - 1e-9 or lo >= end:
        raise VisualError(f"--from {lo:g} s is outside the recording: {span}; choose a start in "
                          f"[{start:.3f}, {end:.3f})")
    if hi > end + 1e-9 or hi <= start:
        raise VisualError(f"--to {hi:g} s is outside the recording: {span}; choose an end in "
                          f"({start:.3f}, {end:.3f}]")
    if hi <= lo:
        raise VisualError(f"--to {hi:g} s must be later than --from {lo:g} s; {span}")
    return lo, min(hi, end)


def render_bag(bag, out=None, fps: float = 30.0, width: int = 640, height: int = 480, camera: str = "follow",
               t_from: float | None = None, t_to: float | None = None, *, overlay: bool = True,
               quality: str = "high", progress=None) -> Path:
    """Render a bag's /body_state to ``out`` (.mp4 or .gif; default ``<bag>/<run-id>.mp4``).

    Frames are taken at t_from + i / fps (see renderer.StateSampler for the sampling rule);
    ``quality`` is "high" (antialiased, shadows) or "fast"; ``progress(done, total, wall_s)`` is
    called after each frame. Returns the written path.
    """
    from .gl import check_backend
    from .overlay import draw_text, overlay_lines
    from .run import load_run

    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and 0 < fps <= 240):
        raise VisualError(f"fps {fps!r} is not allowed: frames per second in (0, 240]")
    if camera not in CAMERAS:
        raise VisualError(f"camera {camera!r} is not one of {', '.join(CAMERAS)}")
    if quality not in QUALITIES:
        raise VisualError(f"quality {quality!r} is not one of {', '.join(QUALITIES)}")
    for what, v in (("width", width), ("height", height)):
        if not isinstance(v, int) or not 16 <= v <= 8192:
            raise VisualError(f"{what} {v!r} is not allowed: a whole number of pixels from 16 to 8192")
    check_backend()   # before reading a long bag: a missing GL library is the quicker answer
    run = load_run(bag)
    lo, hi = time_window(run.body, t_from, t_to)
    out = check_output(out if out is not None else default_output(run), width, height)
    times = frame_times(lo, hi, fps)
    if len(times) == 0:
        raise VisualError(f"the interval {lo:.3f}-{hi:.3f} s is shorter than one frame at {fps:g} fps")
    if out.suffix.lower() == ".gif" and len(times) * width * height * 3 > GIF_MAX_BYTES:
        raise VisualError(f"a GIF of {len(times)} frames at {width} x {height} needs "
                          f"{len(times) * width * height * 3 / 1024 ** 3:.1f} GiB of memory; render an .mp4, "
                          "or shorten it (--from/--to), lower --fps or the frame size")
    with FrameRenderer(run.params, width, height, camera, quality=quality) as fr:
        sampler = StateSampler(run.body, fr.model)
        writer = VideoWriter(out, fps, width, height)
        try:
            t0 = time.perf_counter()
            for i, t in enumerate(times):
                s = sampler.at(float(t))
                frame = fr.render(s["qpos"], s["activation"], s["grf"], s["contact"])
                if overlay:
                    frame = draw_text(frame, overlay_lines(float(t), run.command_at(t), run.last_metrics_at(t)))
                writer.write(frame)
                if progress is not None:
                    progress(i + 1, len(times), time.perf_counter() - t0)
        finally:
            writer.close()
    return out
