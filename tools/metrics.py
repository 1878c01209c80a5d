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
) -> dict:
    """Every metric of one morph result (frames sorted by alpha) as a dict.

    stage: "frames" judges the final frames (> 0.5), "binary" the graph-cut labels.
    ideal: alpha -> the ideally moved mask, for the rigid-motion IoU (None: not rigid).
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
        "rigid_iou": None if ideal is None else rigid_iou(full, alphas, ideal),
        "stability": stability(frames),
        "stability_floor": stability_floor(s, d, len(frames) - 1),
        "pieces": pieces.tolist(),
        "holes": holes.tolist(),
    }


def failures(metrics: dict, baseline: dict | None = None) -> dict[str, str]:
    """The bounds of the title-grade issue that `metrics` breaks: metric key -> message.

    baseline: sdf_morph's metrics on the same pair, for the temporal-stability bound. Where
    sdf_morph is degenerate (empty frames or pop-ups) its stability is no reference and
    the bound is not checked; compare with `stability_floor` by eye.
    """
    out = {}
    for key in ("area_error", "empty_frames", "popups", "specks", "pinholes", "perimeter_ratio"):
        if metrics[key] > BOUNDS[key]:
            out[key] = f"{key} {metrics[key]:.3g} > {BOUNDS[key]:g}"
    if not metrics["ends_exact"]:
        out["ends_exact"] = "end frames differ from the inputs"
    if metrics["hole_changes"] > metrics["hole_change_bound"]:
        out["hole_changes"] = (
            f"hole_changes {metrics['hole_changes']} > {metrics['hole_change_bound']}"
        )
    if metrics["rigid_iou"] is not None and metrics["rigid_iou"] < BOUNDS["rigid_iou"]:
        out["rigid_iou"] = f"rigid_iou {metrics['rigid_iou']:.3f} < {BOUNDS['rigid_iou']:g}"
    if baseline is not None and not (baseline["empty_frames"] or baseline["popups"]):
        limit = BOUNDS["stability_vs_sdf"] * baseline["stability"]
        if metrics["stability"] > limit:
            out["stability"] = f"stability {metrics['stability']:.3f} > {limit:.3f} (1.2 x sdf)"
    return out
