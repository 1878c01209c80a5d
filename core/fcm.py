"""Floating-bin histogram of a silhouette by Fuzzy C-Means (paper, section 3.1)."""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

# FCM is fitted on a subsample of this many points per cluster (at most FIT_SAMPLE);
# full-resolution memberships are then computed once. Beyond a few dozen points per
# cluster the means move by a small fraction of the cluster spacing.
POINTS_PER_CLUSTER = 40
FIT_SAMPLE = 20_000
SEED_POINTS_PER_CLUSTER = 10
LLOYD_STEPS = 2
FCM_STEPS = 6
FIT_NEIGHBOURS = 6


@dataclass(frozen=True)
class Histogram:
    """Fuzzy clusters of one shape: means, weights and each point's K nearest memberships."""

    means: np.ndarray  # (C, 2) membership-weighted means, eq. (2)
    weights: np.ndarray  # (C,) membership mass, sums to 1 (eq. (3), corrected)
    index: np.ndarray  # (N, K) int32: the K nearest clusters of each point
    membership: np.ndarray  # (N, K) float32: their memberships, rows sum to 1


def _kmeanspp(
    points: np.ndarray, weights: np.ndarray, c: int, rng: np.random.Generator
) -> np.ndarray:
    """Pick c seeds by k-means++ (weighted), so that clusters cover the shape evenly."""
    n = len(points)
    first = rng.choice(n, p=weights / weights.sum())
    centres = [points[first]]
    d2 = ((points - points[first]) ** 2).sum(1)
    for _ in range(1, c):
        p = d2 * weights
        total = p.sum()
        i = rng.choice(n, p=p / total) if total > 0 else rng.integers(n)
        centres.append(points[i])
        d2 = np.minimum(d2, ((points - points[i]) ** 2).sum(1))
    return np.array(centres)


def _fcm_memberships(d2: np.ndarray, fuzziness: float) -> np.ndarray:
    """FCM membership from squared distances: u_c proportional to d_c^(-2/(m-1))."""
    d2 = np.maximum(d2, 1e-12)
    # Work relative to the nearest cluster so large exponents neither overflow nor vanish.
    r = d2.min(axis=1, keepdims=True) / d2
    u = r if fuzziness == 2.0 else r ** (1.0 / (fuzziness - 1.0))
    return u / u.sum(axis=1, keepdims=True)


def fit_centres(
    points: np.ndarray, weights: np.ndarray, clusters: int, fuzziness: float, seed: int
) -> np.ndarray:
    """Return FCM cluster centres fitted on a fixed-seed subsample of the points."""
    rng = np.random.default_rng(seed)
    sample = min(FIT_SAMPLE, max(4000, POINTS_PER_CLUSTER * clusters))
    if len(points) > sample:
        # Same seed and point count give the same subsample, so a translated shape
        # gets translated clusters and its flows are the translation.
        pick = np.sort(rng.choice(len(points), sample, replace=False))
        pts, wts = points[pick], weights[pick]
    else:
        pts, wts = points, weights
    c = min(clusters, len(pts))
    # Seeding needs only a rough cover of the shape: a smaller subsample keeps the
    # c sequential k-means++ draws cheap.
    seed_n = min(len(pts), SEED_POINTS_PER_CLUSTER * c)
    seed_pick = np.sort(rng.choice(len(pts), seed_n, replace=False))
    centres = _kmeanspp(pts[seed_pick], wts[seed_pick], c, rng)
    for _ in range(LLOYD_STEPS):
        label = cKDTree(centres).query(pts)[1]
        mass = np.bincount(label, wts, c)
        keep = mass > 0
        for axis in range(2):
            centres[keep, axis] = np.bincount(label, wts * pts[:, axis], c)[keep] / mass[keep]
    k = min(FIT_NEIGHBOURS, c)
    for _ in range(FCM_STEPS):
        # Memberships beyond the nearest few clusters are negligible (they fall off as
        # d^(-2/(m-1))), so the update uses those only: O(n k) instead of O(n c).
        d, idx = cKDTree(centres).query(pts, k=k)
        if k == 1:
            d, idx = d[:, None], idx[:, None]
        um = (_fcm_memberships(d * d, fuzziness) ** fuzziness * wts[:, None]).ravel()
        flat = idx.ravel()
        mass = np.bincount(flat, um, c)
        keep = mass > 0
        for axis in range(2):
            num = np.bincount(flat, um * np.repeat(pts[:, axis], k), c)
            centres[keep, axis] = num[keep] / mass[keep]
    return centres


def histogram(
    points: np.ndarray,
    weights: np.ndarray,
    clusters: int,
    fuzziness: float,
    neighbours: int,
    seed: int,
) -> Histogram:
    """Build the floating-bin histogram of weighted points (weights = pixel coverage)."""
    centres = fit_centres(points, weights, clusters, fuzziness, seed)
    k = min(neighbours, len(centres))
    d, idx = cKDTree(centres).query(points, k=k)
    if k == 1:
        d, idx = d[:, None], idx[:, None]
    u = _fcm_memberships(d * d, fuzziness).astype(np.float32)
    c = len(centres)
    wu = (u * weights[:, None]).ravel()
    flat = idx.ravel()
    mass = np.bincount(flat, wu, c)
    # A cluster nobody is near enough to (possible only with tiny K) is dropped.
    keep = mass > 0
    remap = np.cumsum(keep) - 1
    means = np.stack(
        [np.bincount(flat, wu * np.repeat(points[:, a], k), c) for a in range(2)], axis=1
    )
    means = means[keep] / mass[keep, None]
    return Histogram(
        means=means,
        weights=mass[keep] / mass.sum(),
        index=remap[idx].astype(np.int32),
        membership=u,
    )


def histograms(
    shapes: Sequence[tuple[np.ndarray, np.ndarray]],
    clusters: int,
    fuzziness: float,
    neighbours: int,
    seed: int,
) -> list[Histogram]:
    """The histograms of several (points, weights) shapes, built side by side.

    They are independent and their k-d tree queries release the GIL, so two threads
    take about the time of one.
    """
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = [
            pool.submit(histogram, p, w, clusters, fuzziness, neighbours, seed) for p, w in shapes
        ]
        return [j.result() for j in jobs]
