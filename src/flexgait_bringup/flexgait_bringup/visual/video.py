"""Video files from frames: MP4 (H.264, yuv420p, so that every player opens it) or GIF."""
from __future__ import annotations

from pathlib import Path

from ..closing import ClosedOnExit
from .errors import VisualError

FORMATS = (".mp4", ".gif")


def check_output(path, width: int, height: int) -> Path:
    """The output path, or a VisualError for an unknown format or an odd MP4 frame size."""
    out = Path(path)
    ext = out.suffix.lower()
    if ext not in FORMATS:
        raise VisualError(f"output {out}: the format {ext or '(no extension)'} is not supported; "
                          f"name a {' or '.join(FORMATS)} file")
    if ext == ".mp4" and (width % 2 or height % 2):
        raise VisualError(f"an MP4 (H.264, yuv420p) frame must have an even width and height, not "
                          f"{width} x {height}; choose even --width and --height")
    if not out.parent.exists():
        raise VisualError(f"output {out}: the directory {out.parent} does not exist")
    return out


class VideoWriter(ClosedOnExit):
    """Append frames (H, W, 3 uint8) with ``write``; ``close`` finishes the file."""

    def __init__(self, path, fps: float, width: int, height: int):
        self.path = check_output(path, width, height)
        self.fps = float(fps)
        self.count = 0
        if self.path.suffix.lower() == ".mp4":
            import imageio.v2 as iio

            # macro_block_size=2: keep the requested size (the default 16 would rescale it);
            # -movflags +faststart lets players start before the whole file has loaded
            self._w = iio.get_writer(str(self.path), format="FFMPEG", mode="I", fps=self.fps, codec="libx264",
                                     pixelformat="yuv420p", macro_block_size=2, quality=None,
                                     output_params=["-crf", "20", "-preset", "veryfast", "-movflags", "+faststart"])
            self._frames = None
        else:
            self._w = None
            self._frames = []      # Pillow writes a GIF in one go

    def write(self, frame) -> None:
        if self._w is not None:
            self._w.append_data(frame)
        else:
            self._frames.append(frame)
        self.count += 1

    def close(self) -> Path:
        if self._w is not None:
            self._w.close()
            self._w = None
        elif self._frames is not None:
            import imageio.v3 as iio

            if not self._frames:
                raise VisualError(f"{self.path}: no frames to write")
            # GIF delays are whole centiseconds: 30 fps plays at 1/0.03 = 33.3 fps
            iio.imwrite(self.path, self._frames, plugin="pillow", extension=".gif",
                        duration=1000.0 / self.fps, loop=0)
            self._frames = None
        return self.path
