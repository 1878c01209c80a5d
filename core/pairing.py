"""Which parts of the source morph into which parts of the target.

Parts of one shape (a letter both titles share) pair with each other in reading order and
are carried as themselves, unless their way passes parts that morph, which they would
slide through and stack with. The rest pair by a monotone alignment of the two reading
orders that lets counts differ between neighbours (one to one, one to two, two to one,
...), so each letter's mass stays in its group and the middle of a word cannot melt.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy import ndimage
from scipy.optimize import linear_sum_assignment

from .parts import reading_order
from .similarity import Similarity, filled, warp

# Parts whose outlines overlap at least this much, once moved and scaled onto each
# other, are the same shape.
SAME_IOU = 0.9
# A shape and its twin whose areas are within this ratio are one size (one font size).
SAME_SIZE = 1.25
# A copy of a letter moves as its NEIGHBOURS nearest letters with one twin do.
NEIGHBOURS = 3
# Group sizes the alignment may use: (source parts, target parts).
STEPS = ((1, 1), (1, 2), (2, 1), (1, 3), (3, 1))
# The alignment's cost of a group: (shape difference + POSITION x place difference +
# HEIGHT x |log of the parts' heights' ratio|) per part it holds, + MERGE per part beyond one
# to one.
POSITION = 1.0
MERGE = 0.25
HEIGHT = 1.0
# The alignment looks at most this many parts off the two orders' diagonal: a title's
# letters never pair with one that far from their place, and a long text (a paragraph
# of 160 letters) would otherwise cost minutes of shape comparisons before its morph.
BAND = 12
# Beyond this many shared letters, those that cross morphing letters are dropped in
# batches (see `pair`).
MANY_SHARED = 32
PAIRINGS = ("auto", "whole")


@dataclass(frozen=True)
class Group:
    """Parts that morph into each other; `same` when they are one shape, moved and scaled."""

    source: tuple[int, ...]
    target: tuple[int, ...]
    same: bool = False


@dataclass
class _Part:
    """A part cut out of its label image: its pixels, place and size."""

    ids: tuple[int, ...]
    mask: np.ndarray  # bool crop
    origin: tuple[int, int]  # canvas pixel of the crop's (0, 0)
    centre: tuple[float, float]  # centre of the filled part, canvas pixels
    area: float  # filled area

    @classmethod
    def of(cls, labels: np.ndarray, ids: Sequence[int], objects: list) -> _Part:
        # Work in the parts' joint box only (objects: ndimage.find_objects of labels): a
        # 4K canvas holds a title's letters in a small part of it.
        boxes = [objects[k - 1] for k in ids]
        y0 = min(b[0].start for b in boxes if b is not None)
        y1 = max(b[0].stop for b in boxes if b is not None)
        x0 = min(b[1].start for b in boxes if b is not None)
        x1 = max(b[1].stop for b in boxes if b is not None)
        mask = np.isin(labels[y0:y1, x0:x1], ids)
        ys, xs = np.nonzero(mask)
        lo = (int(ys.min()) + y0, int(xs.min()) + x0)
        crop = mask[ys.min() : ys.max() + 1, xs.min() : xs.max() + 1]
        full = filled(np.pad(crop, 1))[1:-1, 1:-1]
        fy, fx = np.nonzero(full)
        centre = (float(fy.mean()) + lo[0], float(fx.mean()) + lo[1])
        return cls(tuple(ids), crop, lo, centre, float(full.sum()))


def shape_distance(a: _Part, b: _Part) -> float:
    """1 - IoU of two parts laid on each other by their centres and sizes (no turn)."""
    pad = 2
    sa, sb = np.pad(a.mask, pad), np.pad(b.mask, pad)
    sim = Similarity(
        (a.centre[0] - a.origin[0] + pad, a.centre[1] - a.origin[1] + pad),
        (b.centre[0] - b.origin[0] + pad, b.centre[1] - b.origin[1] + pad),
        float(np.sqrt(b.area / a.area)),
    )
    side = max(*sa.shape, *sb.shape)
    zoom = min(1.0, 64.0 / side)
    # Both laid on one grid by one resampling: zoomed apart, each on a grid rounded to
    # whole pixels, the IoU moved by several per cent between a title at 256 and at 512
    # px, enough to flip a near tie of the alignment (EMM -> OK: EM -> O or MM -> K).
    out = (int(np.ceil(sb.shape[0] * zoom)), int(np.ceil(sb.shape[1] * zoom)))
    scaled = Similarity(sim.c_from, tuple(zoom * np.asarray(sim.c_to)), zoom * sim.scale)
    moved = warp(sa.astype(np.float32), scaled, out) >= 0.5
    want = warp(sb.astype(np.float32), Similarity((0.0, 0.0), (0.0, 0.0), zoom), out) >= 0.5
    union = np.count_nonzero(moved | want)
    return 1.0 - (np.count_nonzero(moved & want) / union if union else 1.0)


def _places(parts: list[_Part]) -> np.ndarray:
    """Each part's centre relative to the title's centres, (y, x), their longer span 1.

    One scale for both axes: on one line the centres of "hello" differ in height by a
    few pixels (an e is lower than an l), which spread to the whole of [0, 1] set the
    e a whole title's width from the E of "HELLO", all of whose centres are level.
    """
    c = np.array([p.centre for p in parts])
    lo, span = c.min(axis=0), float(np.ptp(c, axis=0).max())
    return (c - lo) / (span if span > 0 else 1.0)


def _same_pairs(
    src: list[_Part], dst: list[_Part], tick: Callable[[], None]
) -> list[tuple[int, int]]:
    """(i, j) of source and target parts of one shape: as many as can pair, and of the
    copies of a letter those that move as the others do.

    A word that stays (THE END -> END, Welcome -> come) moves its letters together; a
    letter with a copy elsewhere (THE's E) would pair first in reading order and slide
    through the word while the word's own E shrank away. So the pairs are an assignment
    that takes the most pairs and, among those, the least distance from the middle move
    of all the candidates; then again, each copy with the least distance from the move
    of the paired letters nearest it, so that words swapped move as words.
    """
    candidates = []
    # A paragraph repeats its letters: each pair of distinct glyph images is compared once.
    looks_s = [(p.mask.shape, p.mask.tobytes()) for p in src]
    looks_d = [(p.mask.shape, p.mask.tobytes()) for p in dst]
    same: dict[tuple, bool] = {}
    for i, a in enumerate(src):
        tick()
        for j, b in enumerate(dst):
            ratio = (a.mask.shape[0] / a.mask.shape[1]) / (b.mask.shape[0] / b.mask.shape[1])
            if not 0.8 < ratio < 1.25:
                continue
            key = (looks_s[i], looks_d[j])
            if key not in same:
                same[key] = shape_distance(a, b) <= 1.0 - SAME_IOU
            if same[key]:
                candidates.append((i, j))
    if not candidates:
        return []
    moves = np.array([np.subtract(dst[j].centre, src[i].centre) for i, j in candidates])

    def assigned(typical: np.ndarray) -> list[tuple[int, int]]:
        off = np.linalg.norm(moves - typical, axis=1)
        # Pairing counts first: each candidate is worth more than any distance can cost.
        worth = 1.0 + 2.0 * float(off.max())
        cost = np.zeros((len(src), len(dst)))
        for (i, j), o in zip(candidates, off, strict=True):
            cost[i, j] = o - worth
        rows, cols = linear_sum_assignment(cost)
        return sorted((int(i), int(j)) for i, j in zip(rows, cols, strict=True) if cost[i, j] < 0)

    middle = np.median(moves, axis=0)
    pairs = assigned(middle)
    # Then each copy moves as the letters around it do: words swapped (RED BLUE -> BLUE
    # RED) move apart as words, where the middle move of the whole title sent each E to
    # the other word's E. "Around it" is the nearest letters that have one twin only
    # (R and D around RED's E), and only where two or more of them are paired: one alone
    # may be a letter that is dropped below for crossing the rest.
    count = np.bincount([i for i, _ in candidates], minlength=len(src))
    sure = {i: np.subtract(dst[j].centre, src[i].centre) for i, j in pairs if count[i] == 1}
    if len(sure) >= 2 and count.max() > 1:
        centres = np.array([p.centre for p in src])
        typical = np.empty_like(moves)
        for k, (i, _) in enumerate(candidates):
            others = sorted(
                (o for o in sure if o != i),
                key=lambda o: float(np.hypot(*(centres[o] - centres[i]))),
            )
            near = others[:NEIGHBOURS]
            typical[k] = np.median([sure[o] for o in near], axis=0) if len(near) >= 2 else middle
        pairs = assigned(typical)
    return pairs


def _align(
    src: list[int], dst: list[int], cost, tick: Callable[[], None] = lambda: None
) -> list[tuple[tuple[int, ...], tuple[int, ...]]] | None:
    """The cheapest monotone split of two sequences into groups of STEPS sizes (or None).

    tick: called once per source part, so a long alignment can be cancelled.
    """
    n, m = len(src), len(dst)
    best = np.full((n + 1, m + 1), np.inf)
    back: dict[tuple[int, int], tuple[int, int]] = {}
    best[0, 0] = 0.0
    for i in range(n + 1):
        tick()
        # Only within BAND of the diagonal from (0, 0) to (n, m).
        middle = i * m / max(n, 1)
        for j in range(max(0, int(middle) - BAND), min(m, int(np.ceil(middle)) + BAND) + 1):
            if not np.isfinite(best[i, j]):
                continue
            for di, dj in STEPS:
                if i + di > n or j + dj > m:
                    continue
                c = best[i, j] + cost(tuple(src[i : i + di]), tuple(dst[j : j + dj]))
                if c < best[i + di, j + dj]:
                    best[i + di, j + dj] = c
                    back[(i + di, j + dj)] = (di, dj)
    if not np.isfinite(best[n, m]):
        return None
    out = []
    i, j = n, m
    while i or j:
        di, dj = back[(i, j)]
        out.append((tuple(src[i - di : i]), tuple(dst[j - dj : j])))
        i, j = i - di, j - dj
    return out[::-1]


def _merged_parts(parts: list, labels: np.ndarray, ids: list[int], objects: list):
    """A cached map from a run of part indices to the part they make together."""

    @cache
    def merged(group: tuple[int, ...]) -> _Part:
        if len(group) == 1:
            return parts[group[0]]
        return _Part.of(labels, [ids[i] for i in group], objects)

    return merged


def pair(
    source_labels: np.ndarray,
    target_labels: np.ndarray,
    pairing: str | Sequence = "auto",
    tick: Callable[[], None] = lambda: None,
) -> list[Group]:
    """Groups of source and target part ids, in the reading order of their sources.

    tick: called now and then; it may raise to stop (a cancelled morph).
    """
    ids_s, ids_d = reading_order(source_labels), reading_order(target_labels)
    pairing = check_pairing(pairing)
    if not isinstance(pairing, str):
        return check_groups(pairing, ids_s, ids_d)
    whole = [Group(tuple(sorted(ids_s)), tuple(sorted(ids_d)))]
    if pairing == "whole" or (len(ids_s) == 1 and len(ids_d) == 1):
        return whole
    objects_s, objects_d = ndimage.find_objects(source_labels), ndimage.find_objects(target_labels)
    src = [_Part.of(source_labels, [k], objects_s) for k in ids_s]
    dst = [_Part.of(target_labels, [k], objects_d) for k in ids_d]
    same = _same_pairs(src, dst, tick)
    # One part on one side is one group (a disk splitting in two, a word into an icon),
    # unless it is a letter of the other side at its size: the I of I -> WIDE is carried
    # and W, D, E grow beside it, where one group melted the whole word from the I (a
    # disk into two small ones is a split, not a disk kept and another grown).
    if (len(ids_s) == 1 or len(ids_d) == 1) and not any(
        1 / SAME_SIZE < dst[j].area / src[i].area < SAME_SIZE for i, j in same
    ):
        return whole
    place_s, place_d = _places(src), _places(dst)
    height_s = np.log([p.mask.shape[0] for p in src])
    height_d = np.log([p.mask.shape[0] for p in dst])

    # Costs and merged parts are kept: the alignment runs again for every carried letter
    # dropped below, over mostly the same groups.
    part_s = _merged_parts(src, source_labels, ids_s, objects_s)
    part_d = _merged_parts(dst, target_labels, ids_d, objects_d)

    @cache
    def cost(a: tuple[int, ...], b: tuple[int, ...]) -> float:
        where = np.linalg.norm(place_s[list(a)].mean(0) - place_d[list(b)].mean(0))
        # Weighted by the parts it holds, so that merging is never a way to pay less.
        size = 0.5 * (len(a) + len(b))
        shape = shape_distance(part_s(a), part_d(b))
        # Heights tell letters apart that the shape distance (sizes made equal) cannot: on
        # a line an x-height letter into an ascender is more of a change than into one
        # of its own height (Summer -> Fall: S -> F and umm -> a, not Su -> F). Each part
        # is compared with each of the other side's, so a capital merged with a small
        # letter pays for the small one.
        high = float(np.mean(np.abs(np.subtract.outer(height_s[list(a)], height_d[list(b)]))))
        return size * (shape + POSITION * where + HEIGHT * high) + MERGE * (2 * size - 2)

    while True:
        groups = _groups(same, len(src), len(dst), cost, tick)
        # A shared letter carried past letters that morph would slide through them, and
        # the two stack: it morphs with its neighbours instead. Shared letters passing
        # each other (an anagram) are carried: nothing else is there to meet.
        crossed = [sum(_crosses(p, g) for g in groups if not g.same) for p in same]
        if not same or max(crossed) == 0:
            break
        # The one crossing most goes, and the alignment is made again without it: the
        # rest may no longer cross. Hundreds of pieces of one shape (dots scattered into
        # other dots) would take as many alignments: there, all that cross go at once
        # (a dot paired with a dot is still carried: its group's fit is a pure move).
        if len(same) > MANY_SHARED:
            same = [p for p, c in zip(same, crossed, strict=True) if c == 0]
        else:
            del same[int(np.argmax(crossed))]
    groups = [
        Group(tuple(ids_s[i] for i in g.source), tuple(ids_d[j] for j in g.target), g.same)
        for g in groups
    ]
    return sorted(groups, key=_reading_key(groups, ids_s, ids_d))


def _groups(
    same: list[tuple[int, int]], n: int, m: int, cost, tick: Callable[[], None]
) -> list[Group]:
    """Groups of part indices: the same-shape pairs, and the rest aligned monotonically."""
    groups = [Group((i,), (j,), True) for i, j in same]
    rest_s = [i for i in range(n) if i not in {a for a, _ in same}]
    rest_d = [j for j in range(m) if j not in {b for _, b in same}]
    if not (rest_s and rest_d):
        # Every part of one side is a letter of the other, moved: the rest of the other
        # side has nothing to morph from. Each such part grows from nothing where it
        # stands (or shrinks away), so the kept letters beside it stay as they are
        # ("Design" -> "Designer": the n is kept, the e and r grow).
        return groups + _unpaired(rest_s, rest_d)
    segments = _segments(same, rest_s, rest_d)
    if segments is None:
        aligned = _align(rest_s, rest_d, cost, tick) or [(tuple(rest_s), tuple(rest_d))]
        return groups + [Group(a, b) for a, b in aligned]
    for seg_s, seg_d in segments:
        if seg_s and seg_d:
            aligned = _align(seg_s, seg_d, cost, tick) or [(tuple(seg_s), tuple(seg_d))]
            groups += [Group(a, b) for a, b in aligned]
        else:
            groups += _unpaired(seg_s, seg_d)
    return groups


def _unpaired(rest_s: list[int], rest_d: list[int]) -> list[Group]:
    """Parts with nothing to morph from or into: each grows (or shrinks) on its own."""
    return [Group((i,), ()) for i in rest_s] + [Group((), (j,)) for j in rest_d]


def _segments(
    same: list[tuple[int, int]], rest_s: list[int], rest_d: list[int]
) -> list[tuple[list[int], list[int]]] | None:
    """The rest cut into the runs between carried letters, or None where those runs do
    not balance as the whole does.

    12:59 -> 1:00: the 1 and the colon are carried, and the 2 between them has nothing
    on the other side; aligned over the whole title it would morph into a 0 past the
    colon, and the colon, carried through it, would be dropped to morph with the 2.
    Cut at the carried letters, the 2 shrinks away where it stands and 59 -> 00. Where
    the runs ask more to grow or shrink than the counts differ by (BLENDER -> MORPH:
    the R carried from the end to the middle would leave BLENDE to squeeze into MO and
    grow P and H), the whole rest is aligned as before.
    """
    anchors = _increasing(sorted(same))
    cuts = [(-1, -1), *anchors, (max(rest_s) + 1, max(rest_d) + 1)]
    runs = [
        ([i for i in rest_s if a < i < b], [j for j in rest_d if c < j < d])
        for (a, c), (b, d) in zip(cuts, cuts[1:], strict=False)
    ]
    runs = [(rs, rd) for rs, rd in runs if rs or rd]
    if sum(abs(len(rs) - len(rd)) for rs, rd in runs) > abs(len(rest_s) - len(rest_d)):
        return None
    return runs


def _increasing(pairs: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """The longest run of `pairs` (sorted by source) whose targets increase too."""
    if not pairs:
        return []
    length, before = [1] * len(pairs), [-1] * len(pairs)
    for k, (_, j) in enumerate(pairs):
        for e in range(k):
            if pairs[e][1] < j and length[e] + 1 > length[k]:
                length[k], before[k] = length[e] + 1, e
    k = int(np.argmax(length))
    out = []
    while k >= 0:
        out.append(pairs[k])
        k = before[k]
    return out[::-1]


def _reading_key(groups: list[Group], ids_s: list[int], ids_d: list[int]):
    """Sort key of groups in the reading order of their sources; a part that grows from
    nothing comes right after the group whose target precedes it."""
    rank_s = {k: r for r, k in enumerate(ids_s)}
    rank_d = {k: r for r, k in enumerate(ids_d)}

    def key(g: Group) -> float:
        if g.source:
            return float(min(rank_s[k] for k in g.source))
        j = min(rank_d[k] for k in g.target)
        before = [min(rank_s[k] for k in h.source) for h in groups if h.source and h.target
                  and min(rank_d[k] for k in h.target) < j]  # fmt: skip
        return max(before, default=-1) + 0.5 + j * 1e-3

    return key


def _side(k: int, ids: tuple[int, ...]) -> int:
    """-1, 0 or 1: part k lies before a group's parts, among them, or after them."""
    return -1 if k < min(ids) else (1 if k > max(ids) else 0)


def _crosses(pair: tuple[int, int], group: Group) -> bool:
    """Whether a carried pair (reading-order indices) passes a group that morphs.

    It does if it lies on another side of the group in the target than in the source:
    past it, or into its span (the mass of "g" -> "s t p" passes a carried "o" that
    lands between the t and the p).
    """
    if not group.source or not group.target:
        return False  # a part growing or shrinking where it stands does not move
    i, j = pair
    return _side(i, group.source) != _side(j, group.target)


def check_pairing(pairing: object) -> str | list:
    """`pairing` checked: "auto", "whole", or a list of groups (a numpy array of them too)."""
    if isinstance(pairing, str) or pairing is None:
        if pairing not in PAIRINGS:
            raise ValueError(
                f"pairing must be one of {', '.join(map(repr, PAIRINGS))} or a list of "
                f"(source ids, target ids) groups, got {pairing!r}"
            )
        return pairing
    return list(pairing)  # a numpy array too: no truth-value test on it later


def check_groups(groups: Sequence, ids_s: list[int], ids_d: list[int]) -> list[Group]:
    """Validate an explicit pairing: every part in exactly one group, none empty."""
    out = []
    seen_s: list[int] = []
    seen_d: list[int] = []
    for g in groups:
        try:
            a, b = g
            a = tuple(int(k) for k in np.atleast_1d(a))
            b = tuple(int(k) for k in np.atleast_1d(b))
        except (TypeError, ValueError):
            raise ValueError(f"each group must be (source ids, target ids), got {g!r}") from None
        if not a or not b:
            raise ValueError(f"group {g!r} is empty on one side: every group needs both")
        seen_s += a
        seen_d += b
        out.append(Group(a, b))
    for name, seen, ids in (("source", seen_s, ids_s), ("target", seen_d, ids_d)):
        if sorted(seen) != sorted(ids):
            raise ValueError(
                f"the groups must use every {name} part {sorted(ids)} exactly once, "
                f"got {sorted(seen)}"
            )
    return out
