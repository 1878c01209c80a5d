"""Cluster transport along the EMD flows and the forward/backward blend (section 3.3)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from . import monotone
from .fcm import Histogram
from .result import Flows

# How each shape's pixels move: "flows" with their clusters along the EMD flows, as the
# paper does; "monotone" along a map that never folds them (core.monotone); "auto" the
# flows unless they fold a shape, then the map.
TRANSPORTS = ("auto", "flows", "monotone")
# The flows fold a shape when, moved half-way, it piles more than this many times the
# coverage on one pixel than the monotone map does. Where the flows keep a shape whole
# (disks opening holes or splitting, a figure stepping, most pairs of letters) the two
# peaks are within 1.7 x of each other; where they fold it (8 -> i, % -> &, A -> B, a
# symbol into an unrelated one) the flows pile 3.4-10 x more, and their ridges show as
# lumps and ragged outlines.
FOLD_RATIO = 3.0

# Flows of one cluster whose displacements differ by less than this many cluster
# spacings move together (one branch); beyond it the cluster splits.
BRANCH_RADIUS = 2.0
# Width, in cluster spacings, over which the coherent displacement field is averaged.
MOTION_SMOOTHING = 1.0
# Thin parts kept through the blur: the blend is also smoothed this much narrower (a
# fraction of the blur), and wherever that, times THIN_GAIN, is higher it is kept. The
# full blur lowers a stroke thinner than itself (a leg, a serif) below the frame's
# threshold, and the cut drops it; the narrow blur keeps it. A bulk edge is still set by
# the full blur: the narrow one, scaled by THIN_GAIN < 1, falls below it outside the edge,
# so outlines stay as smooth as before.
THIN_SIGMA = 0.5
THIN_GAIN = 0.9


@dataclass(frozen=True)
class Deposits:
    """Every moving share of one shape: where it starts, how far it moves, what it weighs."""

    y: np.ndarray  # float32 (E,) start row
    x: np.ndarray  # float32 (E,) start column
    dy: np.ndarray  # float32 (E,) full displacement (alpha = 1)
    dx: np.ndarray
    weight: np.ndarray  # float32 (E,) coverage * membership * share of the flow


@dataclass(frozen=True)
class Branches:
    """The flows of each cluster, grouped into branches that move the same way."""

    cluster: np.ndarray  # (B,) source cluster of each branch, sorted
    ratio: np.ndarray  # (B,) its share of the cluster: sum of f_jk / w_j
    move: np.ndarray  # (B, 2) its flow-weighted mean displacement

    def count(self, clusters: int) -> np.ndarray:
        """Number of branches of each cluster."""
        return np.bincount(self.cluster, minlength=clusters)


def branches(
    plan: np.ndarray, means_from: np.ndarray, means_to: np.ndarray, radius: float
) -> Branches:
    """Group each cluster's flows f_jk whose displacements lie within `radius` of each other.

    radius 0 keeps every flow as its own branch: the paper's literal transport.
    """
    j_all, k_all = np.nonzero(plan)
    ratio_all = plan[j_all, k_all] / plan.sum(axis=1)[j_all]
    move_all = means_to[k_all] - means_from[j_all]
    if radius <= 0:
        return Branches(cluster=j_all, ratio=ratio_all, move=move_all)
    cl, ra, mv = [], [], []
    bounds = np.searchsorted(j_all, np.arange(plan.shape[0] + 1))
    for j in range(plan.shape[0]):
        lo, hi = bounds[j], bounds[j + 1]
        # Largest flows first, so a branch's centre is set by the bulk of its mass.
        groups: list[list[float]] = []  # [ratio, weighted dy, weighted dx]
        for f in lo + np.argsort(-ratio_all[lo:hi], kind="stable"):
            r, (dy, dx) = ratio_all[f], move_all[f]
            for g in groups:
                if (g[1] / g[0] - dy) ** 2 + (g[2] / g[0] - dx) ** 2 <= radius * radius:
                    g[0] += r
                    g[1] += r * dy
                    g[2] += r * dx
                    break
            else:
                groups.append([r, r * dy, r * dx])
        for r, wy, wx in groups:
            cl.append(j)
            ra.append(r)
            mv.append((wy / r, wx / r))
    return Branches(
        cluster=np.array(cl, np.intp), ratio=np.array(ra), move=np.array(mv).reshape(-1, 2)
    )


def _smoothed(
    pix: np.ndarray, move: np.ndarray, weight: np.ndarray, sigma: float, shape: tuple[int, int]
) -> np.ndarray:
    """Displacements averaged over a Gaussian neighbourhood, weighted by the moving mass."""
    mass = np.zeros(shape)
    mass[pix[:, 0], pix[:, 1]] = weight
    wide = ndimage.gaussian_filter(mass, sigma, mode="constant")
    out = np.empty_like(move)
    for axis in range(2):
        field = np.zeros(shape)
        field[pix[:, 0], pix[:, 1]] = weight * move[:, axis]
        out[:, axis] = (
            ndimage.gaussian_filter(field, sigma, mode="constant")[pix[:, 0], pix[:, 1]]
            / wide[pix[:, 0], pix[:, 1]]
        )
    return out


def deposits(
    points: np.ndarray,
    coverage: np.ndarray,
    hist: Histogram,
    split: Branches,
    coherent: bool = True,
    smooth: float = 0.0,
    shape: tuple[int, int] | None = None,
) -> Deposits:
    """The shares of every point: its membership of cluster j split among j's branches.

    coherent: where a point's clusters each move one way, move the point as a whole by
    their membership-weighted displacement instead of scattering it cluster by cluster,
    so that shapes that only translate, scale or bend stay solid. Clusters whose mass
    splits (different branches) are still scattered, which is what opens holes and
    splits pieces.
    smooth: Gaussian width (pixels of the grid `shape` that the points lie on) over which
    the coherent displacement is averaged, so edges do not wobble at the cluster scale.
    """
    n, k = hist.index.shape
    c = len(hist.means)
    nb = split.count(c)
    first = np.searchsorted(split.cluster, np.arange(c))
    cov = coverage.astype(np.float32)
    member = hist.membership
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []  # (pixel, move, weight)
    scatter = np.ones((n, k), bool)
    if coherent:
        one = (nb == 1)[hist.index]
        m1 = np.where(one, member, 0.0)
        mass = m1.sum(axis=1)
        has = mass > 0
        move1 = split.move[first[hist.index]]  # (n, k, 2) the single branch's move
        mean = (m1[:, :, None] * move1).sum(axis=1)[has] / mass[has, None]
        if smooth > 0 and shape is not None:
            mean = _smoothed(points[has].astype(np.intp), mean, (cov * mass)[has], smooth, shape)
        parts.append((np.flatnonzero(has), mean, (cov * mass)[has]))
        scatter = ~one
    # Scattered (point, slot) entries, repeated once per branch of their cluster.
    pix, slot = np.nonzero(scatter)
    cl = hist.index[pix, slot]
    reps = nb[cl]
    e_pix = np.repeat(pix, reps)
    e_w = np.repeat(cov[pix] * member[pix, slot], reps)
    within = np.arange(len(e_pix)) - np.repeat(np.cumsum(reps) - reps, reps)
    br = np.repeat(first[cl], reps) + within
    parts.append((e_pix, split.move[br], e_w * split.ratio[br]))
    pixel = np.concatenate([p[0] for p in parts])
    move = np.concatenate([p[1] for p in parts]).astype(np.float32)
    return Deposits(
        y=points[pixel, 0].astype(np.float32),
        x=points[pixel, 1].astype(np.float32),
        dy=move[:, 0],
        dx=move[:, 1],
        weight=np.concatenate([p[2] for p in parts]).astype(np.float32),
    )


def _bilinear(
    dep: Deposits, t: float, gain: float, shape: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """Flat indices and weights of a bilinear (sub-pixel) splat of the deposits moved by t."""
    h, w = shape
    y = dep.y + np.float32(t) * dep.dy
    x = dep.x + np.float32(t) * dep.dx
    y0 = np.floor(y)
    x0 = np.floor(x)
    fy = y - y0
    fx = x - x0
    y0 = y0.astype(np.intp)
    x0 = x0.astype(np.intp)
    wt = dep.weight * np.float32(gain)
    # The corner weights (wt * wy) * wx, each row's product made once.
    top, bottom = wt * (1 - fy), wt * fy
    left, right = 1 - fx, fx
    base = y0 * w + x0
    rows = ((y0 >= 0) & (y0 < h), (y0 >= -1) & (y0 < h - 1))
    cols = ((x0 >= 0) & (x0 < w), (x0 >= -1) & (x0 < w - 1))
    idx, wts = [], []
    for oy, ox, wy, wx in (
        (0, 0, top, left),
        (0, 1, top, right),
        (1, 0, bottom, left),
        (1, 1, bottom, right),
    ):
        ok = rows[oy] & cols[ox]
        idx.append((base + (oy * w + ox))[ok])
        wts.append((wy * wx)[ok])
    return np.concatenate(idx), np.concatenate(wts)


def blend_frame(
    forward: Deposits, backward: Deposits, alpha: float, shape: tuple[int, int]
) -> np.ndarray:
    """Return I_blend = (1 - a) I_F + a I_B at transition value a (eq. 8)."""
    h, w = shape
    parts_i, parts_w = [], []
    if alpha < 1.0:
        i, wt = _bilinear(forward, alpha, 1.0 - alpha, shape)
        parts_i.append(i)
        parts_w.append(wt)
    if alpha > 0.0:
        i, wt = _bilinear(backward, 1.0 - alpha, alpha, shape)
        parts_i.append(i)
        parts_w.append(wt)
    img = np.bincount(np.concatenate(parts_i), np.concatenate(parts_w), minlength=h * w)
    return img.reshape(h, w).astype(np.float32)


def _monotone(
    points: np.ndarray,
    coverage: np.ndarray,
    own: Histogram,
    other: Histogram,
    work_spacing: float,
    shape: tuple[int, int],
) -> Deposits:
    """Every point moved as a whole along a monotone map onto the other shape's clusters."""
    move = monotone.moves(
        points.astype(np.float64), coverage, (own.means, own.weights),
        (other.means, other.weights), work_spacing,
    )  # fmt: skip
    # Smoothed as the flows' coherent moves are: a mass-weighted average of a monotone
    # field is close to monotone, and the outlines no longer show the cluster scale.
    move = _smoothed(
        points.astype(np.intp), move, coverage, MOTION_SMOOTHING * work_spacing, shape
    ).astype(np.float32)
    return Deposits(
        y=points[:, 0].astype(np.float32),
        x=points[:, 1].astype(np.float32),
        dy=move[:, 0],
        dx=move[:, 1],
        weight=coverage.astype(np.float32),
    )


def _along_flows(
    flows: Flows,
    source: tuple[np.ndarray, np.ndarray, Histogram],
    target: tuple[np.ndarray, np.ndarray, Histogram],
    coherent: bool,
    work_spacing: float,
    shape: tuple[int, int],
) -> tuple[Deposits, Deposits]:
    """Both shapes' deposits moved with their clusters along the EMD flows."""
    radius = BRANCH_RADIUS * work_spacing if coherent else 0.0
    smooth = MOTION_SMOOTHING * work_spacing
    (pts_s, wts_s, hist_s), (pts_d, wts_d, hist_d) = source, target
    fwd = deposits(
        pts_s,
        wts_s,
        hist_s,
        branches(flows.matrix, hist_s.means, hist_d.means, radius),
        coherent,
        smooth,
        shape,
    )
    bwd = deposits(
        pts_d,
        wts_d,
        hist_d,
        branches(flows.matrix.T, hist_d.means, hist_s.means, radius),
        coherent,
        smooth,
        shape,
    )
    return fwd, bwd


def peak(moved: Deposits, shape: tuple[int, int]) -> float:
    """The most coverage on one pixel of a shape moved half-way."""
    index, weight = _bilinear(moved, 0.5, 1.0, shape)
    return float(np.bincount(index, weight, minlength=shape[0] * shape[1]).max())


def both_ways(
    flows: Flows,
    source: tuple[np.ndarray, np.ndarray, Histogram],
    target: tuple[np.ndarray, np.ndarray, Histogram],
    coherent: bool,
    work_spacing: float,
    shape: tuple[int, int],
    transport: str = "auto",
) -> tuple[Deposits, Deposits]:
    """The forward (source onto the target) and backward (target onto the source) deposits.

    source, target: (points, coverage, histogram) of each shape on the working grid.
    transport: "flows" moves each shape's pixels with their clusters along the EMD flows;
    "monotone" along a monotone map onto the other shape's clusters; "auto" takes the
    flows unless they fold a shape (`FOLD_RATIO`), and then the map.
    """
    if transport == "flows":
        return _along_flows(flows, source, target, coherent, work_spacing, shape)
    mapped = (
        _monotone(*source, target[2], work_spacing, shape),
        _monotone(*target, source[2], work_spacing, shape),
    )
    if transport == "monotone":
        return mapped
    along = _along_flows(flows, source, target, coherent, work_spacing, shape)
    folded = max(peak(a, shape) / peak(m, shape) for a, m in zip(along, mapped, strict=True))
    return mapped if folded > FOLD_RATIO else along


def ramp(alpha: float) -> float:
    """How much of the full blend smoothing applies at alpha: 0 at the ends, 1 mid-way.

    Linear near the ends, so the first and last steps away from the exact end shapes
    are as small as the others.
    """
    return float(min(1.0, 4.0 * alpha * (1.0 - alpha)))


def _smoothed_blend(frame: np.ndarray, sigma: float) -> np.ndarray:
    """The blend smoothed by sigma, with the parts thinner than the blur kept."""
    # Three sigmas hold all but 0.3 % of the kernel, at 3/4 of the cost of four.
    wide = ndimage.gaussian_filter(frame, sigma, mode="constant", truncate=3.0)
    narrow = ndimage.gaussian_filter(frame, THIN_SIGMA * sigma, mode="constant", truncate=3.0)
    return np.maximum(wide, THIN_GAIN * np.minimum(narrow, 1.0))


def blend_volume(
    forward: Deposits,
    backward: Deposits,
    times: np.ndarray,
    ends: tuple[np.ndarray, np.ndarray],
    sigma: float,
    done: Callable[[float], None] = lambda fraction: None,
    frame: Callable[[Deposits, Deposits, float, tuple[int, int]], np.ndarray] = blend_frame,
) -> np.ndarray:
    """I_blend at every transport time on the working grid, smoothed by sigma ramped over it.

    ends: the coverage of the source and the target, the blend at times 0 and 1.
    done: called with the fraction of the frames made after each frame.
    frame: the blend of one frame (default `blend_frame`, eq. 8).
    """
    cov_s, cov_d = ends
    blend = np.empty((len(times), *cov_s.shape), np.float32)
    for i, a in enumerate(times):
        if a == 0.0:
            blend[i] = cov_s
        elif a == 1.0:
            blend[i] = cov_d
        else:
            one = frame(forward, backward, float(a), cov_s.shape)
            if sigma * ramp(float(a)) > 0:
                one = _smoothed_blend(one, sigma * ramp(float(a)))
            blend[i] = one
        done((i + 1) / len(times))
    return blend
