"""Pieces torn off mid-way joined back, so a frame never has more pieces than its ends.

Where the flows of neighbouring clusters part (a stroke of one letter spread over an arc
of another, a leg whose top moves with the body), the blend between them thins, and the
cut, holding the frame's area, can tear a stroke into pieces that fly apart and meet
again. The blend still joins them at a lower level: each frame whose significant pieces
outnumber the larger end's is given back the thinnest joins that bring it to that count,
each along the path of highest blend between two pieces (its ridge). Joining k pieces
takes k - 1 bridges, so no hole is made.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import ndimage

from .counters import seal_counters
from .despeckle import fill_blinking_holes, open_flashing_rings
from .fragments import drop_fragments
from .topology import EIGHT, half_width, piece_sizes, pieces, speck_size

# Pieces of at least this fraction of min_feature's speck size count when torn pieces are
# joined (0.4 x the default 0.5 % is the 0.2 % the shatter metric counts), or of the mean
# end area when min_feature is 0.
JOIN_FRACTION = 0.4
JOIN_FLOOR = 0.002
# Joins and cuts again at most this often (a second cut may tear a frame elsewhere).
JOIN_ROUNDS = 2
# The levels, as fractions of a frame's threshold, at which torn pieces are looked for
# joins, highest first: a join is taken at the highest level that has one.
LEVELS = np.linspace(0.95, 0.25, 15)
# A bridge's half-width over the half-width of the thinner stroke it joins.
NECK = 0.2


def significant(mask: np.ndarray, least: float) -> int:
    """Number of 8-connected pieces of at least `least` pixels."""
    return int((piece_sizes(mask) >= least).sum())


def torn_piece_size(source: np.ndarray, target: np.ndarray, min_feature: float) -> float:
    """Pixels a piece needs to count as torn off (see JOIN_FRACTION)."""
    return speck_size(source, target, JOIN_FRACTION * min_feature or JOIN_FLOOR)


def join_torn(
    labels: np.ndarray,
    thresholds: np.ndarray,
    blend: np.ndarray,
    fixed: np.ndarray,
    allowed: int,
    least: float,
    labelling: Callable[[np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
    blink: float = 0.0,
    spare: int = 0,
    cores: np.ndarray | None = None,
    drop: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The labelling, thresholds and blend with every torn frame joined and cut again.

    Holes of up to `blink` voxels that open and close mid-way are filled first
    (`core.despeckle.fill_blinking_holes`), larger ones that flash shut for a frame or
    two are opened (`open_flashing_rings`), and those frames are cut again the same way.
    Pieces that have merged do not come apart again: a frame may have at most `spare`
    more pieces than the fewest of every frame before it or of every frame after it
    (`allowed`, the larger end's count plus spare, caps that). cores: the counter cores
    of `core.counters`, whose rings are dammed where still open. Fragments torn off
    mid-way that no end keeps (`core.fragments`) are dropped while they stay small
    (`drop` voxels).

    labelling(blend, keep, kept) -> (labels, thresholds) is the area-keeping cut that
    holds the frames `keep` at `kept`. The bridges are made inside for sure (blend 1)
    and only the torn frames are cut again, so each one's area is taken from the rest
    of its outline, evenly, and the frames around it stay as they were.
    """
    for _ in range(JOIN_ROUNDS):
        filled = open_flashing_rings(fill_blinking_holes(labels, fixed, blink), fixed, blink)
        joined = join_pieces(
            filled, blend, thresholds, fixed, _unmerged(filled, least, allowed, spare), least
        )
        if cores is not None:
            joined = seal_counters(joined, blend, thresholds, fixed, cores)
        joined = drop_fragments(joined, fixed, least, drop)
        torn = (joined != labels).any(axis=(1, 2))
        if not torn.any():
            break
        blend = np.where(joined & ~labels, np.maximum(blend, np.float32(1.0)), blend)
        # Dropped fragments are emptied, so the cut gives their area to the outlines.
        blend = np.where(labels & ~joined, np.float32(0.0), blend)
        labels, again = labelling(blend, ~torn, labels[~torn])
        thresholds = np.where(torn, again, thresholds)
    return labels, thresholds, blend


def _unmerged(labels: np.ndarray, least: float, allowed: int, spare: int) -> np.ndarray:
    """Pieces each frame may have: no more than `spare` beyond the fewest on either side.

    Two letters that have merged into one (D and E into a P) stay merged: a piece torn
    off the merged one later is a fragment flying off, not a letter. A count that
    rises towards the end that has more pieces (a split) is left alone.
    """
    counts = np.array([significant(frame, least) for frame in labels])
    before = np.minimum.accumulate(counts)
    after = np.minimum.accumulate(counts[::-1])[::-1]
    return np.minimum(allowed, np.maximum(before, after) + spare)


def join_pieces(
    labels: np.ndarray,
    blend: np.ndarray,
    thresholds: np.ndarray,
    fixed: np.ndarray,
    allowed: int | np.ndarray,
    least: float,
) -> np.ndarray:
    """The labelling with each free frame's pieces of >= `least` voxels joined to `allowed`.

    labels, blend: (T, H, W) labelling and the blend it was cut from; thresholds: each
    frame's level; fixed: frames that are ends and stay as they are; allowed: one count
    for every frame, or one per frame.
    """
    out = labels.copy()
    allowed = np.broadcast_to(np.asarray(allowed), len(labels))
    for j in np.flatnonzero(~np.asarray(fixed)):
        out[j] = _join(labels[j], blend[j], float(thresholds[j]), int(allowed[j]), least)
    return out


def _join(mask: np.ndarray, field: np.ndarray, tau: float, allowed: int, least: float):
    """One frame's labelling with bridges added until at most `allowed` big pieces remain."""
    lab, n = pieces(mask)
    sizes = np.bincount(lab.ravel(), minlength=n + 1)
    sizes[0] = 0
    big = np.flatnonzero(sizes >= least)
    if len(big) <= max(allowed, 1):
        return mask
    # One voxel of every big piece, largest piece first.
    big = big[np.argsort(-sizes[big], kind="stable")]
    seeds = np.array([np.flatnonzero(lab == p)[0] for p in big])
    out = mask.copy()
    joined, _ = pieces(out)
    count = len(np.unique(joined.flat[seeds]))
    for level in LEVELS * tau:
        comp, _ = pieces((field >= level) | out)
        owner = comp.flat[seeds]
        for c in np.unique(owner):
            members = np.flatnonzero(owner == c)
            for m in members[1:]:
                if count <= allowed:
                    return out
                a, b = joined.flat[seeds[members[0]]], joined.flat[seeds[m]]
                if a == b:
                    continue
                out |= _bridge(joined == a, joined == b, comp == c, field)
                joined, _ = pieces(out)
                count = len(np.unique(joined.flat[seeds]))
        if count <= allowed:
            break
    return out


def _bridge(src: np.ndarray, dst: np.ndarray, region: np.ndarray, field: np.ndarray):
    """The shortest 8-connected path from `src` to `dst` within `region` (along the highest
    blend where paths tie), as thick as a neck between the strokes it joins."""
    rows, cols = np.nonzero(region)
    box = (slice(rows.min(), rows.max() + 1), slice(cols.min(), cols.max() + 1))
    src, dst, reg, f = src[box], dst[box], region[box], field[box]
    dist = np.full(reg.shape, -1, np.int32)
    dist[src] = 0
    front, k = src, 0
    while True:
        k += 1
        front = ndimage.binary_dilation(front, EIGHT) & reg & (dist < 0)
        if not front.any():
            return np.zeros_like(region)
        dist[front] = k
        hit = front & dst
        if hit.any():
            break
    ys, xs = np.nonzero(hit)
    at = int(np.argmax(f[ys, xs]))
    y, x = int(ys[at]), int(xs[at])
    path = np.zeros(reg.shape, bool)
    # Padded by one, so every voxel has eight neighbours to look at.
    dist = np.pad(dist, 1, constant_values=-1)
    high = np.pad(f, 1, constant_values=-np.inf)
    steps = [(dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx]
    while k > 0:
        path[y, x] = True
        k -= 1
        # Back one step towards the source, along the highest blend.
        near = [(y + dy, x + dx) for dy, dx in steps if dist[y + dy + 1, x + dx + 1] == k]
        y, x = max(near, key=lambda q: high[q[0] + 1, q[1] + 1])
    # As thick as the thinner of the two strokes it joins, times NECK.
    half = max(1.0, NECK * min(half_width(src), half_width(dst)))
    wide = ndimage.distance_transform_edt(~path) <= half
    out = np.zeros_like(region)
    out[box] = wide
    return out
