"""The area-keeping 3-D graph cut over (alpha, y, x) that binarises the blend (section 3.4)."""

from __future__ import annotations

import maxflow
import numpy as np

# The Potts weight between frames, relative to within a frame. Frames next to an end
# shape are close to it; a full weight would snap them onto it (a held frame).
TEMPORAL_WEIGHT = 0.3
# Cuts are repeated, at most AREA_PASSES times, until every frame's area is within
# this fraction of the linear interpolation.
AREA_TOLERANCE = 0.01
AREA_PASSES = 8
# Passes after the first AREA_FULL_STEPS move the aim by AREA_DAMPING of the miss. A
# cut's area jumps where a serif or a hairline comes and goes with the threshold, and
# the whole miss then swings the aim from one side of the jump to the other: three full
# steps left small hairline letters (an S of 220 px) up to 8 % off in some frames, in
# every serif font. Half steps after them bring 11 of 12 such letter pairs in three
# serif fonts within 1-5 % (STIX m -> a from 25 % to 13 %). Frames that the full steps
# bring within AREA_TOLERANCE are cut as before; only the frames still off are cut again.
AREA_FULL_STEPS = 3
AREA_DAMPING = 0.5
# The in-frame Potts term also links diagonal neighbours, weighted as Boykov and
# Kolmogorov's Cauchy-Crofton rule gives (w ~ angle share / edge length): with 4
# neighbours alone a 45-degree edge costs 41 % more than an axis one, which squares off
# small holes and flattens round outlines. The weights are scaled so that an axis-aligned
# edge costs what it did.
AXIS_SHARE = 1.0 / (1.0 + np.sqrt(2.0))
DIAGONAL_SHARE = AXIS_SHARE / np.sqrt(2.0)


def thresholds_for_area(blend: np.ndarray, areas: np.ndarray) -> np.ndarray:
    """Per-frame intensity whose upper set has the wanted area (the area-keeping bias)."""
    t, h, w = blend.shape
    n = h * w
    out = np.empty(t)
    for i in range(t):
        a = int(np.clip(round(areas[i]), 1, n - 1))
        flat = blend[i].ravel()
        # The a-th largest value, and the next below it: split the difference.
        part = np.partition(flat, (n - a - 1, n - a))
        out[i] = 0.5 * (part[n - a - 1] + part[n - a])
    return out


def band_of(labels: np.ndarray, radius: int, free: np.ndarray) -> np.ndarray:
    """Voxels of the free frames within `radius` pixels of a label change (the undecided band)."""
    change = np.zeros(labels.shape, bool)
    for axis in range(3):
        a = [slice(None)] * 3
        b = [slice(None)] * 3
        a[axis] = slice(1, None)
        b[axis] = slice(None, -1)
        d = labels[tuple(a)] != labels[tuple(b)]
        change[tuple(a)] |= d
        change[tuple(b)] |= d
    change[~free] = False
    # Grown within frames by shifted ORs (a square of side 2 radius + 1, as a maximum
    # filter would give), over the whole volume at once: no per-frame Python loop.
    band = change
    for _ in range(radius):
        for axis in (1, 2):
            a = [slice(None)] * 3
            b = [slice(None)] * 3
            a[axis] = slice(1, None)
            b[axis] = slice(None, -1)
            grown = band.copy()
            grown[tuple(a)] |= band[tuple(b)]
            grown[tuple(b)] |= band[tuple(a)]
            band = grown
    return band


def graph_cut(
    blend: np.ndarray,
    thresholds: np.ndarray,
    fixed: np.ndarray,
    fixed_labels: np.ndarray,
    weight_xy: float,
    weight_t: float,
    band_radius: int,
) -> np.ndarray:
    r"""Return the binary labelling L of the volume that minimises the energy of eq. (9)-(11).

    .. math::
        E(L) = \sum_v D_v(L_v)
             + w_{xy} \sum_{(u,v) \in N_{xy}} c_{uv} [L_u \ne L_v]
             + w_t \sum_{(u,v) \in N_t} [L_u \ne L_v]

    over the voxels v = (t, y, x), where :math:`N_{xy}` are the 8-neighbours within a frame
    (:math:`c_{uv}` = AXIS_SHARE or DIAGONAL_SHARE, so that an edge costs its length at
    every angle; the paper's 6-neighbourhood has only the 4 axis ones) and :math:`N_t`
    the same pixel in consecutive frames, with the
    data term of eq. (10), typo corrected (as printed it charges I for label 1):

    .. math::
        D_v(1) = 1 - \tilde I_v, \quad D_v(0) = \tilde I_v, \quad
        \tilde I_v = I_v - \tau_t + \tfrac12

    where :math:`\tau_t` is frame t's threshold, so the cut without smoothing is the
    threshold itself. A minimum cut only sees the difference
    :math:`D_v(0) - D_v(1) = 2 (I_v - \tau_t)`, so each voxel's terminal edges are the
    hinges :math:`\max(2 (I_v - \tau_t), 0)` for label 0 (outside where the blend says
    inside) and :math:`\max(2 (\tau_t - I_v), 0)` for label 1: non-negative capacities,
    zero on the side the blend already favours. The Potts term (eq. 11) then trims what
    the threshold alone would leave: pixel-scale noise, ragged edges, one-frame blips.

    Parameters
    ----------
    blend: float (T, H, W), I_blend on the working grid.
    thresholds: (T,) the frames' thresholds tau_t.
    fixed: bool (T,), frames that keep `fixed_labels` (the exact end shapes).
    fixed_labels: bool (F, H, W), one per fixed frame.
    weight_xy, weight_t: the Potts weights within a frame and between frames.
    band_radius: only voxels within this many pixels of a change of the thresholded
        labelling enter the graph; the rest keep their thresholded label and act as
        boundary conditions (their Potts edges become data terms of their neighbours).

    Returns
    -------
    bool (T, H, W), the labelling (1 = inside).
    """
    t, h, w = blend.shape
    labels = blend > thresholds[:, None, None]
    labels[fixed] = fixed_labels
    band = band_of(labels, band_radius, ~fixed)
    nodes = np.flatnonzero(band)
    if len(nodes) == 0:
        return labels
    n = len(nodes)
    flat_labels = labels.reshape(-1)
    diff = 2.0 * (blend.reshape(-1)[nodes] - thresholds[nodes // (h * w)])
    cost0 = np.maximum(diff, 0.0)  # choosing "outside" where the blend says inside
    cost1 = np.maximum(-diff, 0.0)
    # The volume padded by one voxel on every side, so that every node's ten neighbours
    # exist: a pad voxel has no label (-1) and no node, and costs nothing.
    ph, pw = h + 2, w + 2
    pad_of = (nodes // (h * w) + 1) * (ph * pw) + ((nodes // w) % h + 1) * pw + nodes % w + 1
    label_of = np.full((t + 2, ph, pw), -1, np.int8)
    label_of[1:-1, 1:-1, 1:-1] = labels
    label_of = label_of.reshape(-1)
    # Graph node of every voxel (-1: not in the band), for looking up neighbours.
    node_of = np.full(label_of.shape, -1, np.int32)
    ids = np.arange(n, dtype=np.int32)
    node_of[pad_of] = ids
    graph = maxflow.Graph[float](n, 5 * n)
    graph.add_nodes(n)
    w_axis, w_diag = weight_xy * AXIS_SHARE, weight_xy * DIAGONAL_SHARE
    steps = ((ph * pw, weight_t), (pw, w_axis), (1, w_axis), (pw + 1, w_diag), (pw - 1, w_diag))
    for stride, weight in steps:
        for step in (stride, -stride):
            nb = pad_of + step
            pos_c = node_of[nb]
            outside = pos_c < 0
            if step > 0:
                inside = ~outside
                count = int(np.count_nonzero(inside))
                graph.add_edges(
                    ids[inside], pos_c[inside], np.full(count, weight), np.full(count, weight)
                )
            # A neighbour outside the band has a known label: disagreeing with it
            # costs the Potts weight, which becomes part of this node's data term.
            lab = label_of[nb]
            cost0 += weight * (outside & (lab == 1))
            cost1 += weight * (outside & (lab == 0))
    # Label 1 is the source segment: a node that ends in the sink pays its source edge.
    graph.add_grid_tedges(ids, cost0, cost1)
    graph.maxflow()
    sink = graph.get_grid_segments(ids)
    out = flat_labels.copy()
    out[nodes] = ~sink
    return out.reshape(t, h, w)


def area_keeping_cut(
    blend: np.ndarray,
    areas: np.ndarray,
    fixed: np.ndarray,
    ends: np.ndarray,
    smoothness: float,
    passes: int = AREA_PASSES,
    aim: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The area-keeping graph-cut labelling of the volume, each frame's threshold, next aim.

    Each frame's threshold is set so that the thresholded frame has the frame's target
    area (the linear interpolation of the end areas), then `graph_cut` smooths it with
    weights `smoothness` within a frame and TEMPORAL_WEIGHT times that between frames.
    The Potts term trims or fills what the threshold alone would decide (thin parts,
    corners, gaps), so the area after a cut misses the target; further cuts aim past it
    by the miss (by AREA_DAMPING of it after AREA_FULL_STEPS), cutting again only the frames
    still more than AREA_TOLERANCE off, and each frame keeps the pass that came closest.
    aim: the areas the first cut's thresholds aim at (default: the targets); the aim a
    further cut would use is returned, so a later labelling of a similar volume can
    start from it.
    """
    aim = areas.copy() if aim is None else aim.copy()
    fixed = np.asarray(fixed, bool)
    best_labels = best_thresholds = None
    best_miss = np.full(len(areas), np.inf)
    hold = fixed
    for n in range(passes):
        thresholds = thresholds_for_area(blend, np.maximum(aim, 1))
        labels = graph_cut(
            blend,
            thresholds,
            hold,
            ends if best_labels is None else best_labels[hold],
            weight_xy=smoothness,
            weight_t=smoothness * TEMPORAL_WEIGHT,
            band_radius=1,
        )
        cut = ~hold
        miss = areas - labels.sum(axis=(1, 2))
        rel = np.abs(miss) / np.maximum(areas, 1)
        # Each frame keeps the pass that came closest to its area.
        better = cut & (rel < best_miss) if best_labels is not None else np.ones_like(cut)
        if best_labels is None:
            best_labels, best_thresholds = labels, thresholds.copy()
        else:
            best_labels[better], best_thresholds[better] = labels[better], thresholds[better]
        best_miss[better] = rel[better]
        aim[cut] += (1.0 if n < AREA_FULL_STEPS else AREA_DAMPING) * miss[cut]
        # Only the frames that still miss are cut again, the others held as they are:
        # a further pass costs what those frames cost, not the whole volume.
        hold = fixed | (best_miss <= AREA_TOLERANCE)
        if hold.all():
            break
    return best_labels, best_thresholds, aim
