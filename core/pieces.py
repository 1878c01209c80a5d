"""A letter with as many pieces as its counterpart morphed piece by piece (; -> :, % -> ÷).

A letter is one part even where it has several pieces (an i's dot, a semicolon's comma).
Morphed whole, the mass of one piece travels across the empty gap to another where the
two sides' pieces differ in size: half-way from ; to :, a blob of the comma rides up a
hairline to the dot. Where one letter and its counterpart have the same number of
pieces, each piece pairs with the one at its place in the other letter and the pair
morphs on its own, so no mass crosses a gap; a dot that only moves or grows is carried
as itself.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage
from scipy.optimize import linear_sum_assignment

from .pairing import Group
from .topology import pieces, speck_size

# Groups with more pieces than this a side are morphed whole: a text cut into dozens of
# pieces is a drawing, not a letter, and the assignment would pair them arbitrarily.
MAX_PIECES = 8
# A source letter may have at most MAX_EXTRA pieces more than its counterpart and still
# morph piece by piece, where each of those is at most MARK_SHARE of its area (an accent,
# a dot).
MAX_EXTRA = 2
MARK_SHARE = 0.2


def _pieces_of(mask: np.ndarray, least: float) -> np.ndarray | None:
    """Labels 1..k of a mask's pieces of at least `least` pixels, the smaller pieces given
    to the nearest of them (so every pixel has one); None if it has none that large."""
    lab, n = pieces(mask)
    if n == 0:
        return None
    sizes = np.bincount(lab.ravel(), minlength=n + 1)
    sizes[0] = 0
    big = np.flatnonzero(sizes >= least)
    if len(big) == 0:
        return None
    renumber = np.zeros(n + 1, np.int32)
    renumber[big] = np.arange(1, len(big) + 1)
    out = renumber[lab]
    if len(big) < n:
        # Specks (an antialiasing crumb) go with the nearest big piece.
        _, (iy, ix) = ndimage.distance_transform_edt(out == 0, return_indices=True)
        out = np.where(mask, out[iy, ix], 0)
    return out


def _places(labels: np.ndarray, k: int) -> np.ndarray:
    """Each piece's centre, relative to the whole side's and over its size: (k, 2)."""
    index = np.arange(1, k + 1)
    centres = np.array(ndimage.center_of_mass(labels > 0, labels, index)).reshape(k, 2)
    whole = np.array(ndimage.center_of_mass(labels > 0))
    size = np.sqrt(float(np.count_nonzero(labels)))
    return (centres - whole) / size


def _box(objects: list, ids: tuple[int, ...]) -> tuple[slice, slice]:
    """The box holding the parts `ids` (objects: ndimage.find_objects of the labels)."""
    boxes = [objects[k - 1] for k in ids if k - 1 < len(objects) and objects[k - 1]]
    return (
        slice(min(b[0].start for b in boxes), max(b[0].stop for b in boxes)),
        slice(min(b[1].start for b in boxes), max(b[1].stop for b in boxes)),
    )


def split(
    labels_s: np.ndarray, labels_d: np.ndarray, groups: list[Group], fraction: float
) -> tuple[np.ndarray, np.ndarray, list[Group], list[int]]:
    """One-letter groups with as many pieces on both sides, split into one group per pair
    of pieces.

    Pieces count from `fraction` of the group's mean area (smaller ones are specks of the
    piece nearest to them), as a group's morph counts its specks.

    Returns the relabelled parts (a split group's pieces get new ids), the groups to
    morph, and for each of them the index in `groups` of the group it came from.
    """
    out_s, out_d = labels_s, labels_d  # copied on the first split only
    next_s, next_d = int(labels_s.max()) + 1, int(labels_d.max()) + 1
    # Each group is looked at in its own box: a 4K title's letters fill little of it.
    objects_s, objects_d = ndimage.find_objects(labels_s), ndimage.find_objects(labels_d)
    units: list[Group] = []
    parents: list[int] = []
    for index, g in enumerate(groups):
        pieces_s = pieces_d = None
        # One letter into one letter only: in a group that merges letters (two into
        # one), pieces at their places would pair a letter with a dot of the other.
        if len(g.source) == 1 and len(g.target) == 1 and not g.same:
            box_s, box_d = _box(objects_s, g.source), _box(objects_d, g.target)
            gs, gd = np.isin(labels_s[box_s], g.source), np.isin(labels_d[box_d], g.target)
            least = max(1.0, speck_size(gs, gd, fraction))
            pieces_s, pieces_d = _pieces_of(gs, least), _pieces_of(gd, least)
        ks = 0 if pieces_s is None else int(pieces_s.max())
        kd = 0 if pieces_d is None else int(pieces_d.max())
        if not _piecewise(pieces_s, pieces_d, ks, kd):
            units.append(g)
            parents.append(index)
            continue
        # Each piece goes to the one at its place in the other side (relative to the
        # side's centre and size, so a group that moves or grows pairs the same), and of
        # its size: an accent or a dot the other side has not is left over.
        places_s, places_d = _places(pieces_s, ks), _places(pieces_d, kd)
        share_s, share_d = _shares(pieces_s, ks), _shares(pieces_d, kd)
        cost = ((places_s[:, None, :] - places_d[None, :, :]) ** 2).sum(axis=2)
        cost += (share_s[:, None] - share_d[None, :]) ** 2
        rows, cols = linear_sum_assignment(cost)
        if out_s is labels_s:
            out_s, out_d = labels_s.copy(), labels_d.copy()
        for i, j in zip(rows, cols, strict=True):
            out_s[box_s][pieces_s == i + 1] = next_s
            out_d[box_d][pieces_d == j + 1] = next_d
            units.append(Group((next_s,), (next_d,)))
            parents.append(index)
            next_s += 1
            next_d += 1
        # A piece with no counterpart (é -> e's accent, ï -> i's second dot) shrinks away
        # where it is, as a letter with none does, over the whole morph: morphed with the
        # rest, its mass ran into the body in the first few frames.
        for i in sorted(set(range(ks)) - set(rows.tolist())):
            out_s[box_s][pieces_s == i + 1] = next_s
            units.append(Group((next_s,), ()))
            parents.append(index)
            next_s += 1
    return out_s, out_d, units, parents


def _shares(labels: np.ndarray, k: int) -> np.ndarray:
    """Each piece's share of its side's area."""
    sizes = np.bincount(labels.ravel(), minlength=k + 1)[1:].astype(np.float64)
    return sizes / sizes.sum()


def _piecewise(pieces_s, pieces_d, ks: int, kd: int) -> bool:
    """Whether a letter and its counterpart morph piece by piece: as many pieces (two or
    more), or a few more in the source that are small (accents and dots, not a disk
    split in two, which morphs whole)."""
    if ks == 0 or kd == 0 or max(ks, kd) < 2 or max(ks, kd) > MAX_PIECES:
        return False
    if ks == kd:
        return True
    # Only the source's marks are left over: they shrink away. A target's mark grown from
    # nothing would pop up beside its letter (8 -> i's dot); it comes out of the letter.
    if not 0 < ks - kd <= MAX_EXTRA:
        return False
    # The extra pieces are the smallest ones: each must be small beside the letter.
    shares = np.sort(_shares(pieces_s, ks))
    return bool(shares[: ks - kd].max() <= MARK_SHARE)
