"""``flexgait render``: a recorded run as a video (MP4 or GIF), replayed into the run's own model.

Replay the recorded /body_state of a bag into the MuJoCo model generated from the bag's own
parameter file (manifest.json) and render it offscreen (MUJOCO_GL=egl): muscles coloured by
activation (blue 0 to red 1), foot contacts, ground reaction forces (1 m per 1000 N), and the
time, gait command and last step's cadence and step length as text.
"""
from __future__ import annotations

import sys

from . import add_recorded_run


def add_arguments(p) -> None:
    add_recorded_run(p, __doc__, "FILE", "output .mp4 (H.264) or .gif (default: <bag>/<run-id>.mp4)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second of bag time (default 30)")
    p.add_argument("--width", type=int, default=640, help="frame width in pixels (default 640)")
    p.add_argument("--height", type=int, default=480, help="frame height in pixels (default 480)")
    p.add_argument("--camera", default="follow", choices=("follow", "side", "front"),
                   help="follow: a free camera beside the trunk (default); side, front: the model's tracking cameras")
    p.add_argument("--from", dest="t_from", type=float, metavar="S", help="start at S seconds of bag time")
    p.add_argument("--to", dest="t_to", type=float, metavar="S", help="end at S seconds of bag time")
    p.add_argument("--no-text", action="store_true", help="leave the text overlay out")
    p.add_argument("--fast", action="store_true",
                   help="no antialiasing and no shadows: about 4x faster with Mesa's software GL")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def main(args) -> int:
    from ..visual.errors import GLBackendError, VisualError, warnings_to_stderr
    from ..visual.gl import check_backend

    tty = sys.stderr.isatty()

    def progress(done, total, wall):
        # one updating line on a terminal, a line per tenth in a log
        if not args.quiet and (done == total or done % max(1, total // 10) == 0):
            text = f"rendering: {done}/{total} frames ({done / wall if wall > 0 else 0:.1f} frames/s)"
            print(("\r" + text) if tty else text, end="\n" if done == total or not tty else "",
                  file=sys.stderr, flush=True)

    try:
        check_backend()    # before `import mujoco`: with a broken backend even the import fails
        from ..visual import render_bag

        with warnings_to_stderr("flexgait render"):
            out = render_bag(args.bag, args.out, fps=args.fps, width=args.width, height=args.height,
                             camera=args.camera, t_from=args.t_from, t_to=args.t_to, overlay=not args.no_text,
                             quality="fast" if args.fast else "high", progress=progress)
    except (VisualError, GLBackendError) as exc:
        print(f"flexgait render: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        print(out)
    return 0
