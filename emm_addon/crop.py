"""The part of the frame a sequencer morph needs, and where its strip goes (numpy only).

Titles fill a small band of a video frame. Morphing and writing only the box around
both silhouettes (plus a margin for the shapes in between) is several times faster at
HD, and the image strip puts the box back at its place with a whole-pixel offset.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Room around both shapes for the intermediate ones, as a share of the frame's long side.
MARGIN = 0.04
MIN_MARGIN = 8


@dataclass(frozen=True)
class Box:
    """Rows y0:y0+h and columns x0:x0+w of a frame of height H and width W."""

    y0: int
    x0: int
    h: int
    w: int
    H: int
    W: int

    def take(self, mask: np.ndarray) -> np.ndarray:
        """The box's part of a full-frame mask."""
        return mask[self.y0 : self.y0 + self.h, self.x0 : self.x0 + self.w]

    def offset(self) -> tuple[int, int]:
        """The strip offset (x right, y up, pixels) that puts a centred w x h image here."""
        return self.x0 - (self.W - self.w) // 2, (self.H - self.h) // 2 - self.y0


def _span(lo: int, hi: int, n: int, margin: int) -> tuple[int, int]:
    """[start, start + size) around [lo, hi] with the margin, inside [0, n), size = n mod 2."""
    a, b = max(0, lo - margin), min(n, hi + 1 + margin)
    # Same parity as the frame: the centred box then sits on whole pixels.
    if (b - a) % 2 != n % 2:
        if b < n:
            b += 1
        elif a > 0:
            a -= 1
    return a, b - a


def frame_box(a: np.ndarray, b: np.ndarray, margin: float = MARGIN) -> Box:
    """The box around the union of masks `a` and `b` (same shape), with a margin."""
    H, W = a.shape
    both = a | b
    rows, cols = np.flatnonzero(both.any(axis=1)), np.flatnonzero(both.any(axis=0))
    if len(rows) == 0:
        return Box(0, 0, H, W, H, W)
    m = max(MIN_MARGIN, round(margin * max(H, W)))
    y0, h = _span(int(rows[0]), int(rows[-1]), H, m)
    x0, w = _span(int(cols[0]), int(cols[-1]), W, m)
    return Box(y0, x0, h, w, H, W)
