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

import numpy as np
from scipy import ndimage

from .topology import EIGHT, pieces

# The levels, as fractions of a frame's threshold, at which torn pieces are looked for
# joins, highest first: a join is taken at the highest level that has one.
LEVELS = np.linspace(0.95, 0.25, 15)
# A bridge's half-width over the half-width of the thinner stroke it joins.
NECK = 0.2


def significant(mask: np.ndarray, least: float) -> int:
    """Number of 8-connected pieces of at least `least` pixels."""
    lab, n = pieces(mask)
    return int((np.bincount(lab.ravel(), minlength=n + 1)[1:] >= least).sum())


def join_pieces(
    labels: np.ndarray,
    blend: np.ndarray,
    thresholds: np.ndarray,
    fixed: np.ndarray,
    allowed: int,
    least: float,
) -> np.ndarray:
    """The labelling with each free frame's pieces of >= `least` voxels joined to `allowed`.

    labels, blend: (T, H, W) labelling and the blend it was cut from; thresholds: each
    frame's level; fixed: frames that are ends and stay as they are.
    """
    out = labels.copy()
    for j in np.flatnonzero(~np.asarray(fixed)):
        out[j] = _join(labels[j], blend[j], float(thresholds[j]), allowed, least)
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
    half = max(1.0, NECK * min(_half_width(src), _half_width(dst)))
    wide = ndimage.distance_transform_edt(~path) <= half
    out = np.zeros_like(region)
    out[box] = wide
    return out


def _half_width(mask: np.ndarray) -> float:
    """About half a stroke's width: area over the outline's length (w L / 2 L)."""
    edge = mask & ~ndimage.binary_erosion(mask, EIGHT)
    return float(mask.sum()) / max(1, int(edge.sum()))
