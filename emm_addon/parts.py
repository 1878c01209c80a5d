"""Part labels of an object's silhouette: one per character, spline island or mesh piece.

The labels lie on the bake's canvas and agree with its mask to the pixel: 0 exactly where
the mask is 0, a part number > 0 on every inside pixel.

Text and curves are read from a temporary copy whose material indices mark the parts
(Blender keeps them on the evaluated mesh's faces); the copy and its data are removed
before returning, so the user's file is as it was and Undo sees nothing.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator

import bpy
import numpy as np
from mathutils.geometry import interpolate_bezier
from scipy import ndimage

from ..core.parts import renumber
from . import geometry, raster

# Blender's limit on material slots (MAXMAT): longer texts share parts between neighbours.
MAX_SLOTS = 32767
# Points of an outline tested against another one when deciding whether it lies inside.
CONTAINMENT_SAMPLES = 32


def part_labels(
    obj: bpy.types.Object,
    depsgraph: bpy.types.Depsgraph,
    canvas: raster.Canvas,
    mask: np.ndarray,
) -> np.ndarray:
    """Int32 part labels of `obj` on `canvas`, 0 exactly where `mask` (its silhouette) is 0."""
    tris, tri_parts = _triangle_parts(obj, depsgraph)
    flat = raster.project(tris, canvas.origin, canvas.u, canvas.v)
    labels = raster.rasterize_labels(flat, tri_parts + 1, canvas)
    labels = fill_nearest(labels, mask)
    if not labels.any():
        # Nothing of the copy landed on the mask (it should not happen): one part.
        return mask.astype(np.int32)
    if obj.type == "FONT":
        # Characters are already in reading order (the body's).
        return _consecutive(labels)
    return renumber(labels)


def fill_nearest(labels: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """`labels` cut to `mask`, each mask pixel without a label given its nearest part's."""
    out = np.where(mask, labels, 0).astype(np.int32)
    todo = mask & (out == 0)
    if not todo.any() or not out.any():
        return out
    # Only the mask's box matters: every label left lies in it.
    rows, cols = np.nonzero(mask)
    box = np.s_[rows.min() : rows.max() + 1, cols.min() : cols.max() + 1]
    crop = out[box]
    _, (iy, ix) = ndimage.distance_transform_edt(crop == 0, return_indices=True)
    crop[todo[box]] = crop[iy, ix][todo[box]]
    return out


def _triangle_parts(
    obj: bpy.types.Object, depsgraph: bpy.types.Depsgraph
) -> tuple[np.ndarray, np.ndarray]:
    """The evaluated object's world triangles (N, 3, 3) and each one's part index (N,) >= 0."""
    if obj.type == "FONT":
        with _evaluated_copy(obj, depsgraph, _mark_characters) as tmp:
            return geometry.world_triangles_and_materials(tmp, depsgraph)
    if obj.type == "CURVE":
        with _evaluated_copy(obj, depsgraph, _mark_islands) as tmp:
            return geometry.world_triangles_and_materials(tmp, depsgraph)
    with _evaluated_copy(obj, depsgraph, None) as tmp:
        tris = geometry.world_triangles(tmp, depsgraph)
    return tris, triangle_pieces(tris)


@contextlib.contextmanager
def _evaluated_copy(
    obj: bpy.types.Object,
    depsgraph: bpy.types.Depsgraph,
    mark: Callable[[bpy.types.ID], None] | None,
) -> Iterator[bpy.types.Object]:
    """A visible temporary copy of `obj` (its data copied and marked if `mark`), then removed."""
    data = obj.data.copy() if mark is not None else obj.data
    tmp = None
    try:
        if mark is not None:
            mark(data)
        # The object's copy keeps its modifiers, parent and constraints, so it evaluates
        # to the same geometry and place; it is visible even where `obj` is hidden.
        tmp = obj.copy()
        tmp.data = data
        tmp.hide_viewport = False
        depsgraph.scene.collection.objects.link(tmp)
        with geometry.as_rendered(tmp):
            depsgraph.update()
            yield tmp
    finally:
        if tmp is not None:
            bpy.data.objects.remove(tmp)
        if data is not obj.data:
            bpy.data.curves.remove(data)
        depsgraph.update()


def _give_slots(curve: bpy.types.Curve, count: int) -> None:
    """Exactly `count` empty material slots, given before any index is set.

    Blender clamps material indices to the slots there are: a spline's when it is set,
    a character's when the text is evaluated.
    """
    curve.materials.clear()
    for _ in range(count):
        curve.materials.append(None)


def _mark_characters(curve: bpy.types.TextCurve) -> None:
    """Give each character of a text its own material index, in body order."""
    n = len(curve.body_format)
    _give_slots(curve, min(n, MAX_SLOTS))
    for i, fmt in enumerate(curve.body_format):
        fmt.material_index = i * MAX_SLOTS // n if n > MAX_SLOTS else i


def _mark_islands(curve: bpy.types.Curve) -> None:
    """Give each spline the material index of its island (an outline and its holes)."""
    flat = curve.dimensions == "2D"
    islands = spline_islands([_outline(s) if flat else None for s in curve.splines])
    _give_slots(curve, min(max(islands, default=0) + 1, MAX_SLOTS))
    for spline, island in zip(curve.splines, islands, strict=True):
        spline.material_index = min(island, MAX_SLOTS - 1)


def _outline(spline: bpy.types.Spline) -> np.ndarray | None:
    """A closed spline's outline (M, 2) in the curve's XY plane, or None if it is open."""
    if not spline.use_cyclic_u:
        return None
    if spline.type == "BEZIER":
        bp = spline.bezier_points
        steps = max(spline.resolution_u, 1) + 1
        pts = []
        for i in range(len(bp)):
            a, b = bp[i], bp[(i + 1) % len(bp)]
            seg = interpolate_bezier(a.co, a.handle_right, b.handle_left, b.co, steps)
            pts.extend((p.x, p.y) for p in seg[:-1])
    else:
        # POLY and NURBS: the control polygon (close enough to tell inside from outside).
        pts = [(p.co[0], p.co[1]) for p in spline.points]
    return np.array(pts, np.float64) if len(pts) >= 3 else None


def _signed_area(poly: np.ndarray) -> float:
    """Shoelace area of a closed polygon (M, 2)."""
    x, y = poly[:, 0], poly[:, 1]
    return float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) / 2


def _inside_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Which points (P, 2) lie inside the closed polygon (M, 2) (even-odd rule)."""
    x, y = points[:, 0:1], points[:, 1:2]
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return (crosses & (x < x_at)).sum(axis=1) % 2 == 1


def spline_islands(outlines: list[np.ndarray | None]) -> list[int]:
    """Island index (0, 1, ... in spline order) of each outline: outlines with their holes.

    An outline's parent is the smallest larger outline holding most of its points (most,
    not all: outlines may touch); a hole, an outline with an odd number of ancestors,
    belongs to its parent's island. Open splines (None) are islands of their own.
    """
    n = len(outlines)
    closed = np.array([o is not None for o in outlines], bool)
    area = np.zeros(n)
    lo = np.full((n, 2), np.inf)
    hi = np.full((n, 2), -np.inf)
    for k in np.flatnonzero(closed):
        area[k] = abs(_signed_area(outlines[k]))
        lo[k], hi[k] = outlines[k].min(axis=0), outlines[k].max(axis=0)
    parent = [-1] * n
    for a in np.flatnonzero(closed):
        pts = outlines[a]
        sample = pts[:: max(1, len(pts) // CONTAINMENT_SAMPLES)]
        # Only larger outlines whose box holds this one's can hold it.
        boxed = closed & (area > area[a]) & (lo <= lo[a]).all(axis=1) & (hi >= hi[a]).all(axis=1)
        holders = [
            b for b in np.flatnonzero(boxed) if _inside_polygon(sample, outlines[b]).mean() > 0.5
        ]
        if holders:
            parent[a] = int(min(holders, key=lambda b: area[b]))
    depth = [0] * n
    for k in range(n):
        p = parent[k]
        while p >= 0:
            depth[k] += 1
            p = parent[p]
    # A hole joins its parent's island; every other outline starts one.
    root = [parent[k] if depth[k] % 2 else k for k in range(n)]
    order = {r: i for i, r in enumerate(sorted(set(root)))}
    return [order[r] for r in root]


def triangle_pieces(tris: np.ndarray) -> np.ndarray:
    """Connected piece index (N,) of each triangle (N, 3, 3): triangles sharing a corner join."""
    if len(tris) == 0:
        return np.zeros(0, np.int32)
    # Corners at the same place count as one, so split edges (e.g. by a modifier) join.
    _, corner = np.unique(tris.reshape(-1, 3), axis=0, return_inverse=True)
    corner = corner.reshape(-1, 3)
    root = np.arange(int(corner.max()) + 1)
    a = np.concatenate([corner[:, 0], corner[:, 0]])
    b = np.concatenate([corner[:, 1], corner[:, 2]])
    # Union-find in bulk: hook each edge's roots to the smaller one, then jump pointers.
    while True:
        ra, rb = root[a], root[b]
        if (ra == rb).all():
            break
        low = np.minimum(ra, rb)
        np.minimum.at(root, ra, low)
        np.minimum.at(root, rb, low)
        while True:
            jumped = root[root]
            if (jumped == root).all():
                break
            root = jumped
    _, piece = np.unique(root[corner[:, 0]], return_inverse=True)
    return piece.astype(np.int32)


def _consecutive(labels: np.ndarray) -> np.ndarray:
    """The same labels renumbered 1..n in their order, dropping numbers no pixel has."""
    ids = np.unique(labels)
    ids = ids[ids > 0]
    remap = np.zeros(int(labels.max()) + 1, np.int32)
    remap[ids] = np.arange(1, len(ids) + 1, dtype=np.int32)
    return remap[labels]
