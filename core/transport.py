"""Cluster transport along the EMD flows and the forward/backward blend (section 3.3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .fcm import Histogram


@dataclass(frozen=True)
class Deposits:
    """Every (pixel, cluster, flow) share of one shape: where it starts, moves and weighs."""

    y: np.ndarray  # float32 (E,) start row
    x: np.ndarray  # float32 (E,) start column
    dy: np.ndarray  # float32 (E,) full displacement (alpha = 1)
    dx: np.ndarray
    weight: np.ndarray  # float32 (E,) coverage * membership * f_jk / w_j


def deposits(
    points: np.ndarray,
    coverage: np.ndarray,
    hist: Histogram,
    plan: np.ndarray,
    means_to: np.ndarray,
) -> Deposits:
    """Split each point's membership of cluster j among j's flows f_jk (rows of `plan`)."""
    n, k = hist.index.shape
    cluster = hist.index.ravel()
    share = (hist.membership * coverage[:, None].astype(np.float32)).ravel()
    order = np.argsort(cluster, kind="stable")
    counts = np.bincount(cluster, minlength=plan.shape[0])
    starts = np.cumsum(counts) - counts
    j, kk = np.nonzero(plan)
    ratio = plan[j, kk] / plan.sum(axis=1)[j]  # f_jk / w_j
    per_flow = counts[j]
    flow = np.repeat(np.arange(len(j)), per_flow)
    within = np.arange(len(flow)) - np.repeat(np.cumsum(per_flow) - per_flow, per_flow)
    entry = order[starts[j][flow] + within]
    pixel = entry // k
    move = (means_to[kk] - hist.means[j]).astype(np.float32)
    return Deposits(
        y=points[pixel, 0].astype(np.float32),
        x=points[pixel, 1].astype(np.float32),
        dy=move[flow, 0],
        dx=move[flow, 1],
        weight=(share[entry] * ratio[flow]).astype(np.float32),
    )


def _nearest(
    dep: Deposits, t: float, gain: float, shape: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """Flat indices and weights of the deposits moved by t, each dropped on its nearest pixel.

    Nearest-pixel drops cost a quarter of bilinear ones; the blend is smoothed at the
    cluster scale afterwards, which hides the quantisation.
    """
    h, w = shape
    y = np.rint(dep.y + np.float32(t) * dep.dy).astype(np.intp)
    x = np.rint(dep.x + np.float32(t) * dep.dx).astype(np.intp)
    ok = (y >= 0) & (y < h) & (x >= 0) & (x < w)
    return (y * w + x)[ok], dep.weight[ok] * np.float32(gain)


def blend_frame(
    forward: Deposits, backward: Deposits, alpha: float, shape: tuple[int, int]
) -> np.ndarray:
    """Return I_blend = (1 - a) I_F + a I_B at transition value a (eq. 8)."""
    h, w = shape
    parts_i, parts_w = [], []
    if alpha < 1.0:
        i, wt = _nearest(forward, alpha, 1.0 - alpha, shape)
        parts_i.append(i)
        parts_w.append(wt)
    if alpha > 0.0:
        i, wt = _nearest(backward, 1.0 - alpha, alpha, shape)
        parts_i.append(i)
        parts_w.append(wt)
    img = np.bincount(np.concatenate(parts_i), np.concatenate(parts_w), minlength=h * w)
    return img.reshape(h, w).astype(np.float32)
