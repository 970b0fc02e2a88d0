"""Text overlaid on video frames (Pillow, with the DejaVu Sans font that matplotlib ships)."""
from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path

import numpy as np

MARGIN_FRAC = 0.015       # of the frame height, around the text box
LINE_SPACING = 1.25


@lru_cache(maxsize=8)
def _font(size: int):
    from PIL import ImageFont

    try:
        import matplotlib

        path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"
        return ImageFont.truetype(str(path), size)
    except (ImportError, OSError):
        # Pillow's own bitmap font: always there, a little coarse
        return ImageFont.load_default(size)


def _fmt(x: float, fmt: str, unit: str) -> str:
    return f"{x:{fmt}} {unit}" if x is not None and math.isfinite(x) else "-"


def overlay_lines(t: float, command: dict | None, metrics: dict | None) -> list[str]:
    """The overlay text of one frame: time, the gait command in force, the last step's measures."""
    lines = [f"t = {t:6.2f} s"]
    if command is None:
        lines.append("command: none recorded")
    else:
        c, s = command["target_cadence_steps_per_min"], command["target_step_length_m"]
        if math.isfinite(c) and math.isfinite(s):
            lines.append(f"command: {c:.1f} steps/min, {s:.3f} m")
        else:
            lines.append(f"command: explicit ({command['source'] or 'parameters'})")
    if metrics is None:
        lines.append("last step: none yet")
    else:
        lines.append(f"last step: {_fmt(metrics['cadence_steps_per_min'], '.1f', 'steps/min')}, "
                     f"{_fmt(metrics['step_length_m'], '.3f', 'm')}")
    return lines


def draw_text(frame: np.ndarray, lines: list[str]) -> np.ndarray:
    """The frame with ``lines`` in the top-left corner, on a translucent dark box."""
    from PIL import Image, ImageDraw

    h = frame.shape[0]
    size = max(9, int(round(h / 32)))
    font = _font(size)
    m = max(2, int(round(MARGIN_FRAC * h)))
    step = int(round(size * LINE_SPACING))
    width = max(int(font.getlength(s)) for s in lines)
    # only the box is composited (a whole-frame composite costs more than the text)
    x1 = min(frame.shape[1], 4 * m + width)
    y1 = min(h, 3 * m + step * len(lines))
    box = Image.fromarray(np.ascontiguousarray(frame[:y1, :x1])).convert("RGBA")
    layer = Image.new("RGBA", box.size, (0, 0, 0, 0))
    draw = ImageDraw.Draw(layer)
    draw.rectangle([m, m, 3 * m + width, 2 * m + step * len(lines)], fill=(20, 24, 32, 150))
    for i, s in enumerate(lines):
        draw.text((2 * m, int(1.5 * m) + i * step), s, font=font, fill=(255, 255, 255, 255))
    out = np.array(frame)
    out[:y1, :x1] = np.asarray(Image.alpha_composite(box, layer).convert("RGB"))
    return out
