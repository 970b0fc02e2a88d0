#!/usr/bin/env python3
"""Rendering speed of `flexgait render`: frames per second at 640 x 480 (by default).

Poses come from a short in-process run (the plant's qpos every 10 ms, with its activations,
ground reactions and contacts), so the scene holds what a real video holds. For each quality
("high": 4x multisampling and shadows, the default; "fast": neither) three stages are timed
per frame over the same poses:
  render    FrameRenderer.render: pose the model, add muscles/contacts/arrows, GL render, read back
  + text    the same plus the text overlay (Pillow)
  + video   the same plus H.264 encoding (imageio-ffmpeg, a separate ffmpeg process)
The figure is frames per second of wall time (median of --repeat passes). The GL renderer
string says which OpenGL implementation did the work (Mesa llvmpipe = software, on the CPU).

Usage: MUJOCO_GL=egl python bench/render_speed.py [--width 640 --height 480] [--frames 60] [--repeat 3]
"""
import argparse
import statistics
import tempfile
import time
from pathlib import Path


def poses(seconds: float):
    from flexgait_bringup.inprocess import InProcessRunner

    r = InProcessRunner()
    out = []

    def on_tick(runner, sample):
        p = runner.plant
        if p.tick_index % 10 == 0:
            al = p.afferent_layout
            out.append((p.data.qpos.copy(), p.A.copy(), p.grf.ravel().copy(), sample[al.contact] > 0.5))

    r.run(seconds, on_tick=on_tick)
    return r.model, out


def gl_renderer_string() -> str:
    """The GL renderer of the current context (a frame rendered makes the renderer's current)."""
    try:
        from OpenGL import GL

        return GL.glGetString(GL.GL_RENDERER).decode()
    except Exception as exc:  # noqa: BLE001 - informative only
        return f"unknown ({exc})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--frames", type=int, default=60, help="frames per pass (default 60)")
    ap.add_argument("--repeat", type=int, default=3, help="passes per stage; the median is reported")
    a = ap.parse_args()

    from flexgait_bringup.visual.gl import check_backend
    from flexgait_bringup.visual.overlay import draw_text, overlay_lines
    from flexgait_bringup.visual.renderer import FrameRenderer
    from flexgait_bringup.visual.video import VideoWriter

    print(f"backend: MUJOCO_GL={check_backend()}")
    params, states = poses(1.0)
    states = (states * (a.frames // max(len(states), 1) + 1))[:a.frames]
    cmd = {"target_cadence_steps_per_min": 110.0, "target_step_length_m": 0.75, "source": "bench"}
    step = {"cadence_steps_per_min": 105.0, "step_length_m": 0.72}
    with tempfile.TemporaryDirectory() as tmp:
        for quality in ("high", "fast"):
            fr = FrameRenderer(params, a.width, a.height, "follow", quality=quality)
            fr.render(*states[0])   # first frame: shader compilation, buffers
            if quality == "high":
                print(f"GL renderer: {gl_renderer_string()}")
            print(f"\n{a.width} x {a.height}, quality {quality}, {len(states)} frames per pass, "
                  f"median of {a.repeat}")

            def run(text: bool, video: bool) -> float:
                w = VideoWriter(Path(tmp) / "bench.mp4", 30, a.width, a.height) if video else None
                t0 = time.perf_counter()
                for i, s in enumerate(states):
                    img = fr.render(*s)
                    if text:
                        img = draw_text(img, overlay_lines(i / 30, cmd, step))
                    if w is not None:
                        w.write(img)
                if w is not None:
                    w.close()
                return len(states) / (time.perf_counter() - t0)

            for label, text, video in (("render", False, False), ("+ text", True, False), ("+ video", True, True)):
                fps = statistics.median(run(text, video) for _ in range(a.repeat))
                print(f"  {label:<8} {fps:7.1f} frames/s  ({1000 / fps:6.1f} ms per frame)")
            fr.close()


if __name__ == "__main__":
    main()
