"""One group of letters morphed on its own, and the groups laid over the canvas.

A group is carried by its similarity (its source and target are one shape, moved), or
its residual — source and target laid on each other by the similarity — is morphed by
Earth Mover's Morphing in the frame of the larger one and carried along; or, when the
similarity explains nothing, it is morphed where it stands. `Composite` makes the title's
frames one at a time from the groups' frames.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import ndimage

from . import pipeline
from .pairing import Group
from .result import Flows
from .similarity import Similarity, filled, fit, iou_at, warp
from .topology import FOUR, hole_sizes, holes, pieces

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
class GroupMorph:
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


def _moved_box(
    mask: np.ndarray, sim: Similarity, margin: int, origin: tuple[int, int] = (0, 0)
) -> tuple[int, int, int, int]:
    """The box of a mask's pixels after `sim`, with a margin (origin: the mask's place)."""
    ys, xs = np.nonzero(mask)
    ys, xs = ys + origin[0], xs + origin[1]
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


def in_place(sim: Similarity, source: np.ndarray, fitted: float, target: np.ndarray) -> bool:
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


class Composite:
    """The title's frames made one at a time: every group's frame laid over the canvas."""

    def __init__(
        self,
        morphs: list[GroupMorph],
        s: np.ndarray,
        d: np.ndarray,
        alphas,
        speck: float,
        dither: bool = True,
    ):
        self.morphs, self.s, self.d, self.alphas = morphs, s, d, alphas
        self.shape = s.shape
        self.speck = speck
        self.dither = dither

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
        if blend:
            return out
        out = _clean(out, self.speck)
        # Carried and warped groups come with soft edges (an outline blend, a bilinear
        # warp) whatever the morph's dither says: without dither, a frame is 0 or 1.
        return out if self.dither else (out >= 0.5).astype(np.float32)

    def frame(self, i: int) -> np.ndarray:
        return self._render(i, False)

    def blend(self, i: int) -> np.ndarray:
        return self._render(i, True)


def summed(timings: list[dict[str, float]]) -> dict[str, float]:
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
    inside = frame >= 0.5
    rows, cols = np.flatnonzero(inside.any(axis=1)), np.flatnonzero(inside.any(axis=0))
    if len(rows) == 0:
        return frame
    # Holes lie within the ink's box; what lies outside it is background on the border.
    box = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    gaps, m = ndimage.label(holes(np.pad(inside[box], 1))[1:-1, 1:-1], FOUR)
    if m:
        tiny = np.bincount(gaps.ravel(), minlength=m + 1) < speck
        tiny[0] = False
        frame[box][tiny[gaps]] = 1.0
    return frame


def fit_group(gs: np.ndarray, gd: np.ndarray, given: Similarity | None = None, wide: bool = False):
    """The group's similarity (canvas pixels) and IoU, fitted on the box of both shapes.

    Returns (sim, iou, box, source crop, target crop, margin): the box holds both shapes
    plus room for the blend's blur, in proportion to the group's size. given: the
    similarity to use (canvas pixels) instead of the fitted one; wide: turns past
    MAX_TURN are fitted too (`similarity.fit`).
    """
    margin = 2 + int(0.15 * max(s for m in (gs, gd) for s in np.ptp(np.nonzero(m), axis=1)))
    box = _union(_box(gs, margin), _box(gd, margin))
    crop_s, crop_d = _cut(gs, box), _cut(gd, box)
    origin = np.array(box[:2], np.float64)
    if given is not None:
        return given, iou_at(crop_s, crop_d, given.shifted(-origin)), box, crop_s, crop_d, margin
    local, iou = fit(crop_s, crop_d, wide)
    # A shape a little changed where it stands (a tooth of a comb longer) overlaps
    # itself best in place: centres and sizes shift with the change.
    union = np.count_nonzero(crop_s | crop_d)
    here = np.count_nonzero(crop_s & crop_d) / union if union else 1.0
    if here >= iou:
        local, iou = Similarity(local.c_from, local.c_from), here
    return local.shifted(origin), iou, box, crop_s, crop_d, margin


def morph_group(
    group: Group,
    gs: np.ndarray,
    gd: np.ndarray,
    times: np.ndarray,
    share: float,
    options: dict,
    progress,
    given: Similarity | None = None,
) -> GroupMorph:
    """One group's morph: carried by its similarity, or its residual morphed and carried.

    given: the group's similarity (a limb's swing about its joint) instead of the fitted one.
    """
    sim, iou, box, crop_s, crop_d, margin = fit_group(gs, gd, given)
    # The ends are kept as the group's box only (a 4K canvas per group would add up).
    org = (int(box[0]), int(box[1]))
    soft_s, soft_d = crop_s.astype(np.float32), crop_d.astype(np.float32)
    if iou >= CARRY_IOU:
        return _carried(group, times, sim, crop_s, org, soft_s, soft_d, margin, progress)
    if given is None and in_place(sim, crop_s, iou, crop_d):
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
        ref_s = warp(soft_s, sim, shape, ref_box[:2], org) >= 0.5
        ref_d = _cut(gd, ref_box)
    else:
        back = sim.inverse()
        ref_box = _union(_box(gs, margin), _moved_box(gd, back, margin))
        shape = (ref_box[2] - ref_box[0], ref_box[3] - ref_box[1])
        ref_s = _cut(gs, ref_box)
        ref_d = warp(soft_d, back, shape, ref_box[:2], org) >= 0.5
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

    def carry(made, i: int) -> tuple[np.ndarray, tuple[int, int]]:
        t = float(times[i])
        if t == 0.0:
            return soft_s, org
        if t == 1.0:
            return soft_d, org
        image = made(index[i])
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

    return GroupMorph(
        group,
        times,
        sim,
        # The residual's frames are made one at a time too: a 4K title's letters would
        # otherwise hold their whole stacks.
        frame_of=lambda i: carry(result.frame, i),
        blend_of=lambda i: carry(result.blend_frame, i),
        flows=_to_canvas(result.flows, ref_origin, sim, to_target),
        timings=result.timings,
    )


# Gaussian width (pixels) that turns a carried letter's pixels into a smooth field, so
# that its outline does not grow a staircase when the letter grows.
CARRY_SMOOTHING = 0.7
# The scale change from which a carried letter is smoothed fully (less, less smoothed).
FULLY_RESCALED = 1.25


def _sharpened(level: np.ndarray, width: float) -> np.ndarray:
    """A smoothed edge (`level`: the field minus 1/2) made about a pixel wide again.

    A Gaussian edge of width w rises with slope 1 / (w sqrt(2 pi)) at its middle.
    """
    return np.clip(0.5 + level * width * np.sqrt(2 * np.pi), 0.0, 1.0)


def _signed_distance(mask: np.ndarray) -> np.ndarray:
    """Pixels to the outline, negative inside (the outline half a pixel past the edge
    pixels' centres)."""
    inside = np.asarray(mask, bool)
    return np.where(
        inside,
        0.5 - ndimage.distance_transform_edt(inside),
        ndimage.distance_transform_edt(~inside) - 0.5,
    ).astype(np.float32)


def _topology(mask: np.ndarray) -> tuple[int, int]:
    """Pieces and holes of a mask."""
    return pieces(mask)[1], len(hole_sizes(mask))


def _level(field: np.ndarray, want: float) -> float:
    """The level of a carried frame's smooth field that is its outline: one half, unless
    the inside there strays from the area `want` by more than half a pixel and a tenth of it.

    A period or a particle 1-2 px wide, smoothed and moved by a fraction of a pixel,
    peaks below one half and would vanish mid-way; a letter's outline moves by far less.
    """
    have = int(np.count_nonzero(field >= 0.5))
    if abs(have - want) <= max(0.5, AREA_SLACK * want):
        return 0.5
    flat = np.sort(field.ravel())[::-1]
    k = int(np.clip(round(want), 1, flat.size))
    level = float(flat[k - 1]) if k == flat.size else 0.5 * float(flat[k - 1] + flat[k])
    return level if level > 0.0 else 0.5


# How far (as a share of its area) a carried frame may stray before `_level` moves its outline.
AREA_SLACK = 0.1

# Signed distance taken for "outside" beyond a carried end's box.
FAR = 1e4


def _carried(group, times, sim, crop_s, org, soft_s, soft_d, margin, progress) -> GroupMorph:
    """A group that is one shape moved: carried by the similarity, its ends blended.

    The ends are smoothed a little and moved; where they agree (one letter moved) the
    outline is their half level, its edge sharpened back to about a pixel's width.
    Where they differ (the same letter in two weights, a pose retouched) a cross-fade
    would show both outlines, half transparent, on the way: there the ends' signed
    distances are blended instead, so the outline moves from one to the other.
    """
    back = sim.inverse()
    # Smoothing is for a letter that grows (its pixels' staircase would grow with it): one
    # carried at its size (moved, turned) is resampled as it is, or a thin italic's
    # 1-px joins break on the way and its counters close until the last frame.
    sigma = CARRY_SMOOTHING * min(1.0, abs(float(np.log(sim.scale))) / np.log(FULLY_RESCALED))
    smooth_s = ndimage.gaussian_filter(soft_s, sigma)
    smooth_d = ndimage.gaussian_filter(soft_d, sigma)
    dist_s = _signed_distance(soft_s >= 0.5)
    dist_d = _signed_distance(soft_d >= 0.5)
    # The same shape in the same place stays exactly as it is: smoothed, its thin parts
    # would soften on the way (a repeated pose of a gait).
    unchanged = sim.is_identity and np.array_equal(soft_s, soft_d)
    area_s, area_d = float(soft_s.sum()), float(soft_d.sum())
    # Pieces and holes both ends have, which every frame of a carried letter keeps.
    kept = _topology(crop_s)
    if kept != _topology(soft_d >= 0.5):
        kept = None

    def frame(i: int) -> tuple[np.ndarray, tuple[int, int]]:
        t = float(times[i])
        if t == 0.0 or unchanged:
            return soft_s, org
        if t == 1.0:
            return soft_d, org
        step = sim.at(t)
        to_d = back.then(step)
        out_box = _moved_box(crop_s, step, margin, org)
        shape = (out_box[2] - out_box[0], out_box[3] - out_box[1])
        a = warp(smooth_s, step, shape, out_box[:2], org)
        b = warp(smooth_d, to_d, shape, out_box[:2], org)
        # (At least a pixel's width: an edge resampled unsmoothed is no sharper.)
        width = max(sigma * ((1 - t) * step.scale + t * to_d.scale), 1.0 / np.sqrt(2 * np.pi))
        mix = (1 - t) * a + t * b
        want = (1 - t) * area_s * step.scale**2 + t * area_d * to_d.scale**2
        faded = _sharpened(mix - _level(mix, want), width)
        differ = np.abs(a - b)
        if differ.max() < 0.5:
            out = faded
        else:
            # Distances are in each end's own pixels: scaled by its move into canvas pixels.
            da = warp(dist_s, step, shape, out_box[:2], org, cval=FAR) * step.scale
            db = warp(dist_d, to_d, shape, out_box[:2], org, cval=FAR) * to_d.scale
            blended = np.clip(0.5 - ((1 - t) * da + t * db), 0.0, 1.0)
            w = np.clip(2.0 * differ - 0.5, 0.0, 1.0)
            out = (1 - w) * faded + w * blended
        if kept is not None and _topology(out >= 0.5) != kept:
            # Two rasterings of a hairline a pixel apart, blended, can break it (a thin
            # italic's joins, a counter closed or opened for a frame): the nearer end
            # alone, moved, is the letter as it is.
            near, area = (a, area_s * step.scale**2) if t < 0.5 else (b, area_d * to_d.scale**2)
            lone = _sharpened(near - _level(near, area), width)
            if _topology(lone >= 0.5) == kept:
                out = lone
        return out, out_box[:2]

    if progress is not None:
        progress(1.0)
    centre = (np.asarray([sim.c_from]), np.asarray([sim.c_to]))
    one = Flows(centre[0], centre[1], np.ones(1), np.ones(1), np.ones((1, 1)), np.zeros((1, 1)))
    return GroupMorph(group, times, sim, frame_of=frame, blend_of=frame, flows=one)


def grown(
    group: Group,
    times: np.ndarray,
    part: np.ndarray,
    appear: bool,
    ride: Sequence[float] = (0.0, 0.0),
    bounds: tuple[int, int, int, int] | None = None,
    anchor: Sequence[float] | None = None,
) -> GroupMorph:
    """A part with no counterpart: it grows from nothing at its anchor (or shrinks away).

    Its area is linear in the group's transport value, as a morph's is: scale sqrt(t).
    ride: how far (dy, dx) its neighbour moves over the morph; the part moves with it,
    arriving at its place (or leaving from it), kept within `bounds` (y0, x0, y1, x1:
    the canvas, say) so that riding never cuts it off at the canvas's edge.
    anchor: the canvas point (y, x) it grows from (default: its centre); letters that grow
    together share one (their run's foot beside the letter they follow), so they grow as
    a word does, on their baseline and without gaps between them.
    """
    ride = np.asarray(ride, np.float64)
    margin = 2
    box = _box(part, margin)
    crop = _cut(part, box)
    org = (int(box[0]), int(box[1]))
    soft = crop.astype(np.float32)
    sigma = CARRY_SMOOTHING
    smooth = ndimage.gaussian_filter(soft, sigma)
    ys, xs = np.nonzero(crop)
    centre = (float(ys.mean()) + org[0], float(xs.mean()) + org[1])
    anchor = np.asarray(centre if anchor is None else anchor, np.float64)
    nothing = np.zeros((1, 1), np.float32), (0, 0)

    def frame(i: int) -> tuple[np.ndarray, tuple[int, int]]:
        share = float(times[i]) if appear else 1.0 - float(times[i])
        if share >= 1.0:
            return soft, org
        if share <= 0.0:
            return nothing
        t = float(times[i])
        k = float(np.sqrt(share))
        to = anchor + k * (np.asarray(centre) - anchor) + (t - 1.0 if appear else t) * ride
        if bounds is not None:
            # The part's extent about its centre, scaled, must lie on the canvas.
            lo = np.array(centre) - (np.array([ys.min(), xs.min()]) + org)
            hi = (np.array([ys.max(), xs.max()]) + 1 + org) - np.array(centre)
            least = np.asarray(bounds[:2], np.float64) + k * lo
            most = np.asarray(bounds[2:], np.float64) - k * hi
            to = np.where(least <= most, np.clip(to, least, most), to)
        step = Similarity(centre, tuple(to), k)
        out_box = _moved_box(crop, step, margin, org)
        shape = (out_box[2] - out_box[0], out_box[3] - out_box[1])
        level = warp(smooth, step, shape, out_box[:2], org) - 0.5
        # Never softened: a tiny letter's edge is already under a pixel wide.
        width = max(sigma * step.scale, 1.0 / np.sqrt(2 * np.pi))
        return _sharpened(level, width), out_box[:2]

    return GroupMorph(group, times, Similarity(centre, centre), frame_of=frame, blend_of=frame)


def joint_move(body: GroupMorph | None, joint: np.ndarray, at_target: bool) -> np.ndarray:
    """How far (dy, dx) the body moves its point `joint` (a source point, or a target
    point if at_target) over the whole morph: the mean move of the flows that leave from
    (or arrive at) the clusters nearest it, else the body's similarity."""
    if body is None:
        return np.zeros(2)
    flows = body.flows
    if flows is None or not flows.matrix.any():
        return (
            (body.sim.apply(joint[None])[0] - joint)
            if not at_target
            else (joint - body.sim.inverse().apply(joint[None])[0])
        )
    means = flows.target_means if at_target else flows.source_means
    near = np.argsort(np.hypot(*(means - joint).T))[:JOINT_CLUSTERS]
    f = flows.matrix[:, near] if at_target else flows.matrix[near]
    moves = flows.target_means[None] - flows.source_means[:, None]  # (Ns, Nt, 2)
    moves = moves[:, near] if at_target else moves[near]
    total = float(f.sum())
    return (moves * f[..., None]).sum(axis=(0, 1)) / total if total > 0 else np.zeros(2)


def slid(group: Group, times: np.ndarray, lone, body: GroupMorph | None = None) -> GroupMorph:
    """A limb with no counterpart (`core.limbs.Lone`): it slides into its joint as into a
    sleeve, its tip last (or out of it), at its own width.

    Shrunk or blended away, a thin limb thins to a thread mid-way and is gone long before
    the end (a bird's legs, a tree's twigs); slid, it keeps its width and its tip, and its
    area is about linear in the group's transport value.
    """
    limb = lone.limb
    margin = 2
    box = _box(limb.own, margin)
    crop = _cut(limb.own, box)
    org = (int(box[0]), int(box[1]))
    smooth = ndimage.gaussian_filter(crop.astype(np.float32), CARRY_SMOOTHING)
    joint = np.asarray(limb.joint, np.float64)
    axis = limb.axis
    ys, xs = np.nonzero(crop)
    at_px = np.c_[ys + org[0], xs + org[1]]
    proj = (at_px - joint) @ axis
    # A pixel into the body beyond the limb's base, so that no seam opens between them.
    low = float(proj.min()) - 1.0
    ride = joint_move(body, joint, lone.appear)
    nothing = np.zeros((1, 1), np.float32), (0, 0)

    def showing(slide: float) -> int:
        """The limb's pixels out of the body when slid in by `slide`."""
        out = proj - slide >= low
        if lone.body is not None:
            q = np.rint(at_px - slide * axis).astype(np.int64)
            h, w = lone.body.shape
            on = (q[:, 0] >= 0) & (q[:, 0] < h) & (q[:, 1] >= 0) & (q[:, 1] < w)
            out[on] &= ~lone.body[q[on, 0], q[on, 1]]
        return int(np.count_nonzero(out))

    def depth(share: float) -> float:
        """How far in the limb is slid for `share` of its pixels to show (its area linear
        in t, even where its tip is the thicker end or it slides in at a slant)."""
        lo, hi = 0.0, float(proj.max()) - low
        for _ in range(SLIDE_STEPS):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if showing(mid) > share * len(proj) else (lo, mid)
        return 0.5 * (lo + hi)

    def frame(i: int) -> tuple[np.ndarray, tuple[int, int]]:
        share = float(times[i]) if lone.appear else 1.0 - float(times[i])
        if share >= 1.0:
            return crop.astype(np.float32), org
        if share <= 0.0:
            return nothing
        # Where the body has taken the joint by now.
        at = joint + (float(times[i]) - (1.0 if lone.appear else 0.0)) * ride
        move = at - joint - depth(share) * axis
        step = Similarity(tuple(joint), tuple(joint + move), 1.0)
        out_box = _moved_box(crop, step, margin, org)
        shape = (out_box[2] - out_box[0], out_box[3] - out_box[1])
        level = warp(smooth, step, shape, out_box[:2], org) - 0.5
        yy, xx = np.mgrid[out_box[0] : out_box[2], out_box[1] : out_box[3]]
        past = (yy - at[0]) * axis[0] + (xx - at[1]) * axis[1] - low
        level = np.minimum(level, 0.5 * np.clip(past, -1.0, 1.0))
        return _sharpened(level, max(CARRY_SMOOTHING, 1.0 / np.sqrt(2 * np.pi))), out_box[:2]

    return GroupMorph(
        group, times, Similarity(tuple(joint), tuple(joint)), frame_of=frame, blend_of=frame
    )


# The body's clusters nearest a lone limb's joint whose flows say where the joint goes.
JOINT_CLUSTERS = 4
# Bisection steps that find how far a lone limb is slid in (to 2^-12 of its length).
SLIDE_STEPS = 12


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


def joined_flows(morphs: list[GroupMorph], weights: list[float]) -> Flows:
    """Every group's flows as one block-diagonal transport: mass never crosses groups."""
    # Parts that grow from nothing or shrink away move no mass.
    kept = [(gm.flows, w) for gm, w in zip(morphs, weights, strict=True) if gm.flows is not None]
    total = sum(w for _, w in kept)
    parts = [(f, w / total) for f, w in kept]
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
