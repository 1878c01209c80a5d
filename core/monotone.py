"""A monotone transport map from one shape's pixels to the other shape's clusters.

The cluster flows of the paper move each cluster as a unit, and the moves blended
between neighbouring clusters are not a monotone map: where two neighbours' flows
converge, the moved shape folds onto itself and piles its mass into ridges, which the
cut then takes for strokes (the lumps of an 8 squeezed into an i). An optimal map for
the squared distance is the gradient of a convex function (Brenier), and moving along
it never folds a shape. The barycentric projection of an entropic plan is such a map
(the gradient of a log-sum-exp of affine functions), whatever the plan's accuracy, so
the moves stay fold-free even where the plan is only approximately optimal.
"""

from __future__ import annotations

import numpy as np

# Entropic width of the plan, in squared cluster spacings. The target of each pixel is a
# soft average of the other shape's cluster means; much narrower and the moved shape
# gathers on those means (dots at the cluster scale), much wider and it shrinks.
EPSILON = 0.5
# Sinkhorn iterations of the dual fitted between the two cluster histograms, a third of
# them spent lowering the width from the canvas scale (epsilon scaling).
FIT_ITERATIONS = 100
# Sinkhorn iterations against the pixels themselves, from that dual: the histogram
# stands for its pixels only up to the clusters' spread, which these correct.
REFINE_ITERATIONS = 3
# Pixels are pooled into BLOCK x BLOCK blocks for the plan: the moves are smoothed over
# a cluster spacing (about 6 working pixels) afterwards, so the blocks do not show.
BLOCK = 2


def _cost(points: np.ndarray, atoms: np.ndarray) -> np.ndarray:
    """Half the squared distance from every point to every atom."""
    sq = 0.5 * ((points**2).sum(1)[:, None] + (atoms**2).sum(1)[None, :]) - points @ atoms.T
    return np.maximum(sq, 0.0)


def _sinkhorn(
    cost: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    f: np.ndarray,
    g: np.ndarray,
    widths: list[tuple[float, int]],
) -> tuple[np.ndarray, np.ndarray]:
    """Dual potentials (f, g) of the entropic plan exp((f_i + g_j - cost_ij) / eps).

    widths: (eps, iterations) stages. Each stage's kernel is taken relative to the
    potentials so far (log-domain stabilisation by absorption), so a width far below
    the costs neither underflows nor divides by zero.
    """
    for eps, iterations in widths:
        kernel = np.exp((f[:, None] + g[None, :] - cost) / eps)
        u, v = np.ones(len(f)), np.ones(len(g))
        for _ in range(iterations):
            u = a / np.maximum(kernel @ v, 1e-300)
            v = b / np.maximum(kernel.T @ u, 1e-300)
        f = f + eps * np.log(u)
        g = g + eps * np.log(v)
    return f, g


def _rows(cost: np.ndarray, g: np.ndarray, a: np.ndarray, eps: float) -> np.ndarray:
    """The potential f that gives every row of the plan its mass a, for the given g."""
    z = (g[None, :] - cost) / eps
    top = z.max(axis=1)
    return eps * (np.log(a) - top - np.log(np.exp(z - top[:, None]).sum(axis=1)))


def _pooled(points: np.ndarray, mass: np.ndarray, block: int) -> tuple[np.ndarray, ...]:
    """Points pooled into blocks: each block's mass, mass centre and every point's block."""
    cell = np.floor(points / block).astype(np.intp)
    _, which = np.unique(cell[:, 0] * (cell[:, 1].max() + 1) + cell[:, 1], return_inverse=True)
    total = np.bincount(which, mass)
    centre = np.stack([np.bincount(which, mass * points[:, i]) for i in range(2)], 1)
    return total, centre / total[:, None], which


def moves(
    points: np.ndarray,
    mass: np.ndarray,
    histogram: tuple[np.ndarray, np.ndarray],
    atoms: tuple[np.ndarray, np.ndarray],
    spacing: float,
) -> np.ndarray:
    """Each point's displacement to its image under a monotone map onto the atoms.

    points, mass: (N, 2) positions and (N,) masses of one shape's pixels.
    histogram: (means, weights) of that shape's own clusters, which the plan is first
    fitted on (fast); atoms: (means, weights) of the other shape's clusters.
    spacing: the cluster spacing, which the entropic width is a fraction of.
    """
    own_means, own_weights = histogram
    means, weights = atoms
    eps = EPSILON * spacing**2
    a, b = own_weights / own_weights.sum(), weights / weights.sum()
    # Epsilon scaling: the first stages, at widths down from the canvas scale, find the
    # coarse assignment, which the narrow width alone reaches only slowly.
    cost = _cost(own_means, means)
    scaled = FIT_ITERATIONS // 3
    stages = [(e, 1) for e in np.geomspace(max(eps, cost.max() / 50.0), eps, scaled)]
    stages.append((eps, FIT_ITERATIONS - scaled))
    _, g = _sinkhorn(cost, a, b, np.zeros(len(a)), np.zeros(len(b)), stages)
    total, centre, which = _pooled(points, mass.astype(np.float64), BLOCK)
    cost = _cost(centre, means)
    a = total / total.sum()
    _, g = _sinkhorn(cost, a, b, _rows(cost, g, a, eps), g, [(eps, REFINE_ITERATIONS)])
    plan = np.exp((_rows(cost, g, a, eps)[:, None] + g[None, :] - cost) / eps)
    return (plan @ means / plan.sum(1)[:, None] - centre)[which]
