"""``with`` blocks for the objects that hold something open until their ``close()``: the bag
reader and writer, the frame renderer and the video writer."""
from __future__ import annotations

from typing import Self


class ClosedOnExit:
    """Mixin: ``with obj:`` gives ``obj`` itself and calls ``obj.close()`` when the block ends,
    whatever happened inside it (a bag writer so keeps what it recorded)."""

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
