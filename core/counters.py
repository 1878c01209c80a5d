"""Counters kept: a counter both shapes have stays a counter on the way.

Between unrelated letters that both have a counter (e -> o, o -> d, A -> a), the two
counters overlap only in part mid-way, so the blend over them is half ink, the cut fills
them in, or the ring around them breaks where only one letter has ink and the counter
becomes a bay: it closes for a while and opens again (Hello -> World lost both of its
counters mid-way). Each counter of the source is matched with the nearest counter of the
target; its in-between shape is the blend of their signed distances, both moved to where
the counter is at that time, and its core (deeper than COUNTER_CORE of the smaller one's
inradius) is carved out of the blend. A frame whose ring around a core is still open is
given the cheapest dam across the mouth: the background pixels of a minimum cut between
the core and the outside, each costing what the blend lacks of the frame's threshold
there, widened to a stroke as thick as the ring's.
"""

from __future__ import annotations

import maxflow
import numpy as np
from scipy import ndimage

from .sdf import signed_distance
from .threads import Thread, widened
from .topology import FOUR, half_width, holes

# How deep inside the interpolated counter the carved core starts, as a fraction of the
# smaller end counter's inradius: the outer part is left to the cut, so the counter's
# outline still follows the blend.
COUNTER_CORE = 0.5
# Counters are matched only this many times the larger one's radius apart, at most: a
# counter carried further would cut through other strokes (a whole word's B and O).
REACH = 2.5
# The cost of damming a pixel where the blend is already at the threshold, as a fraction
# of the threshold: among equally cheap dams the shortest is taken.
DAM_FLOOR = 0.05
# A dam's half-width over the half-width of the ring's strokes (see core.threads).
DAM_NECK = 1.0


def _counters(mask: np.ndarray, least: float) -> list[np.ndarray]:
    """The holes of at least `least` pixels of one mask."""
    labels, n = ndimage.label(holes(mask), FOUR)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    return [labels == k for k in range(1, n + 1) if sizes[k] >= least]


def matched_counters(source: np.ndarray, target: np.ndarray, least: float) -> list:
    """(source, target, move) of counters matched nearest first, one to one, each within
    REACH of the other: their signed distances (positive inside, `core.sdf`) and the
    move (dy, dx) between centres."""
    cs, cd = _counters(source, least), _counters(target, least)
    if not cs or not cd:
        return []
    at_s = np.array([ndimage.center_of_mass(c) for c in cs])
    at_d = np.array([ndimage.center_of_mass(c) for c in cd])
    far = np.linalg.norm(at_s[:, None] - at_d[None], axis=2)
    radius_s = np.sqrt([c.sum() / np.pi for c in cs])
    radius_d = np.sqrt([c.sum() / np.pi for c in cd])
    far[far > REACH * np.maximum(radius_s[:, None], radius_d[None])] = np.inf
    pairs = []
    while np.isfinite(far).any():
        i, j = np.unravel_index(np.argmin(far), far.shape)
        pairs.append((signed_distance(cs[i]), signed_distance(cd[j]), at_d[j] - at_s[i]))
        far[i, :] = far[:, j] = np.inf
    return pairs


def counter_cores(pairs: list, times: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """(T, H, W) int8: k > 0 where frame t's k-th matched counter's core is, 0 elsewhere."""
    cores = np.zeros((len(times), *shape), np.int8)
    for k, (d0, d1, move) in enumerate(pairs[:127], start=1):
        depth = max(1.0, COUNTER_CORE * min(d0.max(), d1.max()))
        far = float(d0.min() + d1.min())
        for i, t in enumerate(times):
            if 0.0 < t < 1.0:
                # Both counters moved to where the counter is at t, then blended: the
                # counter travels from one letter's place to the other's as it changes
                # shape (a plain blend of two counters apart would vanish mid-way).
                a = ndimage.shift(d0, t * move, order=1, cval=far)
                b = ndimage.shift(d1, (t - 1) * move, order=1, cval=far)
                cores[i][((1 - t) * a + t * b) >= depth] = k
    return cores


def carve(volume: np.ndarray, cores: np.ndarray) -> np.ndarray:
    """The blend with every counter core emptied."""
    return np.where(cores > 0, np.float32(0.0), volume)


def seal_counters(
    labels: np.ndarray,
    blend: np.ndarray,
    thresholds: np.ndarray,
    fixed: np.ndarray,
    cores: np.ndarray,
) -> np.ndarray:
    """The labelling with a dam across the mouth of every counter core left open."""
    out = labels.copy()
    free = np.flatnonzero(~np.asarray(fixed) & cores.any(axis=(1, 2)))
    # One counter after another, each over all the frames: a counter's dams are widened
    # before the next one's are looked for, so two never claim the same gap.
    for k in np.unique(cores[free][cores[free] > 0]):
        dams: dict[int, list[Thread]] = {}
        for j in free:
            core = cores[j] == k
            if not core.any():
                continue
            sealed = _dam(out[j], blend[j], float(thresholds[j]), core)
            if (sealed & ~out[j]).any():
                half = DAM_NECK * _ring_half_width(sealed, core)
                dams[int(j)] = [Thread(sealed & ~out[j], half, core)]
            out[j] = sealed
        # As thick as the ring's strokes, so that it reads as a stroke (core.threads).
        for j, wide in widened(dams).items():
            out[j] |= wide
    return out


def _ring_half_width(mask: np.ndarray, core: np.ndarray) -> float:
    """About half the width of the strokes around a counter core: their area over their
    outline's length, within twice the core's radius of it."""
    reach = 2.0 * np.sqrt(core.sum() / np.pi) + 2.0
    return half_width(mask & (ndimage.distance_transform_edt(~core) <= reach), FOUR)


def _dam(mask: np.ndarray, field: np.ndarray, tau: float, core: np.ndarray) -> np.ndarray:
    """One frame with the cheapest background pixels filled that enclose `core`."""
    open_core = core & ~mask
    if not open_core.any() or holes(mask)[open_core].all():
        return mask
    h, w = mask.shape
    graph = maxflow.Graph[float]()
    ids = graph.add_grid_nodes((h, w))
    cost = np.maximum(tau - field, 0.0) + DAM_FLOOR * tau
    for dy, dx in ((0, 1), (1, 0)):
        # Between two background pixels, the mean of their costs; ink is a wall.
        weights = np.zeros((h, w))
        a, b = (slice(0, h - dy), slice(0, w - dx)), (slice(dy, h), slice(dx, w))
        both = ~mask[a] & ~mask[b]
        weights[a] = np.where(both, 0.5 * (cost[a] + cost[b]), 0.0)
        structure = np.zeros((3, 3))
        structure[1 + dy, 1 + dx] = 1
        graph.add_grid_edges(ids, weights=weights, structure=structure, symmetric=True)
    edge = np.zeros((h, w), bool)
    edge[[0, -1], :] = edge[:, [0, -1]] = True
    big = 1e9
    graph.add_grid_tedges(ids, np.where(open_core, big, 0.0), np.where(edge & ~mask, big, 0.0))
    graph.maxflow()
    inside = ~graph.get_grid_segments(ids) & ~mask
    # The dam: the core's side of the cut, where it meets the outside's.
    dam = inside & ndimage.binary_dilation(~inside & ~mask, FOUR) & ~core
    # A working pixel thicker, so that it reads as a stroke, not a thread.
    return mask | (ndimage.binary_dilation(dam, FOUR) & ~core)
