"""Similarity transforms between two shapes: fitted, interpolated, and applied to images.

A similarity maps a point p (pixel (y, x)) of the source to c_to + s R(theta) (p - c_from).
A letter that only moves, grows or turns is exactly such a map; morphing it as the map
keeps its shape, where transport alone would melt it into its new place.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from .topology import holes

# Rotations tried when fitting, in degrees either way, and the fit's working size.
MAX_TURN = 45.0
FIT_SIDE = 96
# A turn is kept only if it fits this much better than none: unrelated shapes would
# otherwise spin by whatever angle happens to overlap a little more.
TURN_GAIN = 0.05
TURN_FLOOR = 0.75
# Beyond MAX_TURN (an icon turned upside down, a mirrored arrow), when asked (a lone
# shape, not a letter of a word: a 6 would tumble through its neighbours into a 9), a
# turn is kept only where the turned source is nearly the target: then it turns into
# it, whole, where a residual morph would melt it.
WIDE_TURN_IOU = 0.9
# A symmetric shape overlaps itself at several turns (a triangle every 120 degrees):
# of the turns this close to the best overlap, the smallest is taken.
TURN_TIE = 0.01
# Past this turn, a shape whose mirror image is the target (a play sign into rewind, an
# arrow into one pointing back) is not spun: spinning, it reads as play, rewind, play.
MIRROR_TURN = 135.0


@dataclass(frozen=True)
class Similarity:
    """p -> c_to + scale * R(angle) (p - c_from), points as (y, x) pixel coordinates."""

    c_from: tuple[float, float]
    c_to: tuple[float, float]
    scale: float = 1.0
    angle: float = 0.0  # radians, counter-clockwise on screen (y down)

    def matrix(self) -> np.ndarray:
        """The linear part s R(angle) in (y, x) coordinates."""
        c, s = np.cos(self.angle), np.sin(self.angle)
        # Counter-clockwise on screen with y pointing down.
        return self.scale * np.array([[c, -s], [s, c]])

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Map (N, 2) points (y, x)."""
        p = np.asarray(points, np.float64) - np.asarray(self.c_from)
        return p @ self.matrix().T + np.asarray(self.c_to)

    def shifted(self, offset) -> Similarity:
        """The same map in coordinates whose origin lies at -offset (a crop's to the canvas's)."""
        off = np.asarray(offset, np.float64)
        return Similarity(
            tuple(np.asarray(self.c_from) + off), tuple(np.asarray(self.c_to) + off),
            self.scale, self.angle,
        )  # fmt: skip

    def inverse(self) -> Similarity:
        """The map back."""
        return Similarity(self.c_to, self.c_from, 1.0 / self.scale, -self.angle)

    def then(self, other: Similarity) -> Similarity:
        """This map followed by `other`."""
        c_to = other.apply(np.asarray([self.c_to]))[0]
        return Similarity(
            self.c_from, tuple(c_to), self.scale * other.scale, self.angle + other.angle
        )

    def at(self, t: float) -> Similarity:
        """The map a fraction t of the way: centre on a line, area and angle in proportion.

        The scale grows so that the area grows linearly, as a morph's area does.
        """
        c = (1 - t) * np.asarray(self.c_from) + t * np.asarray(self.c_to)
        scale = float(np.sqrt((1 - t) + t * self.scale**2))
        return Similarity(self.c_from, tuple(c), scale, t * self.angle)

    @property
    def is_identity(self) -> bool:
        """True when the map is the identity (to a hundredth of a pixel)."""
        shift = np.hypot(*np.subtract(self.c_to, self.c_from))
        return shift < 1e-2 and abs(self.scale - 1) < 1e-4 and abs(self.angle) < 1e-4


def filled(mask: np.ndarray) -> np.ndarray:
    """The mask with its holes filled."""
    return mask | holes(mask)


def _centre(mask: np.ndarray) -> tuple[float, float]:
    ys, xs = np.nonzero(mask)
    return float(ys.mean()), float(xs.mean())


def warp(
    image: np.ndarray,
    sim: Similarity,
    shape: tuple[int, int],
    origin: tuple[int, int] = (0, 0),
    origin_in: tuple[int, int] = (0, 0),
    cval: float = 0.0,
) -> np.ndarray:
    """`image` moved by `sim`, sampled on a grid of `shape` whose pixel (0, 0) is at `origin`.

    origin_in: where `image`'s own pixel (0, 0) is. Bilinear; shrinking is pre-filtered
    so that a letter made small does not alias.
    """
    img = np.asarray(image, np.float32)
    if sim.scale < 0.7 and cval == 0.0:
        img = ndimage.gaussian_filter(img, 0.4 / sim.scale, truncate=3.0)
    back = sim.inverse()
    m = back.matrix()
    # out[o] = img[m (o + origin - c_to') + c_from' - origin_in]
    offset = (
        np.asarray(back.c_to)
        - np.asarray(origin_in)
        + m @ (np.asarray(origin, np.float64) - np.asarray(back.c_from))
    )
    return ndimage.affine_transform(
        img, m, offset=offset, output_shape=shape, order=1, mode="constant", cval=cval
    )


def _crop_pair(a: np.ndarray, b: np.ndarray) -> float:
    """A factor (<= 1) that brings both shapes' boxes within FIT_SIDE pixels."""
    side = 1
    for m in (a, b):
        ys, xs = np.nonzero(m)
        side = max(side, np.ptp(ys) + 1, np.ptp(xs) + 1)
    return min(1.0, FIT_SIDE / side)


def _iou_at(src, dst, sim, zoom) -> float:
    """IoU of `src` moved by `sim` with `dst`, on dst's box, at `zoom` of the canvas."""
    ys, xs = np.nonzero(dst)
    lo = (max(0, ys.min() - 2), max(0, xs.min() - 2))
    hi = (ys.max() + 3, xs.max() + 3)
    small = Similarity(
        tuple(zoom * np.asarray(sim.c_from)),
        tuple(zoom * np.asarray(sim.c_to)),
        sim.scale,
        sim.angle,
    )
    src_z = ndimage.zoom(src.astype(np.float32), zoom, order=1) if zoom < 1 else src
    dst_box = dst[lo[0] : hi[0], lo[1] : hi[1]].astype(np.float32)
    if zoom < 1:
        dst_box = ndimage.zoom(dst_box, zoom, order=1)
    origin = (int(round(lo[0] * zoom)), int(round(lo[1] * zoom)))
    moved = warp(src_z, small, dst_box.shape, origin) >= 0.5
    want = dst_box >= 0.5
    union = np.count_nonzero(moved | want)
    return np.count_nonzero(moved & want) / union if union else 1.0


def iou_at(source: np.ndarray, target: np.ndarray, sim: Similarity) -> float:
    """IoU of `source` moved by `sim` with `target` (masks of one canvas)."""
    return _iou_at(source, target, sim, 1.0)


def _box_guess(source: np.ndarray, target: np.ndarray) -> Similarity:
    """Box centres and the ratio of box sizes: the natural move between unrelated shapes
    (a letter's holes or an open side do not shift or shrink it)."""

    def box(m):
        ys, xs = np.nonzero(m)
        centre = ((ys.min() + ys.max()) / 2, (xs.min() + xs.max()) / 2)
        return centre, float((np.ptp(ys) + 1) * (np.ptp(xs) + 1))

    (cs, area_s), (cd, area_d) = box(source), box(target)
    return Similarity(cs, cd, float(np.sqrt(area_d / area_s)), 0.0)


def _turned(
    source: np.ndarray,
    target: np.ndarray,
    base: Similarity,
    zoom: float,
    best: Similarity,
    best_iou: float,
    passes: tuple[tuple[float, float], ...],
    limit: float,
    beyond: float = 0.0,
) -> tuple[Similarity, float]:
    """The best turn of `base` with beyond < |angle| <= limit degrees, searched in passes
    of (step, span about the best so far), and its IoU; `best`, `best_iou` if none beats."""
    for step, span in passes:
        centre = np.degrees(best.angle)
        for deg in np.arange(centre - span, centre + span + 1e-9, step):
            if not beyond < abs(deg) <= limit or deg == centre:
                continue
            cand = Similarity(base.c_from, base.c_to, base.scale, np.radians(deg))
            score = _iou_at(source, target, cand, zoom)
            if score > best_iou:
                best, best_iou = cand, score
    return best, best_iou


def _mirrored(source: np.ndarray, target: np.ndarray) -> bool:
    """Whether the target is the source mirrored left to right or top to bottom."""
    fd = filled(target)
    for flipped in (source[:, ::-1], source[::-1, :]):
        fs = filled(flipped)
        sim = Similarity(_centre(fs), _centre(fd), float(np.sqrt(fd.sum() / fs.sum())), 0.0)
        if iou_at(flipped, target, sim) >= WIDE_TURN_IOU:
            return True
    return False


def _smallest_wide_turn(
    source: np.ndarray, target: np.ndarray, base: Similarity, zoom: float
) -> tuple[Similarity, float]:
    """The smallest turn past MAX_TURN (6-degree steps) within TURN_TIE of the best overlap,
    refined about itself, and its IoU."""
    steps = [d for d in np.arange(-180.0, 180.0, 6.0) if abs(d) > MAX_TURN]
    scores = [
        _iou_at(source, target, Similarity(base.c_from, base.c_to, base.scale, np.radians(d)), zoom)
        for d in steps
    ]
    top = max(scores)
    deg = min((d for d, sc in zip(steps, scores, strict=True) if sc >= top - TURN_TIE), key=abs)
    start = Similarity(base.c_from, base.c_to, base.scale, np.radians(deg))
    return _turned(
        source, target, base, zoom, start, _iou_at(source, target, start, zoom),
        ((1.5, 6.0), (0.375, 1.5)), 180.0, MAX_TURN,
    )  # fmt: skip


def fit(source: np.ndarray, target: np.ndarray, wide: bool = False) -> tuple[Similarity, float]:
    """The similarity that best lays `source` on `target`, and the IoU it reaches.

    Two guesses are tried: centres and scale of the shapes with their holes filled (exact
    for one shape moved, grown and turned; the angle is searched within MAX_TURN and kept
    only where it clearly beats no turn, and beyond it, if `wide`, only where the turned
    source is nearly the target, WIDE_TURN_IOU), and the shapes' boxes (for unrelated
    shapes, where a hole or an open side would move the centre of mass). The better
    overlap wins.
    """
    fs, fd = filled(source), filled(target)
    scale = float(np.sqrt(fd.sum() / fs.sum()))
    base = Similarity(_centre(fs), _centre(fd), scale, 0.0)
    zoom = _crop_pair(source, target)
    best, best_iou = base, _iou_at(source, target, base, zoom)
    flat = best_iou
    best, best_iou = _turned(
        source, target, base, zoom, best, best_iou, ((3.0, MAX_TURN), (0.75, 3.0)), MAX_TURN
    )
    if best.angle != 0.0 and (best_iou < TURN_FLOOR or best_iou - flat < TURN_GAIN):
        best, best_iou = base, flat
    if wide and best_iou < WIDE_TURN_IOU:
        turned, turned_iou = _smallest_wide_turn(source, target, base, zoom)
        # Judged at full size: a thin bar's overlap is lost to the fit's working size.
        if (
            turned_iou - best_iou >= TURN_GAIN
            and iou_at(source, target, turned) >= WIDE_TURN_IOU
            and not (abs(np.degrees(turned.angle)) > MIRROR_TURN and _mirrored(source, target))
        ):
            best, best_iou = turned, turned_iou
    boxed = _box_guess(source, target)
    if _iou_at(source, target, boxed, zoom) > best_iou:
        best = boxed
    return best, _iou_at(source, target, best, 1.0)
