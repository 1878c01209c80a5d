"""Small fragments torn off a piece mid-way that vanish or merge again, dropped.

Where the cut tears a bit off a stroke, the bit flies on its own for a while and then
shrinks away or merges back: a dot floating in a letter's gap, which no end has. A
piece is followed through the frames by pixel overlap from the frame where it tears off
its parent; if no piece of its line reaches the last frame, it is doomed, and if it
stays small it is dropped for its whole life (the bulge it tore from is absorbed, and
the cut gives its area to the outlines). A split that an end has (the dot of an i, two
disks) reaches that end and is left alone.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from .topology import EIGHT, pieces, tube

# Fragments that vanish and are never larger than this many times the speck size are
# dropped when they tear off; so are those that merge again up to MERGING_SHARE of it
# (their mass comes back at once where they merge: only a dot's worth may). Larger ones
# are left to fly: a bridge to hold them on is a hairline, which reads worse.
FRAGMENT_LIMIT = 10.0
MERGING_SHARE = 0.3
# A piece torn off is a fragment if it is smaller than this share of its largest sibling;
# a piece torn in two larger parts is a split, which the ends decide (core.bridges).
FRAGMENT_SHARE = 0.25
# A piece that overlaps nothing of the previous frame is looked for this many working
# pixels around it.
LINK_REACH = 2


def doomed_fragments(
    labels: np.ndarray, fixed: np.ndarray, least: float
) -> tuple[np.ndarray, np.ndarray]:
    """(T, H, W) bool twice: the fragments torn off mid-way that merge into another
    piece again, and those that vanish, before the last frame.

    A fragment is born in a free frame as a piece of at least `least` pixels whose only
    parent (the piece of the previous frame it overlaps) also has a child over
    1 / FRAGMENT_SHARE times as large; it lives on in the pieces that overlap only
    fragments of its line. A line that reaches a fixed frame is kept (an end has it). A
    piece that overlaps nothing of the previous frame (it moved further than its width)
    is linked through the previous frame grown by LINK_REACH pixels, so that a fast
    fragment is not taken for one that vanished.
    """
    t_len = len(labels)
    labs = [pieces(frame) for frame in labels]
    sizes = [np.bincount(lab.ravel(), minlength=n + 1) for lab, n in labs]
    root: dict[int, int] = {}

    def find(line: int) -> int:
        while root[line] != line:
            root[line] = root[root[line]]
            line = root[line]
        return line

    line_of: list[dict[int, int]] = [{} for _ in range(t_len)]
    kept: set[int] = set()
    merged: set[int] = set()
    for t in range(1, t_len):
        prev, cur = labs[t - 1][0], labs[t][0]
        parents = _links(prev, cur)
        lost = [b for b in range(1, labs[t][1] + 1) if b not in parents]
        if lost:
            grown = ndimage.grey_dilation(prev, size=2 * LINK_REACH + 1)
            far = _links(grown, np.where(np.isin(cur, lost), cur, 0))
            parents.update(far)
        children: dict[int, list[int]] = {}
        for b, ps in parents.items():
            for a in ps:
                children.setdefault(a, []).append(b)
        for b, ps in parents.items():
            lines = [line_of[t - 1][a] for a in ps if a in line_of[t - 1]]
            if lines and len(lines) == len(ps):
                # Only fragments' pixels before it: the same line (lines that meet, one).
                line = find(lines[0])
                for other in lines[1:]:
                    root[find(other)] = line
                if fixed[t]:
                    kept.add(line)
                else:
                    line_of[t][b] = line
                continue
            if lines:
                # A fragment that meets a piece of its own: merged back.
                merged.update(find(line) for line in lines)
            if fixed[t] or lines or len(ps) != 1:
                continue
            siblings = children[ps[0]]
            largest = max(sizes[t][c] for c in siblings)
            if len(siblings) > 1 and least <= sizes[t][b] < FRAGMENT_SHARE * largest:
                line = len(root)
                root[line] = line
                line_of[t][b] = line
    alive = {find(line) for line in kept}
    merging = {find(line) for line in merged} - alive
    out = np.zeros((2, *labels.shape), bool)
    for t, lines in enumerate(line_of):
        for kind, wanted in enumerate((True, False)):
            doomed = [
                b
                for b, line in lines.items()
                if find(line) not in alive and (find(line) in merging) == wanted
            ]
            if doomed:
                out[kind, t] = np.isin(labs[t][0], doomed)
    return out[0], out[1]


def _links(prev: np.ndarray, cur: np.ndarray) -> dict[int, list[int]]:
    """For every piece of `cur`, the pieces of `prev` it overlaps."""
    both = (prev > 0) & (cur > 0)
    width = int(cur.max()) + 1
    # Pairs as one integer each, counted: linear in the pixels (np.unique's sort of
    # row pairs was most of the cost).
    pairs = np.flatnonzero(np.bincount(prev[both] * width + cur[both]))
    parents: dict[int, list[int]] = {}
    for a, b in zip((pairs // width).tolist(), (pairs % width).tolist(), strict=True):
        parents.setdefault(b, []).append(a)
    return parents


def drop_fragments(labels: np.ndarray, fixed: np.ndarray, least: float, drop: float) -> np.ndarray:
    """The labelling without the doomed fragments that stay small: at most `drop` pixels
    in every frame of their life, MERGING_SHARE of that for those that merge again."""
    merging, vanishing = doomed_fragments(labels, fixed, least)
    doomed = merging | vanishing
    if not doomed.any():
        return labels
    # A fragment's whole life goes, so it neither pops nor flickers.
    lives, n = ndimage.label(doomed, tube(EIGHT))
    frames = np.flatnonzero(doomed.any(axis=(1, 2)))
    largest = np.max([np.bincount(lives[t].ravel(), minlength=n + 1) for t in frames], axis=0)
    index = np.arange(n + 1)
    share = np.where(ndimage.maximum(merging, lives, index), MERGING_SHARE, 1.0)
    small = largest <= drop * share
    small[0] = False
    return labels & ~small[lives]
