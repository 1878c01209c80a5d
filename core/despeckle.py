"""Removal of specks and pinholes from the binary volume, tracked over (alpha, y, x)."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from .topology import EIGHT, FOUR, holes, near, pieces, tube

# Pop-ups are removed up to this many times the speck size.
POPUP_LIMIT = 10.0
# Holes that open and close again mid-way are filled up to this many times the speck size.
BLINK_LIMIT = 10.0
# A larger hole that no end has and that lasts at most this many frames is a broken ring
# closed for a moment (a counter that has become a bay, sealed for a frame).
RING_FLASH = 2
# How far from such a hole (working pixels, about 2 cluster spacings: as thick as a
# stroke gets) its ring is opened again.
RING_REACH = 12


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
    labels, n = ndimage.label(candidate, tube(structure))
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
    enclosed = np.zeros_like(out)
    for t in np.flatnonzero(free):
        enclosed[t] = holes(out[t])
    # Holes are 4-connected (the dual of 8-connected pieces) and followed through hole
    # pixels only: a notch that pinches off into a small hole that then closes is a
    # pinhole for as long as it is enclosed.
    small = _small_parts(enclosed, free, FOUR, min_size)
    pin = _flip_short_lived(enclosed, small, FOUR)
    out[pin] = True
    return out


def _hole_tubes(binary: np.ndarray):
    """Holes followed through the frames: (labels, reaches an end, size in each frame).

    labels is None when no frame has a hole; label 0 (no hole) counts as reaching an end.
    """
    # Padded: background that the shape cuts off against the working grid's edge is
    # outside on the canvas, not a hole.
    enclosed = np.stack([holes(np.pad(frame, 1))[1:-1, 1:-1] for frame in binary])
    labels, n = ndimage.label(enclosed, tube(FOUR))
    if n == 0:
        return None, None, None
    ends = np.zeros(n + 1, bool)
    ends[np.unique(labels[[0, -1]])] = True
    ends[0] = True
    per_frame = np.array([np.bincount(frame.ravel(), minlength=n + 1) for frame in labels])
    return labels, ends, per_frame


def fill_blinking_holes(binary: np.ndarray, fixed: np.ndarray, max_size: float) -> np.ndarray:
    """The labelling with every hole (up to max_size pixels) that opens and closes again
    mid-way filled.

    A hole is followed through the frames by pixel overlap; one that reaches neither
    end frame (the first and last of the volume) belongs to neither shape: a counter
    that blinks while unrelated letters morph. Holes that either end has, or that open
    or close once on the way to it, are kept. `fixed` frames are left as they are.
    """
    labels, anchored, per_frame = _hole_tubes(binary)
    if labels is None:
        return binary
    # The largest a hole gets in any one frame: a counter bigger than that which blinks
    # is a ring broken for a while, and filling it would take the whole letter's area.
    anchored |= per_frame.max(axis=0) > max_size
    blink = ~anchored[labels]
    blink[fixed] = False
    return binary | blink


def open_flashing_rings(binary: np.ndarray, fixed: np.ndarray, min_size: float) -> np.ndarray:
    """The labelling with every large hole that flashes shut mid-way opened again.

    A counter whose ring breaks mid-way (the Q's while it turns into an S) is a bay in
    the frames around; when the cut seals the bay for a frame or two, the counter
    flashes shut and open again. A hole of more than min_size pixels that reaches
    neither end and lasts at most RING_FLASH frames is opened where the frame before or
    the one after has its ring open (whichever leaves the smaller step), so the bay
    stays a bay. Smaller blinking holes are filled instead (`fill_blinking_holes`).
    """
    labels, keep, per_frame = _hole_tubes(binary)
    if labels is None:
        return binary
    keep |= per_frame.max(axis=0) <= min_size
    keep |= (per_frame > 0).sum(axis=0) > RING_FLASH
    out = binary.copy()
    for t in np.flatnonzero(~fixed[1:-1]) + 1:
        for c in np.setdiff1d(np.unique(labels[t]), np.flatnonzero(keep)):
            hole = labels[t] == c
            ring = out[t] & ndimage.binary_dilation(hole, iterations=RING_REACH)
            # Each neighbour's gap opens it; the one that keeps the larger of the two steps
            # to the neighbours smaller is taken, so the bay's mouth moves on evenly.
            opened = [out[t] & ~(ring & ~binary[t + k]) for k in (-1, 1)]
            opened = [o for o in opened if not holes(np.pad(o, 1))[1:-1, 1:-1][hole].any()]
            if opened:
                out[t] = min(
                    opened, key=lambda o: max((o ^ binary[t - 1]).sum(), (o ^ binary[t + 1]).sum())
                )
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
    ends = np.flatnonzero(fixed)
    for t in range(1, len(out)):
        if fixed[t] or not out[t - 1].any():
            continue
        labels, n = pieces(out[t])
        if n < 2:
            continue
        before = near(out[t - 1], radius)
        touching = np.zeros(n + 1, bool)
        touching[np.unique(labels[before])] = True
        # A piece the end shape has there, born away from everything before it (the
        # apostrophe of Rock'n'Roll out of the &), is that piece arriving: removed, it
        # would pop in whole on the last frame instead. (A stroke arriving at a piece
        # the rest already reaches, the third of a w out of a t, is still removed: kept,
        # it is a pop-up the metrics count, where attached on the last frame it is not.)
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        later = ends[ends > t]
        if len(later):
            end_labels, m = pieces(out[later[0]])
            new = np.ones(m + 1, bool)
            new[np.unique(end_labels[before])] = False
            new[0] = False
            # (Not while a speck: it would be one for a frame.)
            arriving = np.zeros(n + 1, bool)
            arriving[np.unique(labels[new[end_labels]])] = True
            touching |= arriving & (sizes * POPUP_LIMIT >= max_size)
        small = sizes <= max_size
        drop = ~touching & small
        drop[0] = False
        out[t][drop[labels]] = False
    return out


def clean(labels: np.ndarray, fixed: np.ndarray, speck: float, reach: int) -> np.ndarray:
    """The labelling without specks, pinholes (below `speck` pixels) and pop-ups.

    A pop-up is a piece born beyond the pop-up `reach` (core.topology) of the previous
    frame; it is removed if it is at most POPUP_LIMIT times the speck size.
    """
    return remove_popups(despeckle(labels, fixed, speck), fixed, reach, POPUP_LIMIT * speck)
