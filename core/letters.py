"""Per-letter morphing: each group of parts morphs on its own, moved by its own similarity.

`morph` splits the two shapes into parts (letters), pairs them (`pairing.pair`), and for
every group fits the similarity that lays its source on its target (`similarity.fit`).
A group whose shapes match once moved is carried by that map alone; any other morphs
only the residual — source and target laid on each other — by Earth Mover's Morphing in
the frame of the larger one, and that morph is carried along the map. Flows never leave
their group, so a word cannot melt letter into letter, and a letter that moves, grows or
turns keeps its shape. The groups' frames are laid over each other on the canvas.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from . import limbs, pipeline
from .groups import (
    CARRY_IOU,
    Composite,
    fit_group,
    grown,
    in_place,
    joined_flows,
    morph_group,
    slid,
    summed,
)
from .inputs import as_alphas, as_mask, check_flag, check_pair, check_real, check_settings
from .pairing import check_groups, check_pairing, pair
from .parts import check_parts, compact, renumbered
from .pieces import split
from .progress import CancelledError, Progress
from .result import MorphResult
from .similarity import MAX_TURN, Similarity
from .topology import hole_sizes, pieces, speck_size


def _local_times(alphas: np.ndarray, rank: int, count: int, stagger: float) -> np.ndarray:
    """Each title frame's transport value for the group `rank` of `count` (in reading order)."""
    if count == 1 or stagger == 0:
        return alphas.copy()
    start = stagger * rank / (count - 1)
    return np.clip((alphas - start) / (1.0 - stagger), 0.0, 1.0)


def morph(
    source: np.ndarray,
    target: np.ndarray,
    frames: int | Sequence[float] = 24,
    *,
    source_parts: np.ndarray | None = None,
    target_parts: np.ndarray | None = None,
    pairing: str | Sequence = "auto",
    stagger: float = 0.0,
    clusters: int = 200,
    fuzziness: float = 2.0,
    nor_weight: float = 20.0,
    smoothness: float = 0.25,
    blur: float = 0.8,
    coherent: bool = True,
    transport: str = "auto",
    min_feature: float = 0.005,
    dither: bool = True,
    seed: int = 0,
    neighbours: int = 4,
    pacing: str = "even",
    progress: Callable[[float], bool | None] | None = None,
) -> MorphResult:
    """Morph silhouette `source` into `target`, letter by letter, by Earth Mover's Morphing.

    Parameters
    ----------
    source, target : 2-D masks of one shape (bool, 0/1, 0..1 float or 0..255 uint8).
    frames : number of evenly spaced transition values alpha in [0, 1], or the values.
    source_parts, target_parts : int arrays the shape of the masks, 0 outside and k > 0
        on the pixels of part k (a letter); every inside pixel belongs to a part. None
        finds the parts (`core.parts`: connected pieces, dots joined to their letter).
    pairing : "auto" pairs parts of one shape (up to move and scale; of a letter's
        copies, those that move as the other pairs do), carried as themselves unless
        that takes them through parts that morph (then they morph with their
        neighbours), and the rest by a monotone alignment of the reading orders (one to
        one, one to two, two to one, ...); when every part of one side is carried, the
        other side's extra parts grow from nothing (or shrink away) where they stand,
        those at a word's end moving with the nearest group on their line. "whole"
        morphs the shapes as one; or a list of (source ids, target ids) groups using
        every part once. Flows never cross groups.
        Unless "whole", a letter with as many pieces as its counterpart (; -> :,
        % -> ÷) morphs piece by piece, each with the piece at its place (`core.pieces`),
        and limbs both sides of a group have swing about their joints (`core.limbs`).
    stagger : in [0, 1); groups start one after another in reading order, each taking
        1 - stagger of the transition (0: all together). The ends stay exact.
    Every other parameter is `core.pipeline.morph`'s, applied to each group (with at
    most as many clusters as the smaller shape of the group has pixels).

    Returns
    -------
    MorphResult, with `groups` [(source ids, target ids), ...] in reading order (one side
    empty for a part that grows from nothing or shrinks away); `flows`
    hold every group's flows as one block-diagonal transport, source means at the source
    and target means at the target (a carried group is one flow between its centres).

    Each group (S_g, D_g) gets the similarity T(p) = c_D + s R(theta) (p - c_S) that best
    lays S_g on D_g (centres and s from the filled shapes, theta searched). If T(S_g)
    overlaps D_g by IoU >= CARRY_IOU the group is carried: frame(alpha) is
    (1 - a) T_a(S_g) + a (T_a T^-1)(D_g) at 0.5, with T_a the map a fraction a of the
    way (centre on a line, area linear, angle in proportion). Otherwise EMM morphs
    T(S_g) into D_g (or S_g into T^-1(D_g), whichever is the larger frame) and frame a of
    that residual is carried by T_a.
    """
    s = as_mask(source, "source")
    d = as_mask(target, "target")
    alphas = as_alphas(frames)
    check_pair(s, d)
    # Checked here too: a morph whose groups are all carried never reaches the pipeline.
    check_settings(
        clusters, fuzziness, nor_weight, smoothness, blur, min_feature, neighbours, seed,
        pacing, pipeline.PACINGS, transport, pipeline.TRANSPORTS,
    )  # fmt: skip
    check_flag(coherent, "coherent")
    check_flag(dither, "dither")
    # Below 1: each group needs some of the transition's time.
    stagger = check_real(stagger, "stagger", 0.0, 1.0, high_open=True)
    if progress is not None and not callable(progress):
        raise TypeError(
            f"progress must be a function f(fraction) or None, got {type(progress).__name__}"
        )
    options = dict(
        clusters=clusters,
        fuzziness=fuzziness,
        nor_weight=nor_weight,
        smoothness=smoothness,
        blur=blur,
        coherent=coherent,
        transport=transport,
        min_feature=min_feature,
        dither=dither,
        seed=seed,
        neighbours=neighbours,
        pacing=pacing,
    )
    pairing = check_pairing(pairing)
    if pairing == "whole" and source_parts is None and target_parts is None:
        labels_s, labels_d = s.astype(np.int32), d.astype(np.int32)
    else:
        labels_s = check_parts(source_parts, s, "source_parts")
        labels_d = check_parts(target_parts, d, "target_parts")
    # Part ids are numbered 1..n inside: labels are looked up by id (cost grows with the
    # largest one: RGB colours as ids took minutes), and an explicit pairing is checked
    # and the groups reported in the caller's ids.
    (labels_s, ids_s), (labels_d, ids_d) = compact(labels_s), compact(labels_d)
    if not isinstance(pairing, str):
        pairing = [
            (renumbered(g.source, ids_s), renumbered(g.target, ids_d))
            for g in check_groups(pairing, ids_s.tolist(), ids_d.tolist())
        ]
    # Pairing a long text takes seconds before the first group: Esc is heard meanwhile.
    report = Progress(progress)
    groups = pair(labels_s, labels_d, pairing, lambda: report(0.0))
    # Pieces of a group pair with the pieces at their places (the dot of an i with the
    # dot of a j), unless the shapes are morphed whole.
    units, parents = groups, list(range(len(groups)))
    if pairing != "whole":
        labels_s, labels_d, units, parents = split(labels_s, labels_d, groups, min_feature)
    # Limbs swing on their own unless the shapes are morphed whole (`core.limbs`).
    swing = pairing != "whole"
    # A lone silhouette's limbs are looked for once, here, and handed on.
    limbed = _with_limbs(s, d) if swing and len(units) == 1 else None
    if len(units) == 1 and stagger == 0 and not (limbed and len(limbed) > 1):
        # Fitted on the shapes' box, as every group is (not on a 4K canvas). A lone shape
        # may turn past MAX_TURN (an icon upside down), if it stays on the canvas.
        sim, iou, _, crop_s, crop_d, _ = fit_group(s, d, wide=swing)
        if abs(sim.angle) > np.radians(MAX_TURN):
            if _stays_on_canvas(s, sim):
                limbed = [(s, d, sim)]  # the turn handed on to the group's morph
            else:
                sim, iou, _, crop_s, crop_d, _ = fit_group(s, d)
        # The same shape at both ends is carried (it stays as it is): the plain morph
        # would soften it mid-way, a gait's repeated pose too.
        # A shape a little changed where it stands (a pose a frame later) is carried, its
        # outline blended; unless a hole or a piece comes or goes, which the morph opens
        # steadily (a blend of outlines opens a hole late, or at once).
        carried = iou >= CARRY_IOU and _same_topology(crop_s, crop_d)
        if in_place(sim, crop_s, iou, crop_d) and not carried:
            # One group that does not move: the plain morph, bit for bit.
            # As every group's morph does: a shape smaller than the clusters has one per
            # pixel (the pipeline alone refuses, saying so).
            fewest = max(1, int(min(s.sum(), d.sum())))
            opts = dict(options, clusters=min(options["clusters"], fewest))
            result = pipeline.morph(s, d, alphas, progress=progress, **opts)
            result.groups = _reported(groups, ids_s, ids_d)
            return result
    result = _compose(
        s, d, labels_s, labels_d, units, parents, alphas, stagger, options, progress, swing,
        limbed,
    )  # fmt: skip
    result.groups = _reported(groups, ids_s, ids_d)
    return result


def _ride(part: np.ndarray, appear: bool, units: list, morphs: list) -> tuple[np.ndarray, int]:
    """How far (dy, dx) a part with no counterpart moves over the morph: as the word
    around it moves at its place; and on which side the letter it moves with lies (-1
    before it on its line, 1 after it, 0 either side, on another line or none).

    A letter that grows from nothing (or shrinks away) where it stands is passed through
    by the letters that move (THE END -> END: END slides over THE's shrinking E; X -> MAX:
    the X over the growing A). A part with groups on one side only on its line (letters
    added or dropped at a word's end) moves as the nearest of them does; one with groups
    either side (cat -> cart: the r between an a moving left and a t moving right) stands,
    the room for it opening around it. Either way it arrives where it stands (or leaves
    from there).
    """
    ys, xs = np.nonzero(part)
    here_y, here_x = ys.mean(), xs.mean()
    top, bottom = ys.min(), ys.max()
    left, right = [], []  # (distance along the line, move) of the groups either side
    others = []
    for (g, gs, gd, _, _), gm in zip(units, morphs, strict=True):
        if gm is None or not (g.source and g.target):
            continue
        gy, gx = np.nonzero(gd if appear else gs)
        if len(gy) == 0:
            continue
        move = np.subtract(gm.sim.c_to, gm.sim.c_from)
        if gy.max() < top or gy.min() > bottom:  # on another line
            others.append((np.hypot(gy.mean() - here_y, gx.mean() - here_x), move))
            continue
        (left if gx.mean() <= here_x else right).append((abs(gx.mean() - here_x), move))
    if left and right:
        return np.zeros(2), 0
    near = left or right or others
    if not near:
        return np.zeros(2), 0
    side = -1 if near is left else (1 if near is right else 0)
    return min(near, key=lambda e: e[0])[1], side


def _anchors(units: list, morphs: list) -> list:
    """The point each part with no counterpart grows from (None for the others).

    Such parts next to each other in reading order, on one line and growing (or
    shrinking) alike, are a run ("ed" of play -> played) and share one point: the foot
    of the run on the side of the letter they ride with (its middle where they stand
    between two), so the run grows as a word does. Grown each from its own centre, the
    letters floated above the baseline with gaps between them.
    """
    out: list = [None] * len(units)
    runs: list[list[int]] = []
    for rank, (g, gs, gd, _, _) in enumerate(units):
        if morphs[rank] is not None:
            continue
        part = gd if g.target else gs
        ys = np.flatnonzero(part.any(axis=1))
        if runs:
            last = runs[-1][-1]
            lg, ls, ld = units[last][:3]
            prev = ld if lg.target else ls
            py = np.flatnonzero(prev.any(axis=1))
            same_line = ys.min() <= py.max() and py.min() <= ys.max()
            if last == rank - 1 and bool(lg.target) == bool(g.target) and same_line:
                runs[-1].append(rank)
                continue
        runs.append([rank])
    for run in runs:
        masks = [units[r][2] if units[r][0].target else units[r][1] for r in run]
        joint = np.logical_or.reduce(masks)
        ys, xs = np.nonzero(joint)
        _, side = _ride(joint, bool(units[run[0]][0].target), units, morphs)
        x = {-1: xs.min(), 1: xs.max(), 0: 0.5 * (xs.min() + xs.max())}[side]
        for r in run:
            out[r] = (float(ys.max()), float(x))
    return out


def _stays_on_canvas(shape: np.ndarray, sim: Similarity, steps: int = 12) -> bool:
    """Whether `shape` moved by `sim` stays inside its canvas all the way (an arrow
    turned end over end in a wide canvas would be cut off mid-way)."""
    ys, xs = np.nonzero(shape)
    points = np.stack([ys, xs], axis=1)[:: max(1, len(ys) // 4000)].astype(np.float64)
    h, w = shape.shape
    for t in np.linspace(0.0, 1.0, steps + 1)[1:-1]:
        p = sim.at(float(t)).apply(points)
        if p.min() < -0.5 or p[:, 0].max() > h - 0.5 or p[:, 1].max() > w - 0.5:
            return False
    return True


def _reported(groups: list, ids_s: np.ndarray, ids_d: np.ndarray) -> list:
    """The groups in the caller's part ids (they were numbered 1..n inside)."""
    return [
        (tuple(int(ids_s[k - 1]) for k in g.source), tuple(int(ids_d[k - 1]) for k in g.target))
        for g in groups
    ]


def _same_topology(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two masks have as many pieces and as many holes."""
    return pieces(a)[1] == pieces(b)[1] and len(hole_sizes(a)) == len(hole_sizes(b))


def _with_limbs(gs: np.ndarray, gd: np.ndarray) -> list:
    """A group's shapes as [(source, target, None)], or its body, its paired limbs and its
    lone limbs [(body s, body d, None), (limb s, limb d, swing), (limb, empty, Lone), ...]
    (`core.limbs`)."""
    both = gs | gd
    rows, cols = np.flatnonzero(both.any(axis=1)), np.flatnonzero(both.any(axis=0))
    y0, x0 = max(rows[0] - 2, 0), max(cols[0] - 2, 0)
    box = (slice(y0, rows[-1] + 3), slice(x0, cols[-1] + 3))
    ls, ld = limbs.find(gs[box]), limbs.find(gd[box])
    found = limbs.pair(gs[box], gd[box], (ls, ld))
    alone_s = limbs.lone(ls, [a for a, _, _ in found], gd[box])
    alone_d = limbs.lone(ld, [b for _, b, _ in found], gs[box])
    # A letter that is one shape moved is carried whole: cut in two, its limb's swing
    # and its body's move would part at the joint. (A lone limb rides on its body.)
    if not (found or alone_s or alone_d) or (found and fit_group(gs, gd)[1] >= CARRY_IOU):
        return [(gs, gd, None)]
    body_s, body_d = gs.copy(), gd.copy()
    out = []
    for a, b, sim in found:
        ms, md = np.zeros_like(gs), np.zeros_like(gd)
        ms[box], md[box] = a.mask, b.mask
        body_s[box] &= ~a.own
        body_d[box] &= ~b.own
        out.append((ms, md, sim.shifted((y0, x0))))
    slid = []
    kept_s, kept_d = body_s.copy(), body_d.copy()
    for limb, appear in [(a, False) for a in alone_s] + [(b, True) for b in alone_d]:
        own = np.zeros_like(gs)
        own[box] = limb.own
        (body_d if appear else body_s)[own] = False
        moved = limbs.Limb(
            own, own, _shifted(limb.joint, y0, x0), _shifted(limb.tip, y0, x0), limb.width
        )
        empty = np.zeros_like(gs)
        slid.append((empty, own, limbs.Lone(moved, True)) if appear else
                    (own, empty, limbs.Lone(moved, False)))  # fmt: skip
    # A lone limb slides only where the body stays itself, so that where its joint goes
    # is known: on a letter morphed into another, it came loose (ocean -> SKY).
    if slid and (not body_s.any() or not body_d.any() or
                 fit_group(body_s, body_d)[1] < limbs.LONE_BODY_IOU):  # fmt: skip
        body_s, body_d, slid = kept_s, kept_d, []
    if not (out or slid):
        return [(gs, gd, None)]
    out += [
        (ms, md, replace(lone, body=body_d if lone.appear else body_s)) for ms, md, lone in slid
    ]
    return [(body_s, body_d, None), *out]


def _shifted(point: tuple[float, float], dy: int, dx: int) -> tuple[float, float]:
    return (point[0] + dy, point[1] + dx)


class _Report:
    """Turns each group's progress into the whole morph's, weighted by the group's area."""

    def __init__(self, callback, weights: Sequence[float]) -> None:
        self.callback = callback
        total = float(sum(weights)) or 1.0
        self.starts = np.r_[0.0, np.cumsum(weights)] / total

    def for_group(self, g: int):
        if self.callback is None:
            return None
        lo, hi = self.starts[g], self.starts[g + 1]
        return lambda f: self.callback(lo + (hi - lo) * f)


def _compose(
    s, d, labels_s, labels_d, groups, parents, alphas, stagger, options, progress, swing,
    limbed=None,
) -> MorphResult:  # fmt: skip
    """Morph every group on its own and lay their frames over each other.

    parents: each group's place in the reading order (the pieces of one letter share it),
    which sets its start when staggered. swing: limbs both sides of a group have morph on
    their own, swung about their joints; limbed: the sole group's `_with_limbs`, if known.
    """
    count = max(parents) + 1
    total_s, total_d = float(s.sum()), float(d.sum())
    weights = []
    units = []  # (group, source mask, target mask, reading rank, similarity or None)
    for g, parent in zip(groups, parents, strict=True):
        gs, gd = np.isin(labels_s, g.source), np.isin(labels_d, g.target)
        if not (swing and g.source and g.target):
            split = [(gs, gd, None)]
        else:
            split = limbed if limbed is not None and len(groups) == 1 else _with_limbs(gs, gd)
        for ms, md, given in split:
            units.append((g, ms, md, parent, given))
            weights.append(float(ms.sum() + md.sum()))
    report = _Report(progress, weights)
    morphs = []
    body = None
    for rank, (g, gs, gd, parent, given) in enumerate(units):
        times = _local_times(alphas, parent, count, stagger)
        share = min(gs.sum(), gd.sum()) / min(total_s, total_d)
        # Each group's frames are warped to the canvas: soft edges warp to the right
        # place, and the title's frames are made hard afterwards if asked (Composite).
        opts = dict(options, dither=True)
        opts["min_feature"] = min(
            0.25, options["min_feature"] * (total_s + total_d) / weights[rank]
        )
        if not g.source or not g.target:
            morphs.append(None)  # grown once the groups it rides with are known
            continue
        if isinstance(given, limbs.Lone):
            # It rides on the body it comes out of (the unit before its limbs).
            morphs.append(slid(g, times, given, body))
            continue
        morphs.append(morph_group(g, gs, gd, times, share, opts, report.for_group(rank), given))
        if given is None:
            body = morphs[-1]
    # A part riding with its neighbour stays a pixel inside the canvas: never cut off.
    inside = (1, 1, s.shape[0] - 1, s.shape[1] - 1)
    anchors = _anchors(units, morphs)
    for rank, (g, gs, gd, parent, _) in enumerate(units):
        if morphs[rank] is None:
            times = _local_times(alphas, parent, count, stagger)
            part = gd if g.target else gs
            ride, _ = _ride(part, bool(g.target), units, morphs)
            morphs[rank] = grown(g, times, part, bool(g.target), ride, inside, anchors[rank])
    if progress is not None and progress(1.0) is False:
        raise CancelledError("the morph was cancelled")

    result = MorphResult(
        frames=Composite(
            morphs, s, d, alphas, speck_size(s, d, options["min_feature"]), options["dither"]
        ),
        binary=None,
        blend=None,
        alphas=alphas,
        flows=joined_flows(morphs, weights),
        # Seconds per stage, summed over the groups' morphs (carried groups take none).
        timings=summed([gm.timings for gm in morphs]),
    )
    return result
