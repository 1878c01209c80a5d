"""The shape blend: a mid-way frame as the mean shape of both moved halves (not in the paper).

Eq. (8) blends the forward-moved source and the backward-moved target as densities.
Where the two halves are different shapes (unrelated letters, B -> t) that is their
ghost overlay at half density: the blur turns it into a blob, and the area-keeping cut
takes the blob's area from the thin strokes, so the letter melts. Here both halves'
moves come from one entropic plan between the two shapes' pixels, so the halves nearly
agree; each half is cut to the frame's area, and the frame is the alpha-weighted mean of
their signed distances, in which a stroke keeps its width while it moves.

It applies where it helps and can work (`applies`): strokes of at least MIN_HALF_WIDTH
working pixels (a signed distance on the working grid holds them) and at most
MAX_HALF_WIDTH blur widths (the density blend keeps thicker ones). A stroke that only one
half has averages away in its middle and can break into pieces; the pipeline checks the
frames (`keeps_topology`) and falls back to the density blend where it did.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from . import monotone
from .bridges import significant
from .fcm import Histogram
from .topology import hole_sizes
from .transport import Deposits, _bilinear, _smoothed

# Strokes' median half-width, in working pixels at least and in blur widths at most,
# that both shapes need for the shape blend.
MIN_HALF_WIDTH = 2.0
MAX_HALF_WIDTH = 2.5
# The blur of the shape blend, as a fraction of the density blend's: the signed
# distances are smooth already, and a full blur would round the strokes again.
BLUR_SCALE = 0.5
# The plan's entropic width, in squared cluster spacings: sharp, so each pixel goes to
# one place and the halves agree (0.5, the monotone map's width, spreads them).
PLAN_WIDTH = 0.15
# Sinkhorn iterations of the cluster plan that starts the pixel plan, and on the pixels.
CLUSTER_ITERATIONS = 100
PIXEL_ITERATIONS = 10
# Width, in cluster spacings, over which the pixels' moves are averaged.
MOTION_SMOOTHING = 0.5
# Working pixels: the smoothing of a half before it is cut, of the mean distance, and the
# ramp of the field from 0 to 1 across the outline (what the graph cut and dither see).
HALF_SMOOTHING = 1.0
MEAN_SMOOTHING = 1.0
EDGE_WIDTH = 3.0
# Working pixels around the halves within which their distances are taken.
CROP_MARGIN = 12
# The most entries the pixel plan may have (two shapes of about 3,500 pixel blocks each);
# beyond it (many clusters on a large grid) the density blend is used.
MAX_PLAN = 12_000_000


def stroke_half_width(points: np.ndarray, coverage: np.ndarray, shape: tuple[int, int]) -> float:
    """The median half-width of a shape's strokes (distance to the outline on its ridges)."""
    mask = np.zeros(shape, bool)
    mask[points[:, 0].astype(np.intp), points[:, 1].astype(np.intp)] = coverage >= 0.5
    depth = ndimage.distance_transform_edt(mask)
    ridge = (depth > 0) & (depth >= ndimage.maximum_filter(depth, 3))
    return float(np.median(depth[ridge])) if ridge.any() else 0.0


def applies(
    source: tuple[np.ndarray, np.ndarray],
    target: tuple[np.ndarray, np.ndarray],
    sigma: float,
    shape: tuple[int, int],
) -> bool:
    """Whether both shapes' strokes are in the range the shape blend keeps better.

    source, target: (points, coverage) on the working grid; sigma: the density blend's
    blur in working pixels.
    """
    blocks = [len(np.unique(np.floor(p / monotone.BLOCK), axis=0)) for p, _ in (source, target)]
    if sigma <= 0 or blocks[0] * blocks[1] > MAX_PLAN:
        return False
    widths = [stroke_half_width(p, c, shape) for p, c in (source, target)]
    return min(widths) >= MIN_HALF_WIDTH and max(widths) <= MAX_HALF_WIDTH * sigma


def one_plan(
    source: tuple[np.ndarray, np.ndarray, Histogram],
    target: tuple[np.ndarray, np.ndarray, Histogram],
    work_spacing: float,
    shape: tuple[int, int],
) -> tuple[Deposits, Deposits]:
    """Both shapes' deposits moved by the barycentric maps of one plan between their pixels."""
    (ps, ws, hs), (pd, wd, hd) = source, target
    eps = PLAN_WIDTH * work_spacing**2
    mass_s, at_s, block_s = monotone._pooled(ps.astype(float), ws.astype(float), monotone.BLOCK)
    mass_d, at_d, block_d = monotone._pooled(pd.astype(float), wd.astype(float), monotone.BLOCK)
    # Started from the clusters' plan (fast), as the monotone map is: the pixel plan then
    # needs a few iterations only, not the epsilon scaling from the canvas scale.
    a, b = hs.weights / hs.weights.sum(), hd.weights / hd.weights.sum()
    cost = monotone._cost(hs.means, hd.means)
    scaled = CLUSTER_ITERATIONS // 3
    stages = [(e, 1) for e in np.geomspace(max(eps, cost.max() / 50.0), eps, scaled)]
    stages.append((eps, CLUSTER_ITERATIONS - scaled))
    f, _ = monotone._sinkhorn(cost, a, b, np.zeros(len(a)), np.zeros(len(b)), stages)
    a, b = mass_s / mass_s.sum(), mass_d / mass_d.sum()
    g = monotone._rows(monotone._cost(at_d, hs.means), f, b, eps)
    cost = monotone._cost(at_s, at_d)
    f = monotone._rows(cost, g, a, eps)
    f, g = monotone._sinkhorn(cost, a, b, f, g, [(eps, PIXEL_ITERATIONS)])
    plan = np.exp((f[:, None] + g[None, :] - cost) / eps)
    moves = (
        (plan @ at_d / plan.sum(1)[:, None] - at_s)[block_s],
        (plan.T @ at_s / plan.sum(0)[:, None] - at_d)[block_d],
    )
    out = []
    for pts, w, move in zip((ps, pd), (ws, wd), moves, strict=True):
        move = _smoothed(pts.astype(np.intp), move, w, MOTION_SMOOTHING * work_spacing, shape)
        move = move.astype(np.float32)
        out.append(
            Deposits(
                y=pts[:, 0].astype(np.float32),
                x=pts[:, 1].astype(np.float32),
                dy=move[:, 0],
                dx=move[:, 1],
                weight=w.astype(np.float32),
            )
        )
    return out[0], out[1]


def _inside(image: np.ndarray, area: int) -> np.ndarray:
    """A half cut to `area` pixels, after a little smoothing."""
    smooth = ndimage.gaussian_filter(image.astype(np.float32), HALF_SMOOTHING, truncate=3.0)
    level = np.partition(smooth.ravel(), smooth.size - area)[smooth.size - area]
    return smooth > max(level, 1e-3)


def _signed(inside: np.ndarray) -> np.ndarray:
    """Signed distance (negative inside) to the outline of a mask (not empty, not full)."""
    # One distance transform, to the inside pixels on the outline: exact outside (the
    # nearest inside pixel is on the outline), and inside at most 0.6 px short of the
    # exact one on a slant, which the mean's smoothing does not see; two exact
    # transforms cost a third of a letter's morph more.
    pad = np.pad(inside, 1, constant_values=True)
    core = pad[:-2, 1:-1] & pad[2:, 1:-1] & pad[1:-1, :-2] & pad[1:-1, 2:]
    near = ndimage.distance_transform_edt(~(inside & ~core)).astype(np.float32)
    return np.where(inside, -(near + 1.0), near)


def blend_frame(
    forward: Deposits, backward: Deposits, alpha: float, shape: tuple[int, int]
) -> np.ndarray:
    """The frame at alpha (0 < alpha < 1) as a 0..1 field: the halves' mean shape."""
    h, w = shape
    area = (1 - alpha) * float(forward.weight.sum()) + alpha * float(backward.weight.sum())
    n = int(round(area))
    if not 0 < n < h * w:
        raise ValueError(f"a frame's area must be inside its canvas, not {n} of {h * w} pixels")
    halves = []
    for half, t in ((forward, alpha), (backward, 1 - alpha)):
        index, share = _bilinear(half, t, 1.0, shape)
        halves.append(_inside(np.bincount(index, share, minlength=h * w).reshape(shape), n))
    # The distances are taken in the halves' box and a margin only (a third of the cost):
    # beyond it both halves are at least CROP_MARGIN away, far outside the frame.
    union = halves[0] | halves[1]
    ys, xs = np.flatnonzero(union.any(1)), np.flatnonzero(union.any(0))
    box = (
        slice(max(0, ys[0] - CROP_MARGIN), min(h, ys[-1] + 1 + CROP_MARGIN)),
        slice(max(0, xs[0] - CROP_MARGIN), min(w, xs[-1] + 1 + CROP_MARGIN)),
    )
    mean = (1 - alpha) * _signed(halves[0][box]) + alpha * _signed(halves[1][box])
    phi = np.full(shape, np.float32(CROP_MARGIN))
    phi[box] = ndimage.gaussian_filter(mean, MEAN_SMOOTHING, truncate=3.0)
    # Levelled so that the frame holds its area at 0.5, as the density blend about does.
    phi -= np.partition(phi.ravel(), n)[n]
    return np.clip(0.5 - phi / (2 * EDGE_WIDTH), 0.0, 1.0).astype(np.float32)


def _holes(mask: np.ndarray, least: float) -> int:
    return int((hole_sizes(mask) >= least).sum())


def keeps_topology(
    labels: np.ndarray, ends: tuple[np.ndarray, np.ndarray], least: float, allowed: int
) -> bool:
    """Whether no frame has more than `allowed` pieces, and holes only come or go.

    labels: (T, H, W) frames in time order (the ends need not be among them: alphas may
    be given without 0 or 1); ends: the source and target masks; least: the pixels a
    piece or a hole needs to count.
    """
    if max(significant(frame, least) for frame in labels) > allowed:
        return False
    holes = np.array([_holes(frame, least) for frame in labels])
    needed = abs(_holes(ends[0], least) - _holes(ends[1], least))
    return int(np.abs(np.diff(holes)).sum()) <= needed
