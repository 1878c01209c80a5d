"""EMD flows between two floating-bin histograms (paper, section 3.2)."""

from __future__ import annotations

import numpy as np
import ot

from .result import Flows
from .topology import holes

# Points sampled along each segment to measure how much of it lies in the NOR region.
NOR_SAMPLES = 48


def nor_lengths(a: np.ndarray, b: np.ndarray, nor: np.ndarray) -> np.ndarray:
    """Return, for every pair (j, k), the length of segment a_j-b_k inside the NOR region."""
    h, w = nor.shape
    t = (np.arange(NOR_SAMPLES) + 0.5) / NOR_SAMPLES
    out = np.empty((len(a), len(b)))
    d = np.sqrt(((a[:, None, :] - b[None, :, :]) ** 2).sum(-1))
    # One source cluster at a time keeps the sample array small (Nt x samples).
    for j in range(len(a)):
        p = a[j][None, None, :] + (b[:, None, :] - a[j][None, None, :]) * t[None, :, None]
        y = np.clip(np.rint(p[..., 0]).astype(np.intp), 0, h - 1)
        x = np.clip(np.rint(p[..., 1]).astype(np.intp), 0, w - 1)
        out[j] = nor[y, x].mean(axis=1) * d[j]
    return out


def enclosed_nor(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """The NOR region enclosed by the two shapes together: holes of their union.

    Flows that cross it pass through a counter (the space under the bar of an "A"
    that the bowl of a "B" closes), which is what leaves isolated blobs. Empty space
    that reaches the canvas border is the way between separate shapes: a translation
    or a split must cross it, so it is not charged.
    """
    return holes(source | target)


def emd_flows(
    source_means: np.ndarray,
    source_weights: np.ndarray,
    target_means: np.ndarray,
    target_weights: np.ndarray,
    nor: np.ndarray | None,
    nor_weight: float,
    length: float,
) -> Flows:
    r"""Solve the exact EMD between two floating-bin histograms with the cost of eq. (5).

    .. math::
        f^* = \arg\min_{f \ge 0} \sum_{j,k} f_{jk} t_{jk}
        \quad \text{s.t.} \quad \sum_k f_{jk} = a_j, \quad \sum_j f_{jk} = b_k

    .. math::
        t_{jk} = \frac{d_{jk}^2 + \lambda_{NOR} (d^{NOR}_{jk})^2}{L^2}

    where :math:`d_{jk} = \lVert \mu^S_j - \mu^D_k \rVert` is the distance between the
    cluster means, :math:`d^{NOR}_{jk}` the length of the segment between them that lies in
    the NOR region (`nor_lengths`, sampled at NOR_SAMPLES points), :math:`\lambda_{NOR}`
    = `nor_weight` and L = `length`, the canvas's long side, so that the weight means the
    same at every resolution. Squared lengths make long moves dear (mass moves to its
    nearest counterpart); the NOR term makes moves across enclosed empty space dear, so
    that mass goes round a counter instead of jumping it. Solved by the network simplex
    of `ot.emd` (exact, no regularisation).

    Parameters
    ----------
    source_means, target_means: (Ns, 2), (Nt, 2) cluster means mu (y, x).
    source_weights, target_weights: (Ns,), (Nt,) cluster masses; normalised to a, b.
    nor: bool mask of the NOR region on the same grid (None or empty: no NOR term).
    nor_weight: lambda_NOR >= 0.
    length: the length unit L (pixels of the same grid).

    Returns
    -------
    Flows: the optimal flows f* (Ns, Nt) (entries below 1e-12 set to 0), the costs t and
    the inputs.
    """
    d2 = ((source_means[:, None, :] - target_means[None, :, :]) ** 2).sum(-1) / length**2
    cost = d2
    if nor_weight > 0 and nor is not None and nor.any():
        cost = d2 + nor_weight * (nor_lengths(source_means, target_means, nor) / length) ** 2
    a = source_weights / source_weights.sum()
    b = target_weights / target_weights.sum()
    plan = ot.emd(a, b, cost, numItermax=10_000_000)
    # Flows below 1e-12 are round-off of the network simplex, not transport.
    plan[plan < 1e-12] = 0.0
    return Flows(
        source_means=source_means,
        target_means=target_means,
        source_weights=a,
        target_weights=b,
        matrix=plan,
        cost=cost,
    )
