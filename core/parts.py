"""Parts of a silhouette (letters, pieces): found, checked and put in reading order."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from .inputs import inside as inside_of
from .topology import pieces

# A piece smaller than this fraction of the median piece is a dot or an accent (the dot
# of an i, a period, an umlaut) and belongs to the piece nearest to it.
DOT_FRACTION = 0.3


def parts(mask: np.ndarray) -> np.ndarray:
    """Label a mask's connected pieces 1..n, each dot or accent joined to its nearest piece.

    Parameters
    ----------
    mask : (H, W) array, inside by `core.morph`'s rule (true, or above half of 1 or of
        255), so the labels cover exactly the pixels the morph takes as inside.

    Returns
    -------
    labels : int32 (H, W), 0 outside, k > 0 on the pixels of part k; parts are numbered
        in reading order (lines top to bottom, then left to right).
    """
    labels, n = pieces(inside_of(mask))
    if n <= 1:
        return labels.astype(np.int32)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)[1:]
    small = sizes < DOT_FRACTION * np.median(sizes)
    if small.any() and not small.all():
        big = np.isin(labels, np.flatnonzero(~small) + 1)
        # Every pixel's nearest big-piece pixel; a dot goes to the piece that comes
        # closest to any of its pixels.
        dist, (iy, ix) = ndimage.distance_transform_edt(~big, return_indices=True)
        nearest = labels[iy, ix]
        remap = np.arange(n + 1)
        for k in np.flatnonzero(small) + 1:
            where = labels == k
            remap[k] = nearest[where][np.argmin(dist[where])]
        labels = remap[labels]
    return renumber(labels)


def reading_order(labels: np.ndarray) -> list[int]:
    """The part ids of a label image in reading order: lines top to bottom, then by x."""
    boxes = ndimage.find_objects(labels)
    ids = [k + 1 for k, b in enumerate(boxes) if b is not None]
    if not ids:
        return []
    spans = {k: (boxes[k - 1][0].start, boxes[k - 1][0].stop) for k in ids}
    centres = {}
    for k in ids:
        # Each part's centre from its own box (not a pass over the canvas per part).
        ys, xs = np.nonzero(labels[boxes[k - 1]] == k)
        centres[k] = (ys.mean() + boxes[k - 1][0].start, xs.mean() + boxes[k - 1][1].start)
    lines: list[list[int]] = []
    # Parts join a line when their rows overlap it by half the smaller height: a dot
    # above its letter or a descender below the line stays on the line.
    for k in sorted(ids, key=lambda k: spans[k][0]):
        lo, hi = spans[k]
        for line in lines:
            top = min(spans[j][0] for j in line)
            bottom = max(spans[j][1] for j in line)
            overlap = min(hi, bottom) - max(lo, top)
            if overlap >= 0.5 * min(hi - lo, bottom - top):
                line.append(k)
                break
        else:
            lines.append([k])
    return [k for line in lines for k in sorted(line, key=lambda j: centres[j][1])]


def renumber(labels: np.ndarray) -> np.ndarray:
    """The same parts numbered 1..n in reading order."""
    order = reading_order(labels)
    remap = np.zeros(int(labels.max()) + 1, np.int32)
    remap[order] = np.arange(1, len(order) + 1, dtype=np.int32)
    return remap[labels]


def check_parts(labels: np.ndarray | None, mask: np.ndarray, name: str) -> np.ndarray:
    """Validate user part labels for `mask` (their ids kept), or find the parts if None."""
    if labels is None:
        return parts(mask)
    a = np.asarray(labels)
    if a.shape != mask.shape:
        raise ValueError(
            f"{name} has shape {a.shape} but its mask has shape {mask.shape}: "
            "give one label per pixel of the mask"
        )
    if a.dtype == bool or not np.issubdtype(a.dtype, np.number):
        raise ValueError(f"{name} must be an integer array (0 outside, k > 0 for part k)")
    if not np.issubdtype(a.dtype, np.integer):
        if not np.isfinite(a).all() or (a != np.round(a)).any():
            raise ValueError(f"{name} has non-integer values: use whole part numbers")
        a = a.astype(np.int64)
    if (a < 0).any():
        raise ValueError(f"{name} has negative values: use 0 outside and k > 0 for part k")
    if (a[~mask] != 0).any():
        raise ValueError(
            f"{name} labels {int(np.count_nonzero(a[~mask]))} pixels outside the mask: "
            "set them to 0"
        )
    if (a[mask] == 0).any():
        raise ValueError(
            f"{name} leaves {int(np.count_nonzero(a[mask] == 0))} pixels inside the mask "
            "without a part: give every inside pixel a part number > 0"
        )
    return a.astype(np.int64)


# Ids up to this are renumbered through a table (linear time); larger ones are sorted.
TABLE_IDS = 1 << 20


def compact(labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Labels renumbered 1..n in the order of their ids (int32), and the ids (n,)."""
    top = int(labels.max()) if labels.size else 0
    if top <= TABLE_IDS:
        # Sorting a 4K canvas's labels takes most of a second; counting them, 10 ms.
        ids = np.flatnonzero(np.bincount(labels.ravel(), minlength=top + 1))
        ids = ids[ids > 0]
        if np.array_equal(ids, np.arange(1, len(ids) + 1)):
            return labels.astype(np.int32), ids
        table = np.zeros(top + 1, np.int32)
        table[ids] = np.arange(1, len(ids) + 1, dtype=np.int32)
        return table[labels], ids
    ids, inverse = np.unique(labels, return_inverse=True)
    if ids[0] != 0:  # no background pixel
        return (inverse.reshape(labels.shape) + 1).astype(np.int32), ids
    return inverse.reshape(labels.shape).astype(np.int32), ids[1:]


def renumbered(part_ids: Sequence[int], ids: np.ndarray) -> tuple[int, ...]:
    """Caller's part ids as the 1..n numbers `compact` gave them."""
    return tuple(int(np.searchsorted(ids, k)) + 1 for k in part_ids)
