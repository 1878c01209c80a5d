"""One 3-D graph cut over (alpha, y, x) that binarises the blend (section 3.4, eq. 9-11)."""

from __future__ import annotations

import maxflow
import numpy as np
from scipy import ndimage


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
    band = np.zeros_like(change)
    size = 2 * radius + 1
    for i in np.flatnonzero(free):
        if change[i].any():
            band[i] = ndimage.maximum_filter(change[i], size=size)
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
    """Return the minimum-energy binary labelling of the volume.

    Data term (eq. 10, typo corrected): label 1 costs 1 - I, label 0 costs I, with I
    shifted so that the frame's threshold sits at 0.5. Smoothness (eq. 11): Potts,
    6-neighbourhood, `weight_xy` within a frame and `weight_t` between frames.
    Frames where `fixed` is true keep `fixed_labels` (the exact end shapes).
    Only voxels within `band_radius` of a change of the thresholded labelling enter
    the graph; the rest keep their thresholded label and act as boundary conditions.
    """
    t, h, w = blend.shape
    labels = blend > thresholds[:, None, None]
    labels[fixed] = fixed_labels
    band = band_of(labels, band_radius, ~fixed)
    nodes = np.flatnonzero(band)
    if len(nodes) == 0:
        return labels
    flat_blend = blend.reshape(-1)
    flat_labels = labels.reshape(-1)
    diff = 2.0 * (flat_blend[nodes] - thresholds[nodes // (h * w)])
    cost0 = np.maximum(diff, 0.0)  # choosing "outside" where the blend says inside
    cost1 = np.maximum(-diff, 0.0)
    coord = (nodes // (h * w), (nodes // w) % h, nodes % w)
    size = (t, h, w)
    strides = (h * w, w, 1)
    graph = maxflow.Graph[float](len(nodes), 3 * len(nodes))
    graph.add_nodes(len(nodes))
    # Graph node of every voxel (-1: not in the band), for looking up neighbours.
    node_of = np.full(t * h * w, -1, np.int32)
    node_of[nodes] = np.arange(len(nodes), dtype=np.int32)
    for axis, weight in ((0, weight_t), (1, weight_xy), (2, weight_xy)):
        for step in (1, -1):
            ok = (coord[axis] + step >= 0) & (coord[axis] + step < size[axis])
            src = np.flatnonzero(ok)
            nb = nodes[src] + step * strides[axis]
            pos_c = node_of[nb]
            inside = pos_c >= 0
            if step == 1:
                graph.add_edges(
                    src[inside].astype(np.int32),
                    pos_c[inside].astype(np.int32),
                    np.full(inside.sum(), weight),
                    np.full(inside.sum(), weight),
                )
            # A neighbour outside the band has a known label: disagreeing with it
            # costs the Potts weight, which becomes part of this node's data term.
            out_src = src[~inside]
            out_lab = flat_labels[nb[~inside]]
            n = len(nodes)
            cost0 += weight * np.bincount(out_src[out_lab], minlength=n)
            cost1 += weight * np.bincount(out_src[~out_lab], minlength=n)
    # Label 1 is the source segment: a node that ends in the sink pays its source edge.
    graph.add_grid_tedges(np.arange(len(nodes), dtype=np.int32), cost0, cost1)
    graph.maxflow()
    sink = graph.get_grid_segments(np.arange(len(nodes), dtype=np.int32))
    out = flat_labels.copy()
    out[nodes] = ~sink
    return out.reshape(t, h, w)
