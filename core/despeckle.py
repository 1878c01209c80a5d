"""Removal of specks and pinholes from the binary volume, tracked over (alpha, y, x)."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

EIGHT = np.ones((3, 3), bool)
FOUR = ndimage.generate_binary_structure(2, 1)


def _tube(structure: np.ndarray) -> np.ndarray:
    """A (t, y, x) structure: `structure` within a frame, the same pixel across frames."""
    out = np.zeros((3, 3, 3), bool)
    out[1] = structure
    out[0, 1, 1] = out[2, 1, 1] = True
    return out


def _small_parts(
    volume: np.ndarray, free: np.ndarray, structure: np.ndarray, min_size: float
) -> np.ndarray:
    """Voxels of the free frames that lie in a 2-D component smaller than min_size."""
    out = np.zeros_like(volume)
    for t in np.flatnonzero(free):
        labels, n = ndimage.label(volume[t], structure)
        if n:
            small = np.bincount(labels.ravel(), minlength=n + 1) < min_size
            small[0] = False
            out[t] = small[labels]
    return out


def _flip_short_lived(
    volume: np.ndarray, candidate: np.ndarray, structure: np.ndarray
) -> np.ndarray:
    """Space-time components of candidates that never touch a non-candidate of the same set."""
    labels, n = ndimage.label(candidate, _tube(structure))
    if n == 0:
        return np.zeros_like(candidate)
    keep = np.zeros(n + 1, bool)
    # A component continues into a frame where the same pixel is in the set but is no
    # candidate: it is (part of) a larger feature's life, not a speck.
    for lo, hi in ((slice(1, None), slice(None, -1)), (slice(None, -1), slice(1, None))):
        joined = candidate[lo] & volume[hi] & ~candidate[hi]
        keep[np.unique(labels[lo][joined])] = True
    keep[0] = True
    return ~keep[labels]


def enclosed(mask: np.ndarray) -> np.ndarray:
    """The holes of a mask: background not 4-connected to the canvas border."""
    labels, n = ndimage.label(~mask, FOUR)
    if n == 0:
        return np.zeros_like(mask)
    border = np.zeros(n + 1, bool)
    for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
        border[edge] = True
    border[0] = True
    return ~border[labels]


def despeckle(binary: np.ndarray, fixed: np.ndarray, min_size: float) -> np.ndarray:
    """Remove pieces and enclosed holes that stay below min_size pixels for their whole life.

    Features are followed through the frames by pixel overlap, so a hole that opens from
    a point and grows, or a piece that shrinks away, is kept; a blob or pinhole that
    flickers through a few frames is removed in all of them at once (no flicker).
    Frames where `fixed` is true are left as they are.
    """
    out = binary.copy()
    free = ~fixed
    specks = _flip_short_lived(out, _small_parts(out, free, EIGHT, min_size), EIGHT)
    out[specks] = False
    holes = np.zeros_like(out)
    for t in np.flatnonzero(free):
        holes[t] = enclosed(out[t])
    # Holes are 4-connected (the dual of 8-connected pieces) and followed through hole
    # pixels only: a notch that pinches off into a small hole that then closes is a
    # pinhole for as long as it is enclosed.
    small = _small_parts(holes, free, FOUR, min_size)
    pin = _flip_short_lived(holes, small, FOUR)
    out[pin] = True
    return out


def remove_popups(
    binary: np.ndarray, fixed: np.ndarray, radius: int, max_size: float
) -> np.ndarray:
    """Remove pieces (up to max_size pixels) born away from the previous frame's shape.

    A piece counts as born away when it does not touch the previous frame dilated by
    `radius` pixels. Frames are visited in order, so a removed piece is judged again,
    in the next frame, against the frame as it now is.
    """
    out = binary.copy()
    disk = ndimage.iterate_structure(FOUR, max(1, radius))
    for t in range(1, len(out)):
        if fixed[t] or not out[t - 1].any():
            continue
        labels, n = ndimage.label(out[t], EIGHT)
        if n < 2:
            continue
        near = ndimage.binary_dilation(out[t - 1], disk)
        touching = np.zeros(n + 1, bool)
        touching[np.unique(labels[near])] = True
        small = np.bincount(labels.ravel(), minlength=n + 1) <= max_size
        drop = ~touching & small
        drop[0] = False
        out[t][drop[labels]] = False
    return out
