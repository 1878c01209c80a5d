"""Quality metrics of a morph sequence (the title-grade issue), and its bounds.

Every metric takes the frames as a (T, H, W) stack in temporal (alpha) order: bool, or
float in [0, 1] read as inside where > 0.5 (as core reads 0..1 inputs; what a viewer sees).
Pieces, holes, the pop-up reach and the speck size are `core.topology`'s, the very ones
the pipeline removes specks and pop-ups by. Lengths that must mean the same at every
resolution are fractions of the canvas's long side L; sizes that must mean the same for
every shape are fractions of its mean area.

`python -m tools.quality` (see tools.quality) runs them on the test set of
`tools.samples.pairs()`, EMM next to `sdf_morph`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import ndimage

from core import topology
from core.topology import EIGHT, FOUR, hole_sizes, holes, piece_sizes, speck_size

__all__ = ["hole_sizes", "piece_sizes", "speck_size"]  # re-exported: one definition

# Gaussian pre-smoothing (pixels) of the perimeter estimate; see `perimeter`.
PERIMETER_SIGMA = 0.7

# The bounds of the title-grade issue; `failures` checks a metrics dict against them.
BOUNDS = {
    "area_error": 0.05,
    "empty_frames": 0,
    "popups": 0,
    "specks": 0,
    "pinholes": 0,
    "perimeter_ratio": 1.15,
    "rigid_iou": 0.95,  # a lower bound
    "stability_vs_sdf": 1.2,  # a bound on the ratio to sdf_morph's stability
}


def as_masks(frames: np.ndarray) -> np.ndarray:
    """Frames as a bool (T, H, W) stack: bool kept, numbers inside where > 0.5."""
    f = np.asarray(frames)
    if f.ndim == 2:
        f = f[None]
    if f.ndim != 3:
        raise ValueError(f"frames must be a (T, H, W) stack, got shape {f.shape}")
    return f if f.dtype == bool else f > 0.5


def popup_radius(shape: tuple[int, ...]) -> int:
    """The pop-up reach (pixels) of a canvas of this (.., H, W) shape: ~L/128."""
    return topology.popup_radius(max(shape[-2:]))


def areas(frames: np.ndarray) -> np.ndarray:
    """Pixel count of every frame."""
    return as_masks(frames).sum(axis=(1, 2)).astype(np.float64)


def linear_areas(source: np.ndarray, target: np.ndarray, alphas: np.ndarray) -> np.ndarray:
    """(1 - alpha) |S| + alpha |D| for every alpha: the area a morph should have."""
    a = np.asarray(alphas, np.float64)
    return (1 - a) * np.count_nonzero(source) + a * np.count_nonzero(target)


def area_error(
    frames: np.ndarray, alphas: np.ndarray, source: np.ndarray, target: np.ndarray
) -> float:
    """Largest relative deviation of a frame's area from the linear interpolation."""
    lin = linear_areas(source, target, alphas)
    return float(np.max(np.abs(areas(frames) - lin) / lin))


def empty_frames(frames: np.ndarray) -> int:
    """Number of frames with no pixel inside."""
    return int(np.count_nonzero(areas(frames) == 0))


def piece_counts(frames: np.ndarray, min_size: float = 0) -> np.ndarray:
    """Number of pieces of at least `min_size` pixels in every frame."""
    return np.array([np.count_nonzero(piece_sizes(m) >= min_size) for m in as_masks(frames)])


def hole_counts(frames: np.ndarray, min_size: float = 0) -> np.ndarray:
    """Number of enclosed holes of at least `min_size` pixels in every frame."""
    return np.array([np.count_nonzero(hole_sizes(m) >= min_size) for m in as_masks(frames)])


def popup_events(frames: np.ndarray, radius: int | None = None) -> list[tuple[int, int]]:
    """(frame index, size) of every piece that does not touch the dilated previous frame."""
    masks = as_masks(frames)
    radius = popup_radius(masks.shape) if radius is None else radius
    events = []
    for t in range(1, len(masks)):
        labels, n = topology.pieces(masks[t])
        if n == 0:
            continue
        touching = np.unique(labels[topology.near(masks[t - 1], radius) & masks[t]])
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        events += [(t, int(sizes[k])) for k in np.setdiff1d(np.arange(1, n + 1), touching)]
    return events


def popups(frames: np.ndarray, radius: int | None = None) -> int:
    """Number of pieces, of any size, born away from the previous frame (dilated ~L/128)."""
    return len(popup_events(frames, radius))


def _inner(frames: np.ndarray, alphas: np.ndarray | None) -> np.ndarray:
    """Which frames lie strictly between the ends (the inputs themselves are not judged)."""
    n = len(frames)
    if alphas is None:
        return (np.arange(n) > 0) & (np.arange(n) < n - 1)
    a = np.asarray(alphas)
    return (a > 0) & (a < 1)


def small_pieces(frames: np.ndarray, min_size: float, alphas: np.ndarray | None = None) -> int:
    """Pieces smaller than `min_size`, summed over the intermediate frames (per frame)."""
    masks = as_masks(frames)[_inner(frames, alphas)]
    return sum(int(np.count_nonzero(piece_sizes(m) < min_size)) for m in masks)


def small_holes(frames: np.ndarray, min_size: float, alphas: np.ndarray | None = None) -> int:
    """Enclosed holes smaller than `min_size`, summed over the intermediate frames (per frame)."""
    masks = as_masks(frames)[_inner(frames, alphas)]
    return sum(int(np.count_nonzero(hole_sizes(m) < min_size)) for m in masks)


# (t, y, x) structures: 8- or 4-connected within a frame, the same pixel across frames.
_TUBE_8 = topology.tube(EIGHT)
_TUBE_4 = topology.tube(FOUR)


def _small_tubes(
    volume: np.ndarray, structure: np.ndarray, min_size: float, inner: np.ndarray
) -> int:
    """Space-time components that are below min_size in every frame and never reach an end."""
    labels, n = ndimage.label(volume, structure)
    if n == 0:
        return 0
    t = np.broadcast_to(np.arange(len(volume))[:, None, None], volume.shape)
    on = labels > 0
    lab, frame = labels[on], t[on]
    # Largest cross-section of each component, and whether it lives in an end frame.
    per_frame = np.zeros((n + 1, len(volume)), np.int64)
    np.add.at(per_frame, (lab, frame), 1)
    biggest = per_frame.max(axis=1)[1:]
    at_end = (per_frame[:, ~inner] > 0).any(axis=1)[1:]
    return int(np.count_nonzero((biggest < min_size) & ~at_end))


def specks(frames: np.ndarray, min_size: float, alphas: np.ndarray | None = None) -> int:
    """Specks: pieces that stay below `min_size` for their whole life (tracked over frames).

    A piece is followed through the frames by pixel overlap, so a feature that grows from
    a point or shrinks to nothing (a dot that vanishes) is not a speck, but a blob that
    flickers into a few frames is. A fragment torn off a larger piece shows in the piece
    counts instead (it is connected to its parent in the frame before).
    """
    return _small_tubes(as_masks(frames), _TUBE_8, min_size, _inner(frames, alphas))


def pinholes(frames: np.ndarray, min_size: float, alphas: np.ndarray | None = None) -> int:
    """Pinholes: enclosed holes that stay below `min_size` for their whole life (tracked).

    A hole that opens from a point and grows, or closes by shrinking, is not a pinhole.
    """
    enclosed = np.stack([holes(m) for m in as_masks(frames)])
    return _small_tubes(enclosed, _TUBE_4, min_size, _inner(frames, alphas))


def hole_changes(frames: np.ndarray, min_size: float) -> int:
    """Total variation of the count of holes >= min_size: sum over steps of |change|."""
    return int(np.abs(np.diff(hole_counts(frames, min_size))).sum())


def hole_change_bound(source: np.ndarray, target: np.ndarray, min_size: float) -> int:
    """The most hole changes allowed: |holes(S) - holes(D)| + 2 (one spurious open/close)."""
    h = hole_counts(np.stack([source, target]).astype(bool), min_size)
    return int(abs(h[0] - h[1]) + 2)


def _crossings(f: np.ndarray, level: float):
    """Crossing points (y, x) on the 4 edges of every cell, NaN where an edge is not crossed."""
    a, b, c, d = f[:-1, :-1], f[:-1, 1:], f[1:, 1:], f[1:, :-1]  # tl, tr, br, bl

    def at(p, q):
        crossed = (p >= level) != (q >= level)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(crossed, (level - p) / (q - p), np.nan)

    top, right, bottom, left = at(a, b), at(b, c), at(d, c), at(a, d)
    # Adding 0 * t keeps the NaN of an uncrossed edge in the fixed coordinate too.
    ys = np.stack([0 * top, right, 1 + 0 * bottom, left])
    xs = np.stack([top, 1 + 0 * right, bottom, 0 * left])
    return ys, xs


def perimeter(mask: np.ndarray) -> float:
    """Boundary length in pixels: marching squares at 0.5 on the mask blurred by sigma 0.7 px.

    The blur removes the staircase bias of digital shapes: the estimate is within ~1.5 %
    of the true length for disks of any radius and edges at any angle (the raw staircase
    over-counts by up to 8 % at 22.5 degrees), while features of 2 px and more still count.
    """
    m = np.asarray(mask, bool)
    if not m.any():
        return 0.0
    pad = 4  # the blurred contour stays within ~2 sigma of the shape
    rows, cols = np.flatnonzero(m.any(axis=1)), np.flatnonzero(m.any(axis=0))
    crop = m[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1]
    f = np.pad(crop.astype(np.float64), pad)
    f = ndimage.gaussian_filter(f, PERIMETER_SIGMA, mode="constant")
    ys, xs = _crossings(f, 0.5)
    valid = ~np.isnan(ys)
    n = valid.sum(axis=0)
    total = 0.0
    two = n == 2
    if two.any():
        # The two crossed edges of an ordinary cell, first and second in edge order.
        order = np.argsort(~valid[:, two], axis=0, kind="stable")[:2]
        y2 = np.take_along_axis(ys[:, two], order, 0)
        x2 = np.take_along_axis(xs[:, two], order, 0)
        total += float(np.hypot(y2[0] - y2[1], x2[0] - x2[1]).sum())
    four = n == 4
    if four.any():
        # A saddle has two segments; either pairing is a valid contour, take the shorter.
        y4, x4 = ys[:, four], xs[:, four]

        def seg(i, j):
            return np.hypot(y4[i] - y4[j], x4[i] - x4[j])

        total += float(np.minimum(seg(0, 3) + seg(1, 2), seg(0, 1) + seg(2, 3)).sum())
    return total


def perimeter_ratio(
    frames: np.ndarray, alphas: np.ndarray, source: np.ndarray, target: np.ndarray
) -> float:
    """Largest frame perimeter over the linear interpolation of the two end perimeters."""
    a = np.asarray(alphas, np.float64)
    lin = (1 - a) * perimeter(source) + a * perimeter(target)
    per = np.array([perimeter(m) for m in as_masks(frames)])
    return float(np.max(per / lin))


def isoperimetric_floor(mask: np.ndarray) -> float:
    """The least perimeter any shape with this mask's piece areas can have: sum 2 sqrt(pi a)."""
    return float(2.0 * np.sqrt(np.pi * piece_sizes(mask)).sum())


def iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two masks (1 for two empty masks)."""
    union = np.count_nonzero(a | b)
    return 1.0 if union == 0 else np.count_nonzero(a & b) / union


def rigid_iou(
    frames: np.ndarray, alphas: np.ndarray, ideal: Callable[[float], np.ndarray]
) -> float:
    """Smallest IoU of a frame with the ideally moved shape `ideal(alpha)`."""
    return float(
        min(
            iou(m, np.asarray(ideal(float(a)), bool))
            for m, a in zip(as_masks(frames), alphas, strict=True)
        )
    )


def step_changes(frames: np.ndarray) -> np.ndarray:
    """XOR area / max area of every pair of consecutive frames."""
    m = as_masks(frames)
    xor = (m[1:] ^ m[:-1]).sum(axis=(1, 2))
    big = np.maximum(m[1:].sum(axis=(1, 2)), m[:-1].sum(axis=(1, 2)))
    return xor / np.maximum(big, 1)


def stability(frames: np.ndarray) -> float:
    """Largest frame-to-frame change: max over steps of XOR area / max area."""
    return float(step_changes(frames).max()) if len(frames) > 1 else 0.0


def stability_floor(source: np.ndarray, target: np.ndarray, steps: int) -> float:
    """The least largest step any morph with linear area can have: |S xor D| / steps / max area.

    By the triangle inequality the steps' XOR areas add up to at least |S xor D|; the
    floor spreads that evenly over `steps` evenly spaced steps.
    """
    s, d = np.asarray(source, bool), np.asarray(target, bool)
    big = max(np.count_nonzero(s), np.count_nonzero(d), 1)
    return float(np.count_nonzero(s ^ d)) / max(steps, 1) / big


def ends_exact(
    frames: np.ndarray, alphas: np.ndarray, source: np.ndarray, target: np.ndarray
) -> bool:
    """Whether every frame at alpha 0 equals the source and every one at 1 the target."""
    m, a = as_masks(frames), np.asarray(alphas)
    return bool(
        all(np.array_equal(m[i], source) for i in np.flatnonzero(a == 0))
        and all(np.array_equal(m[i], target) for i in np.flatnonzero(a == 1))
    )


def _crop(stacks: list[np.ndarray], margin: int) -> list[np.ndarray]:
    """The (T, H, W) stacks cut to the rows and columns any of them covers, plus a margin."""
    rows = np.logical_or.reduce([m.any(axis=(0, 2)) for m in stacks])
    cols = np.logical_or.reduce([m.any(axis=(0, 1)) for m in stacks])
    if not rows.any():
        return stacks
    r, c = np.flatnonzero(rows), np.flatnonzero(cols)
    y0, y1 = max(r[0] - margin, 0), r[-1] + margin + 1
    x0, x1 = max(c[0] - margin, 0), c[-1] + margin + 1
    return [m[:, y0:y1, x0:x1] for m in stacks]


def evaluate(
    result,
    source: np.ndarray,
    target: np.ndarray,
    ideal: Callable[[float], np.ndarray] | None = None,
    *,
    stage: str = "frames",
    partial: bool = False,
) -> dict:
    """Every metric of one morph result (frames sorted by alpha) as a dict.

    stage: "frames" judges the final frames (> 0.5), "binary" the graph-cut labels.
    ideal: alpha -> the ideally moved mask, for the rigid-motion IoU (None: not rigid).
    partial: the ideal holds only some letters (kept ones); judge the IoU near them.
    """
    if stage not in ("frames", "binary"):
        raise ValueError(f"stage must be 'frames' or 'binary', got {stage!r}")
    order = np.argsort(np.asarray(result.alphas), kind="stable")
    alphas = np.asarray(result.alphas, np.float64)[order]
    full = as_masks(getattr(result, stage))[order]
    radius = popup_radius(full.shape)
    s, d = np.asarray(source, bool), np.asarray(target, bool)
    small = speck_size(s, d)
    # Every metric but the IoU is unchanged by cropping to the shapes' extent plus a margin
    # wider than the pop-up radius (what lies outside is background joined to the border),
    # and a 1024-px canvas is mostly empty.
    frames, s, d = _crop([full, s[None], d[None]], radius + 2)
    s, d = s[0], d[0]
    holes = hole_counts(frames, small)
    pieces = piece_counts(frames)
    return {
        "area_error": area_error(frames, alphas, s, d),
        "empty_frames": empty_frames(frames),
        "ends_exact": ends_exact(frames, alphas, s, d),
        "popups": popups(frames, radius),
        "specks": specks(frames, small, alphas),
        "pinholes": pinholes(frames, small, alphas),
        "small_pieces": small_pieces(frames, small, alphas),
        "small_holes": small_holes(frames, small, alphas),
        "hole_changes": int(np.abs(np.diff(holes)).sum()),
        "hole_change_bound": hole_change_bound(s, d, small),
        "perimeter_ratio": perimeter_ratio(frames, alphas, s, d),
        "rigid_iou": None
        if ideal is None
        else rigid_iou_near(full, alphas, ideal, radius)
        if partial
        else rigid_iou(full, alphas, ideal),
        "stability": stability(frames),
        "stability_floor": stability_floor(s, d, len(frames) - 1),
        "pieces": pieces.tolist(),
        "holes": holes.tolist(),
        "swelling": swelling(frames, s, d),
        **letter_metrics(frames, alphas, s, d, max(full.shape[-2:])),
        **_ideal_figures(ideal, alphas, small, full.shape, partial),
    }


def _ideal_figures(ideal, alphas, small, shape, partial) -> dict:
    """The ideal motion's own area error, hole changes and wobble: letters carried on
    straight lines cross and overlap, a turned letter's pixel staircase turns, and no
    morph that follows the ideal can do better."""
    if ideal is None or partial:
        return {}
    stack = np.array([np.asarray(ideal(float(a)), bool) for a in alphas])
    return {
        "ideal_wobble": wobble(stack, alphas, stack[0], stack[-1], max(shape[-2:])),
        "ideal_area_error": area_error(stack, alphas, stack[0], stack[-1]),
        "ideal_hole_changes": int(np.abs(np.diff(hole_counts(stack, small))).sum()),
    }


def failures(metrics: dict, baseline: dict | None = None) -> dict[str, str]:
    """The bounds of the title-grade issue that `metrics` breaks: metric key -> message.

    baseline: sdf_morph's metrics on the same pair, for the temporal-stability bound. Where
    sdf_morph is degenerate (empty frames or pop-ups) its stability is no reference and
    the bound is not checked; compare with `stability_floor` by eye.
    """
    out = {}
    for key in ("area_error", "empty_frames", "popups", "specks", "pinholes", "perimeter_ratio"):
        bound = BOUNDS[key]
        if key == "area_error" and "ideal_area_error" in metrics:
            bound = max(bound, metrics["ideal_area_error"] + 0.01)
        if metrics[key] > bound:
            out[key] = f"{key} {metrics[key]:.3g} > {bound:.3g}"
    if not metrics["ends_exact"]:
        out["ends_exact"] = "end frames differ from the inputs"
    holes_bound = max(metrics["hole_change_bound"], metrics.get("ideal_hole_changes", 0))
    if metrics["hole_changes"] > holes_bound:
        out["hole_changes"] = f"hole_changes {metrics['hole_changes']} > {holes_bound}"
    bound = metrics.get("rigid_bound", BOUNDS["rigid_iou"])
    if metrics["rigid_iou"] is not None and metrics["rigid_iou"] < bound:
        out["rigid_iou"] = f"rigid_iou {metrics['rigid_iou']:.3f} < {bound:g}"
    if baseline is not None and not (baseline["empty_frames"] or baseline["popups"]):
        limit = BOUNDS["stability_vs_sdf"] * baseline["stability"]
        if metrics["stability"] > limit:
            out["stability"] = f"stability {metrics['stability']:.3f} > {limit:.3f} (1.2 x sdf)"
    return out


# ------------------------------------------------------------- per-letter metrics (issue 11)

# Outlines for the turning are taken from the mask blurred by this (px), resampled every
# WOBBLE_STEP of the canvas's long side, so pixel staircases do not count as turning.
WOBBLE_SIGMA = 1.0
WOBBLE_STEP = 0.004
# Pieces of at least this fraction of the mean end area count for shattering.
SHATTER_FRACTION = 0.002
# Thin parts: what an opening by a disk of this radius (fraction of L) removes.
THIN_RADIUS = 0.02
# Thin parts are judged where the ends have at least this fraction of the larger area.
THIN_FLOOR = 0.02
LETTER_BOUNDS = {"wobble": 1.3, "wobble_vs_sdf": 1.05, "shatter": 1, "thin": 0.5}
# Rigid bounds: a letter moved, grown and turned; letters carried or kept.
RIGID_BOUNDS = {"turn": 0.97, "moved": 0.95, "same": 0.97}


def turning(mask: np.ndarray, length: float | None = None) -> float:
    """Total absolute turning (radians) of a mask's outlines: 2 pi per clean convex ring.

    length: the canvas's long side (default: the mask's), which sets the resampling step.
    """
    import contourpy  # dev-only, comes with matplotlib

    m = np.asarray(mask, bool)
    if not m.any():
        return 0.0
    step = WOBBLE_STEP * (length or max(m.shape))
    rows, cols = np.flatnonzero(m.any(axis=1)), np.flatnonzero(m.any(axis=0))
    f = np.pad(m[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1].astype(np.float64), 4)
    f = ndimage.gaussian_filter(f, WOBBLE_SIGMA, mode="constant")
    total = 0.0
    for line in contourpy.contour_generator(z=f).lines(0.5):
        p = np.asarray(line, np.float64)
        if len(p) < 4:
            continue
        seg = np.hypot(*np.diff(p, axis=0).T)
        s = np.r_[0.0, np.cumsum(seg)]
        if s[-1] < 3 * step:
            continue
        t = np.arange(0.0, s[-1], s[-1] / max(3, round(s[-1] / step)))
        q = np.stack([np.interp(t, s, p[:, 0]), np.interp(t, s, p[:, 1])], axis=1)
        d = np.diff(np.vstack([q, q[:1]]), axis=0)
        heading = np.arctan2(d[:, 1], d[:, 0])
        turn = np.diff(np.r_[heading, heading[:1]])
        total += float(np.abs((turn + np.pi) % (2 * np.pi) - np.pi).sum())
    return total


def wobble(frames: np.ndarray, alphas: np.ndarray, source, target, length=None) -> float:
    """Largest frame turning over the linear interpolation of the ends' turning."""
    a = np.asarray(alphas, np.float64)
    lin = (1 - a) * turning(source, length) + a * turning(target, length)
    per = np.array([turning(m, length) for m in as_masks(frames)])
    return float(np.max(per / np.maximum(lin, 1e-9)))


def shatter(frames: np.ndarray, source, target) -> int:
    """Most pieces (of at least SHATTER_FRACTION of the mean end area) beyond the larger end's."""
    least = SHATTER_FRACTION * 0.5 * (np.count_nonzero(source) + np.count_nonzero(target))
    ends = max(int((piece_sizes(m) >= least).sum()) for m in (source, target))
    return int(max((piece_sizes(m) >= least).sum() for m in as_masks(frames)) - ends)


def thin_area(mask: np.ndarray, radius: float) -> int:
    """Pixels a morphological opening by a disk of `radius` px removes: the thin parts."""
    m = np.asarray(mask, bool)
    if not m.any():
        return 0
    pad = int(np.ceil(radius)) + 2
    m = np.pad(m, pad)
    core = ndimage.distance_transform_edt(m) > radius
    opened = ndimage.distance_transform_edt(~core) <= radius if core.any() else core
    return int(np.count_nonzero(m & ~opened))


def swelling(frames: np.ndarray, source: np.ndarray, target: np.ndarray) -> float:
    """The thickest stroke of any frame over the thicker end's (largest inscribed radii).

    A figure of melting, which no bound holds: unrelated letters morphed into each other
    swell into lumps mid-way (1.4-1.9 on words outside the test set, where the pairs that
    read well score 1.0-1.1), and the area, wobble and thin bounds barely see it.
    """

    def radius(mask: np.ndarray) -> float:
        m = np.asarray(mask, bool)
        return float(ndimage.distance_transform_edt(np.pad(m, 1)).max()) if m.any() else 0.0

    ends = max(radius(source), radius(target))
    return max(radius(m) for m in as_masks(frames)) / ends if ends else 1.0


def thin_kept(frames, alphas, source, target, length=None) -> float | None:
    """Least share of the linearly interpolated thin area a frame keeps (None: no thin parts)."""
    r = THIN_RADIUS * (length or max(np.shape(source)))
    a = np.asarray(alphas, np.float64)
    lin = (1 - a) * thin_area(source, r) + a * thin_area(target, r)
    big = max(np.count_nonzero(source), np.count_nonzero(target))
    judged = lin >= THIN_FLOOR * big
    if not judged.any():
        return None
    masks = as_masks(frames)
    return float(min(thin_area(masks[i], r) / lin[i] for i in np.flatnonzero(judged)))


def rigid_iou_near(
    frames: np.ndarray, alphas: np.ndarray, ideal: Callable[[float], np.ndarray], reach: int
) -> float:
    """Smallest IoU with `ideal(alpha)`, both cut to within `reach` px of the ideal."""
    worst = 1.0
    for m, a in zip(as_masks(frames), alphas, strict=True):
        want = np.asarray(ideal(float(a)), bool)
        near = ndimage.binary_dilation(want, iterations=reach)
        worst = min(worst, iou(m & near, want))
    return float(worst)


def letter_metrics(frames, alphas, source, target, length: float | None = None) -> dict:
    """The per-letter metrics of one morph (frames in alpha order; length: canvas long side)."""
    return {
        "wobble": wobble(frames, alphas, source, target, length),
        "shatter": shatter(frames, source, target),
        "thin": thin_kept(frames, alphas, source, target, length),
    }


def letter_failures(metrics: dict, baseline: dict | None = None) -> dict[str, str]:
    """The per-letter bounds (issue 11) that `metrics` breaks: key -> message."""
    out = {}
    limit = LETTER_BOUNDS["wobble"]
    for ref in (baseline or {}).get("wobble"), metrics.get("ideal_wobble"):
        if ref is not None:
            limit = max(limit, LETTER_BOUNDS["wobble_vs_sdf"] * ref)
    if metrics["wobble"] > limit:
        out["wobble"] = f"wobble {metrics['wobble']:.2f} > {limit:.2f}"
    if metrics["shatter"] > LETTER_BOUNDS["shatter"]:
        out["shatter"] = f"shatter {metrics['shatter']} > {LETTER_BOUNDS['shatter']}"
    if metrics["thin"] is not None and metrics["thin"] < LETTER_BOUNDS["thin"]:
        out["thin"] = f"thin {metrics['thin']:.2f} < {LETTER_BOUNDS['thin']}"
    return out
