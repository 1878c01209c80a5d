"""The box around masks with a margin: the one definition core and the add-on share."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def box_around(
    masks: Sequence[np.ndarray], margin: float = 0.0, align: int = 1
) -> tuple[slice, slice] | None:
    """Rows and columns holding every mask's pixels plus `margin`, clipped to the canvas.

    Parameters
    ----------
    masks: 2-D masks of one shape (H, W).
    margin: pixels added on every side (may be fractional: the box grows to whole pixels).
    align: the box starts on a multiple of it (a coarser grid's blocks stay whole).

    Returns
    -------
    (rows, cols) slices, or None when no mask has a pixel.
    """
    both = np.logical_or.reduce([np.asarray(m, bool) for m in masks])
    out = []
    for axis, n in enumerate(both.shape):
        used = np.flatnonzero(both.any(axis=1 - axis))
        if len(used) == 0:
            return None
        lo = max(0, int(used[0] - margin)) // align * align
        hi = min(n, int(np.ceil(used[-1] + 1 + margin)))
        out.append(slice(lo, hi))
    return out[0], out[1]
