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
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import ndimage

from . import pipeline
from .inputs import as_alphas, as_mask, check_pair, check_real
from .pairing import Group, pair
from .parts import check_parts
from .progress import CancelledError
from .result import Flows, MorphResult
from .similarity import Similarity, filled, fit, warp
from .topology import FOUR, holes, speck_size

# A group whose source, once moved, overlaps its target this much is carried by the
# move alone (and the two cross-fade inside it).
CARRY_IOU = 0.85
# A group's similarity must raise its IoU by this much over the IoU in place to be used.
MOVE_GAIN = 0.15
# Below these a group's move is too small to be worth resampling: it morphs in place.
MIN_SHIFT = 0.05  # of the group's size (square root of its filled area)
MIN_SCALE = 0.05  # |log scale|
# Fewest clusters a group's morph uses, whatever its share of the title.
MIN_CLUSTERS = 24


@dataclass
class _GroupMorph:
    """One group's morph: frames in a local box, and how they reach the canvas."""

    group: Group
    times: np.ndarray  # local transport value of each of the title's frames
    sim: Similarity  # source -> target, canvas pixels
    frame_of: Callable[[int], tuple[np.ndarray, tuple[int, int]]]  # title frame -> image, origin
    blend_of: Callable[[int], tuple[np.ndarray, tuple[int, int]]]
    flows: Flows | None = None
    timings: dict[str, float] = field(default_factory=dict)  # the residual morph's stages


def _box(mask: np.ndarray, margin: int) -> tuple[int, int, int, int]:
    ys, xs = np.nonzero(mask)
    return ys.min() - margin, xs.min() - margin, ys.max() + 1 + margin, xs.max() + 1 + margin


def _cut(mask: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """The part of a canvas mask inside a box that may reach past the canvas (zero there)."""
    y0, x0, y1, x1 = box
    out = np.zeros((y1 - y0, x1 - x0), mask.dtype)
    sy0, sx0 = max(0, y0), max(0, x0)
    sy1, sx1 = min(mask.shape[0], y1), min(mask.shape[1], x1)
    out[sy0 - y0 : sy1 - y0, sx0 - x0 : sx1 - x0] = mask[sy0:sy1, sx0:sx1]
    return out


def _paste(canvas: np.ndarray, image: np.ndarray, origin: tuple[int, int]) -> None:
    """Lay `image` (top-left at `origin`) over `canvas`, keeping the larger value."""
    y0, x0 = origin
    h, w = image.shape
    sy0, sx0 = max(0, y0), max(0, x0)
    sy1, sx1 = min(canvas.shape[0], y0 + h), min(canvas.shape[1], x0 + w)
    if sy1 <= sy0 or sx1 <= sx0:
        return
    view = canvas[sy0:sy1, sx0:sx1]
    np.maximum(view, image[sy0 - y0 : sy1 - y0, sx0 - x0 : sx1 - x0], out=view)


def _moved_box(mask: np.ndarray, sim: Similarity, margin: int) -> tuple[int, int, int, int]:
    """The box of a mask's pixels after `sim`, with a margin."""
    ys, xs = np.nonzero(mask)
    corners = np.array(
        [[ys.min(), xs.min()], [ys.min(), xs.max()], [ys.max(), xs.min()], [ys.max(), xs.max()]],
        np.float64,
    )
    moved = sim.apply(corners)
    lo = np.floor(moved.min(axis=0)).astype(int) - margin
    hi = np.ceil(moved.max(axis=0)).astype(int) + 1 + margin
    return int(lo[0]), int(lo[1]), int(hi[0]), int(hi[1])


def _union(a: tuple, b: tuple) -> tuple[int, int, int, int]:
    return min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])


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
    pairing : "auto" pairs parts of one shape (up to move and scale) in reading order,
        carried as themselves, and the rest by a monotone alignment of the reading
        orders (one to one, one to two, two to one, ...); "whole" morphs the shapes as
        one; or a list of (source ids, target ids) groups using every part once.
        Flows never cross groups.
    stagger : in [0, 1); groups start one after another in reading order, each taking
        1 - stagger of the transition (0: all together). The ends stay exact.
    Every other parameter is `core.pipeline.morph`'s, applied to each group.

    Returns
    -------
    MorphResult, with `groups` [(source ids, target ids), ...] in reading order. For a
    group that moves, `flows` lie in the frame its residual was morphed in.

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
    stagger = check_real(stagger, "stagger", 0.0, 1.0)
    if stagger >= 1.0:
        raise ValueError(f"stagger must be below 1 (each group needs some time), got {stagger}")
    options = dict(
        clusters=clusters,
        fuzziness=fuzziness,
        nor_weight=nor_weight,
        smoothness=smoothness,
        blur=blur,
        coherent=coherent,
        min_feature=min_feature,
        dither=dither,
        seed=seed,
        neighbours=neighbours,
        pacing=pacing,
    )
    if pairing == "whole" and source_parts is None and target_parts is None:
        labels_s, labels_d = s.astype(np.int32), d.astype(np.int32)
    else:
        labels_s = check_parts(source_parts, s, "source_parts")
        labels_d = check_parts(target_parts, d, "target_parts")
    groups = pair(labels_s, labels_d, pairing)
    if len(groups) == 1 and stagger == 0:
        sim, iou = fit(s, d)
        if _in_place(sim, s, iou, d):
            # One group that does not move: the plain morph, bit for bit.
            result = pipeline.morph(s, d, alphas, progress=progress, **options)
            result.groups = [(groups[0].source, groups[0].target)]
            return result
    return _compose(s, d, labels_s, labels_d, groups, alphas, stagger, options, progress)


def _in_place(sim: Similarity, source: np.ndarray, fitted: float, target: np.ndarray) -> bool:
    """True when a group is better morphed where it is than carried by its similarity.

    The move must be more than a few per cent of the group's size, and it must explain
    the change: laid on the target by it, the source overlaps the target clearly more
    than where it stands (IoU `fitted` against the IoU in place). Two unrelated letters
    of one size (a Q with its tail and an S) have boxes of other sizes; shrinking one
    by that ratio explains nothing and only adds motion.
    """
    size = np.sqrt(filled(source).sum())
    shift = np.hypot(*np.subtract(sim.c_to, sim.c_from))
    small = shift < MIN_SHIFT * size and abs(np.log(sim.scale)) < MIN_SCALE and sim.angle == 0
    union = np.count_nonzero(source | target)
    here = np.count_nonzero(source & target) / union if union else 1.0
    return small or fitted < here + MOVE_GAIN


class _Report:
    """Turns each group's progress into the whole morph's, weighted by the group's area."""

    def __init__(self, callback, weights: Sequence[float]) -> None:
        self.callback = callback
        total = float(sum(weights)) or 1.0
        self.starts = np.r_[0.0, np.cumsum(weights)] / total
        self.group = 0

    def for_group(self, g: int):
        if self.callback is None:
            return None
        lo, hi = self.starts[g], self.starts[g + 1]
        return lambda f: self.callback(lo + (hi - lo) * f)


def _compose(s, d, labels_s, labels_d, groups, alphas, stagger, options, progress) -> MorphResult:
    """Morph every group on its own and lay their frames over each other."""
    total_s, total_d = float(s.sum()), float(d.sum())
    weights = []
    masks = []
    for g in groups:
        gs, gd = np.isin(labels_s, g.source), np.isin(labels_d, g.target)
        masks.append((gs, gd))
        weights.append(float(gs.sum() + gd.sum()))
    report = _Report(progress, weights)
    morphs = []
    for rank, (g, (gs, gd)) in enumerate(zip(groups, masks, strict=True)):
        times = _local_times(alphas, rank, len(groups), stagger)
        share = min(gs.sum(), gd.sum()) / min(total_s, total_d)
        opts = dict(options)
        opts["min_feature"] = min(
            0.25, options["min_feature"] * (total_s + total_d) / weights[rank]
        )
        morphs.append(_morph_group(g, gs, gd, times, share, opts, report.for_group(rank)))
    if progress is not None and progress(1.0) is False:
        raise CancelledError("the morph was cancelled")

    result = MorphResult(
        frames=_Composite(morphs, s, d, alphas, speck_size(s, d, options["min_feature"])),
        binary=None,
        blend=None,
        alphas=alphas,
        flows=_joined_flows(morphs, weights),
        # Seconds per stage, summed over the groups' morphs (carried groups take none).
        timings=_summed([gm.timings for gm in morphs]),
    )
    result.groups = [(g.source, g.target) for g in groups]
    return result


class _Composite:
    """The title's frames made one at a time: every group's frame laid over the canvas."""

    def __init__(
        self, morphs: list[_GroupMorph], s: np.ndarray, d: np.ndarray, alphas, speck: float
    ):
        self.morphs, self.s, self.d, self.alphas = morphs, s, d, alphas
        self.shape = s.shape
        self.speck = speck

    def __len__(self) -> int:
        return len(self.alphas)

    def _render(self, i: int, blend: bool) -> np.ndarray:
        # The ends are the inputs exactly.
        if self.alphas[i] == 0.0:
            return self.s.astype(np.float32)
        if self.alphas[i] == 1.0:
            return self.d.astype(np.float32)
        out = np.zeros(self.shape, np.float32)
        for gm in self.morphs:
            image, origin = (gm.blend_of if blend else gm.frame_of)(i)
            _paste(out, image, origin)
        return out if blend else _clean(out, self.speck)

    def frame(self, i: int) -> np.ndarray:
        return self._render(i, False)

    def blend(self, i: int) -> np.ndarray:
        return self._render(i, True)


def _summed(timings: list[dict[str, float]]) -> dict[str, float]:
    """Every stage's seconds added up over the groups."""
    out: dict[str, float] = {}
    for t in timings:
        for k, v in t.items():
            out[k] = out.get(k, 0.0) + v
    return out


def _clean(frame: np.ndarray, speck: float) -> np.ndarray:
    """The frame with its holes smaller than a speck filled.

    Each group's morph removed its own pinholes, in its own frame; carried to the canvas
    (a residual morphed large and shown small) or laid over another group, a hole can
    shrink below the title's speck size, and it is filled here. (Small pieces are left:
    dropping one in a frame where it is small makes it pop up where it is not.)
    """
    gaps, m = ndimage.label(holes(frame >= 0.5), FOUR)
    if m:
        tiny = np.bincount(gaps.ravel(), minlength=m + 1) < speck
        tiny[0] = False
        frame[tiny[gaps]] = 1.0
    return frame


def _morph_group(
    group: Group,
    gs: np.ndarray,
    gd: np.ndarray,
    times: np.ndarray,
    share: float,
    options: dict,
    progress,
) -> _GroupMorph:
    """One group's morph: carried by its similarity, or its residual morphed and carried."""
    # Room for the blend's blur around the group, in proportion to its size.
    margin = 2 + int(0.15 * max(s for m in (gs, gd) for s in np.ptp(np.nonzero(m), axis=1)))
    box = _union(_box(gs, margin), _box(gd, margin))
    crop_s, crop_d = _cut(gs, box), _cut(gd, box)
    sim_local, iou = fit(crop_s, crop_d)
    origin = np.array(box[:2], np.float64)
    sim = Similarity(
        tuple(np.asarray(sim_local.c_from) + origin),
        tuple(np.asarray(sim_local.c_to) + origin),
        sim_local.scale,
        sim_local.angle,
    )
    soft_s, soft_d = gs.astype(np.float32), gd.astype(np.float32)
    if iou >= CARRY_IOU:
        return _carried(group, times, sim, gs, gd, soft_s, soft_d, margin, progress)
    if _in_place(sim, crop_s, iou, crop_d):
        sim = Similarity(sim.c_from, sim.c_from)
    # The residual is morphed in the frame of the larger shape, so neither end loses
    # detail to being shrunk before the morph.
    to_target = sim.scale >= 1.0
    if sim.is_identity:
        ref_box = box
        ref_s, ref_d = crop_s, crop_d
    elif to_target:
        ref_box = _union(_moved_box(gs, sim, margin), _box(gd, margin))
        shape = (ref_box[2] - ref_box[0], ref_box[3] - ref_box[1])
        ref_s = warp(soft_s, sim, shape, ref_box[:2]) >= 0.5
        ref_d = _cut(gd, ref_box)
    else:
        back = sim.inverse()
        ref_box = _union(_box(gs, margin), _moved_box(gd, back, margin))
        shape = (ref_box[2] - ref_box[0], ref_box[3] - ref_box[1])
        ref_s = _cut(gs, ref_box)
        ref_d = warp(soft_d, back, shape, ref_box[:2]) >= 0.5
    if not ref_s.any() or not ref_d.any():
        ref_s, ref_d = _cut(gs, ref_box), _cut(gd, ref_box)
    unique = np.unique(times)
    clusters = options["clusters"]
    fewest = int(min(ref_s.sum(), ref_d.sum()))
    opts = dict(options)
    opts["clusters"] = int(min(fewest, max(MIN_CLUSTERS, round(clusters * share))))
    # Both reference frames are canvas pixels (at the source or at the target).
    length = max(gs.shape)
    result = pipeline.morph(ref_s, ref_d, unique, progress=progress, canvas_length=length, **opts)
    index = np.searchsorted(unique, times)
    ref_origin = ref_box[:2]
    area_s, area_d = float(gs.sum()), float(gd.sum())
    area_ref_s, area_ref_d = float(ref_s.sum()), float(ref_d.sum())

    def carry(stack_of, i: int) -> tuple[np.ndarray, tuple[int, int]]:
        t = float(times[i])
        if t == 0.0:
            return soft_s, (0, 0)
        if t == 1.0:
            return soft_d, (0, 0)
        image = stack_of()[index[i]]
        if sim.is_identity:
            return image, ref_origin
        # The reference frame sits at the target (or source); T_t lays it in the canvas.
        step = sim.at(t)
        # The scale along the way is set so that the frame's area is the linear one: the
        # residual's own area is linear between its ends, which need not have the ends'
        # ratio of areas (a dot grown to a B's box is a disk, fuller than the B).
        want = (1 - t) * area_s + t * area_d
        have = (1 - t) * area_ref_s + t * area_ref_d
        rel = float(np.sqrt(want / have))
        step = replace(step, scale=rel * sim.scale if to_target else rel)
        move = sim.inverse().then(step) if to_target else step
        # `image` is in reference-box pixels: pixel q lies at q + origin of the frame.
        local = Similarity(
            tuple(np.asarray(move.c_from) - ref_origin), move.c_to, move.scale, move.angle
        )
        seen = image > 0.02
        if not seen.any():
            return np.zeros((1, 1), np.float32), (0, 0)
        out_box = _moved_box(seen, local, 2)
        shape = (out_box[2] - out_box[0], out_box[3] - out_box[1])
        return warp(image, local, shape, out_box[:2]), out_box[:2]

    return _GroupMorph(
        group,
        times,
        sim,
        frame_of=lambda i: carry(lambda: result.frames, i),
        blend_of=lambda i: carry(lambda: result.blend, i),
        flows=_to_canvas(result.flows, ref_origin, sim, to_target),
        timings=result.timings,
    )


# Gaussian width (pixels) that turns a carried letter's pixels into a smooth field, so
# that its outline does not grow a staircase when the letter grows.
CARRY_SMOOTHING = 0.7


def _carried(group, times, sim, gs, gd, soft_s, soft_d, margin, progress) -> _GroupMorph:
    """A group that is one shape moved: carried by the similarity, its ends cross-faded.

    The ends are smoothed a little, moved, and faded into each other; the outline is the
    half level, and the edge is sharpened back to about a pixel's width.
    """
    back = sim.inverse()
    sigma = CARRY_SMOOTHING
    smooth_s = ndimage.gaussian_filter(soft_s, sigma)
    smooth_d = ndimage.gaussian_filter(soft_d, sigma)

    def frame(i: int) -> tuple[np.ndarray, tuple[int, int]]:
        t = float(times[i])
        if t == 0.0:
            return soft_s, (0, 0)
        if t == 1.0:
            return soft_d, (0, 0)
        step = sim.at(t)
        to_d = back.then(step)
        out_box = _moved_box(gs, step, margin)
        shape = (out_box[2] - out_box[0], out_box[3] - out_box[1])
        a = warp(smooth_s, step, shape, out_box[:2])
        b = warp(smooth_d, to_d, shape, out_box[:2])
        level = (1 - t) * a + t * b - 0.5
        # A Gaussian edge of width w rises with slope 1 / (w sqrt(2 pi)) at its middle.
        width = sigma * ((1 - t) * step.scale + t * to_d.scale)
        return np.clip(0.5 + level * width * np.sqrt(2 * np.pi), 0.0, 1.0), out_box[:2]

    if progress is not None:
        progress(1.0)
    centre = (np.asarray([sim.c_from]), np.asarray([sim.c_to]))
    one = Flows(centre[0], centre[1], np.ones(1), np.ones(1), np.ones((1, 1)), np.zeros((1, 1)))
    return _GroupMorph(group, times, sim, frame_of=frame, blend_of=frame, flows=one)


def _to_canvas(flows: Flows, origin, sim: Similarity, to_target: bool) -> Flows:
    """A residual morph's flows with source means at the source and target means at the
    target, in canvas pixels (the residual ran in a box of the target's or source's frame)."""
    src = flows.source_means + np.asarray(origin, np.float64)
    dst = flows.target_means + np.asarray(origin, np.float64)
    if not sim.is_identity:
        if to_target:
            src = sim.inverse().apply(src)
        else:
            dst = sim.apply(dst)
    return replace(flows, source_means=src, target_means=dst)


def _joined_flows(morphs: list[_GroupMorph], weights: list[float]) -> Flows:
    """Every group's flows as one block-diagonal transport: mass never crosses groups."""
    share = np.asarray(weights) / sum(weights)
    parts = [(gm.flows, w) for gm, w in zip(morphs, share, strict=True)]
    ns = sum(f.matrix.shape[0] for f, _ in parts)
    nt = sum(f.matrix.shape[1] for f, _ in parts)
    matrix, cost = np.zeros((ns, nt)), np.zeros((ns, nt))
    i = j = 0
    for f, w in parts:
        a, b = f.matrix.shape
        matrix[i : i + a, j : j + b] = f.matrix * w
        cost[i : i + a, j : j + b] = f.cost
        i, j = i + a, j + b
    return Flows(
        np.vstack([f.source_means for f, _ in parts]),
        np.vstack([f.target_means for f, _ in parts]),
        np.concatenate([f.source_weights * w for f, w in parts]),
        np.concatenate([f.target_weights * w for f, w in parts]),
        matrix,
        cost,
    )
