"""Frames as vector outlines: closed polygons of the 0.5 level, and SVG files of them.

Coordinates are canvas pixels, as in an image: x to the right, y downwards, the canvas
spans [0, W] x [0, H] and pixel (row r, column c) covers [c, c + 1] x [r, r + 1], so
its centre is (c + 0.5, r + 0.5). A frame's labelling is `frame >= 0.5`; filling the
polygons with the even-odd rule gives it back (pixel centres inside the polygons).

Orientation: outer outlines have a positive signed area in these (y-down) coordinates,
which is clockwise on screen; holes are negative (anticlockwise on screen). Even-odd
filling does not need it, but it tells outlines and holes apart without nesting tests.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy import ndimage

LEVEL = 0.5
TOLERANCE = 0.25  # pixels: how far a simplified outline may stray from the traced one

# Marching squares. Corners of a cell clockwise on screen: 0 top-left, 1 top-right,
# 2 bottom-right, 3 bottom-left; edge k joins corner k and corner k + 1 (0 top, 1 right,
# 2 bottom, 3 left). A run of inside corners a..b (clockwise) is cut off by a segment
# from the edge after b to the edge before a, which keeps the inside on the right on
# screen. Saddles (5, 10) join their two inside corners: the labelling's pieces are
# 8-connected and its holes 4-connected (see despeckle), so diagonal neighbours touch.
_SEGMENTS: dict[int, list[tuple[int, int]]] = {
    0: [],
    1: [(0, 3)],
    2: [(1, 0)],
    3: [(1, 3)],
    4: [(2, 1)],
    5: [(0, 1), (2, 3)],  # 0 and 2 inside, joined: cut off the outside corners 1 and 3
    6: [(2, 0)],
    7: [(2, 3)],
    8: [(3, 2)],
    9: [(0, 2)],
    10: [(1, 2), (3, 0)],  # 1 and 3 inside, joined: cut off the outside corners 2 and 0
    11: [(1, 2)],
    12: [(3, 1)],
    13: [(0, 1)],
    14: [(3, 0)],
    15: [],
}
_TABLE = np.full((16, 2, 2), -1, np.int64)
for _case, _segs in _SEGMENTS.items():
    for _i, _seg in enumerate(_segs):
        _TABLE[_case, _i] = _seg


def outlines(
    frame: np.ndarray,
    tolerance: float = TOLERANCE,
    level: float = LEVEL,
    inset: float | tuple[float, float] = 0.0,
    fillet: float = 0.0,
) -> list[np.ndarray]:
    """Closed polygons (outer outlines and holes) of `frame >= level`, each (N, 2) as (x, y).

    inset > 0: the outlines of the labelling shrunk by that many pixels (an erosion by a
    disk; parts thinner than twice the inset vanish), for geometry whose bevel grows the
    outline back by as much. A pair (down, across) shrinks by an ellipse of those
    semi-axes, for a bevel scaled unevenly (a title stretched wider than it is tall).
    fillet > 0 (with inset): inner corners of the shrunk outline are rounded to a radius
    of at least inset + fillet (whole pixels), so that growing it back by inset leaves
    them a fillet of `fillet` instead of folding the outline there (across, for a pair).
    The shrunk outline's outer corners are sharp (see sharpen).
    """
    frame = _as_frame(frame)
    if not np.isscalar(inset):
        down, across = (float(v) for v in inset)
        if down > 0 and across > 0 and not np.isclose(down, across, rtol=1e-3):
            return _elliptic(frame, tolerance, level, down, across, fillet)
        inset = max(down, across) if min(down, across) > 0 else 0.0
    corner = np.zeros(2)
    if inset > 0:
        labels = frame >= level
        if not labels.any():
            return []
        # The distances only on the labelling's box, with a margin that keeps its rim
        # outside (after the fillet's growth): the same values at about half the cost.
        margin = _fillet_growth(fillet) + 2 if fillet > 0 else 2
        rows, cols = np.flatnonzero(labels.any(axis=1)), np.flatnonzero(labels.any(axis=0))
        r0, c0 = max(int(rows[0]) - margin, 0), max(int(cols[0]) - margin, 0)
        labels = labels[r0 : int(rows[-1]) + margin + 1, c0 : int(cols[-1]) + margin + 1]
        corner = np.array([c0, r0], np.float64)
        frame, level = inside_distance(labels), inset
        if fillet > 0:
            frame = np.maximum(frame, _closed_distance(labels, fillet))
    traced = _trace(frame, level)
    if tolerance <= 0:
        rings = [ring for ring, _, _ in traced]
    else:
        rings = [simplify(ring, tolerance, ins, outs) for ring, ins, outs in traced]
    return [sharpen(ring) + corner for ring in rings] if inset > 0 else rings


def _elliptic(
    frame: np.ndarray, tolerance: float, level: float, down: float, across: float, fillet: float
) -> list[np.ndarray]:
    """outlines() shrunk by an ellipse: the frame's rows stretched until it is a disk."""
    stretch = across / down
    rows = max(1, int(round(frame.shape[0] * stretch)))
    stretch = rows / frame.shape[0]
    # Row r' of the stretched frame (centre r' + 0.5) samples y = (r' + 0.5) / stretch.
    ys = (np.arange(rows) + 0.5) / stretch - 0.5
    yy, xx = np.meshgrid(ys, np.arange(frame.shape[1], dtype=np.float64), indexing="ij")
    tall = ndimage.map_coordinates(frame, [yy, xx], order=1, mode="constant")
    # A stray of the tolerance in the stretched frame is at most as much in this one.
    rings = outlines(tall, tolerance * min(1.0, stretch), level, across, fillet)
    return [ring / np.array([1.0, stretch]) for ring in rings]


def inside_distance(labels: np.ndarray) -> np.ndarray:
    """Distance (pixels) of each inside pixel centre to the labelling's outline; -0.5 outside.

    Outside pixels get the distance of those next to the outline, which is all that
    tracing a level above zero reads of them (it interpolates between neighbours only).
    """
    # Distance to the nearest outside centre; the outline lies half a pixel before it
    # (between the two centres), exactly so along straight pixel edges. Outside the
    # canvas counts as outside, as in trace().
    padded = np.pad(labels, 1)
    inside = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] - 0.5
    return np.where(labels, inside, -0.5)


def _fillet_growth(fillet: float) -> int:
    """Whole pixels the labelling is grown by for a fillet (see _closed_distance)."""
    return max(1, int(np.ceil(fillet)))


def _closed_distance(labels: np.ndarray, fillet: float) -> np.ndarray:
    """inside_distance of the labelling grown by `fillet` (whole pixels), less that growth.

    Its level sets above zero are those of inside_distance except near inner corners,
    which it fills to a radius of at least the level plus the growth (a closing by a
    disk): the max of both is the exact erosion along straight and outward-curved parts,
    and the closing's fillet in inner corners.
    """
    # A growth by whole pixels is exact along rows and columns and falls short (by up to
    # 0.3 px) at other angles, so the closing stays inside the exact erosion there
    # instead of adding a rim along every edge.
    grow = _fillet_growth(fillet)
    # The pixel centres within `grow` of the labelling's: a dilation by a disk of them
    # (cheaper than a distance transform of the outside).
    y, x = np.ogrid[-grow : grow + 1, -grow : grow + 1]
    grown = ndimage.binary_dilation(labels, x * x + y * y <= grow * grow)
    return inside_distance(grown) - grow


def trace(frame: np.ndarray, level: float = LEVEL) -> list[np.ndarray]:
    """The level set of a soft frame by marching squares, with sub-pixel vertices."""
    return [ring for ring, _, _ in _trace(frame, level)]


def _as_frame(frame: np.ndarray) -> np.ndarray:
    """The frame as float64 (H, W); ValueError with a sentence if it is not one."""
    frame = np.asarray(frame, np.float64)
    if frame.ndim != 2:
        raise ValueError(f"a frame is a 2-D array (H, W); got shape {frame.shape}")
    if not np.isfinite(frame).all():
        raise ValueError("the frame has NaN or infinite values; give coverage values in [0, 1]")
    return frame


def _trace(frame: np.ndarray, level: float) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Rings of the level set, each with the inside and outside pixel centre of every vertex."""
    frame = _as_frame(frame)
    # Pad with outside so that shapes touching the border close along the canvas edge.
    p = np.pad(frame, 1, constant_values=0.0 if level > 0 else level - 1.0)
    inside = p >= level
    rows, cols = p.shape
    n_h = rows * (cols - 1)  # horizontal edges, between (r, c) and (r, c + 1)
    bit = inside.astype(np.uint8)
    case = bit[:-1, :-1] | bit[:-1, 1:] << 1 | bit[1:, 1:] << 2 | bit[1:, :-1] << 3
    r, c = np.nonzero((case != 0) & (case != 15))
    if len(r) == 0:
        return []
    # Global ids of each cell's four edges (top, right, bottom, left).
    edge_ids = np.stack(
        [
            r * (cols - 1) + c,
            n_h + r * cols + c + 1,
            (r + 1) * (cols - 1) + c,
            n_h + r * cols + c,
        ],
        axis=1,
    )
    segs = _TABLE[case[r, c]]  # (n, 2, 2) local (from, to) edges, -1 for no segment
    used = segs[..., 0] >= 0
    cell = np.broadcast_to(np.arange(len(r))[:, None], used.shape)[used]
    src = edge_ids[cell, segs[..., 0][used]]
    dst = edge_ids[cell, segs[..., 1][used]]
    # Every crossing point has exactly one segment leaving it: follow them into rings.
    nxt = dict(zip(src.tolist(), dst.tolist(), strict=True))
    rings = []
    for start in src.tolist():
        if start not in nxt:
            continue
        ring = [start]
        node = nxt.pop(start)
        while node != start:
            ring.append(node)
            node = nxt.pop(node)
        rings.append(ring)
    ids = np.concatenate([np.array(ring) for ring in rings])
    pts, ins, outs = _edge_points(ids, p, level)
    bounds = np.cumsum([0] + [len(ring) for ring in rings])
    return [(pts[i:j], ins[i:j], outs[i:j]) for i, j in zip(bounds[:-1], bounds[1:], strict=True)]


def _edge_points(
    ids: np.ndarray, p: np.ndarray, level: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Crossing point, inside centre and outside centre (x, y) of each edge of padded `p`."""
    rows, cols = p.shape
    n_h = rows * (cols - 1)
    horizontal = ids < n_h
    k = np.where(horizontal, ids, ids - n_h)
    r0 = np.where(horizontal, k // (cols - 1), k // cols)
    c0 = np.where(horizontal, k % (cols - 1), k % cols)
    r1, c1 = r0 + ~horizontal, c0 + horizontal
    a, b = p[r0, c0], p[r1, c1]
    t = _crossing(a, b, level)
    # Padded index (r, c) is the pixel centre (c - 0.5, r - 0.5).
    end0 = np.stack([c0, r0], axis=1) - 0.5
    end1 = np.stack([c1, r1], axis=1) - 0.5
    pts = end0 + t[:, None] * (end1 - end0)
    first_in = (a >= level)[:, None]
    return pts, np.where(first_in, end0, end1), np.where(first_in, end1, end0)


def _crossing(a: np.ndarray, b: np.ndarray, level: float) -> np.ndarray:
    """Where between a (t = 0) and b (t = 1) the linear interpolation reaches `level`."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (level - a) / (b - a)
    # A value exactly at the level is inside: keep the vertex off that pixel centre, so
    # filling the polygon still finds the centre on its side.
    return np.clip(np.nan_to_num(t, nan=0.5), 0.01, 0.99)


def simplify(
    ring: np.ndarray,
    tolerance: float = TOLERANCE,
    inside: np.ndarray | None = None,
    outside: np.ndarray | None = None,
) -> np.ndarray:
    """A closed ring with fewer vertices, none of the dropped ones farther than `tolerance`.

    Douglas-Peucker on the two halves between the first vertex and the one farthest from
    it. With `inside` and `outside` (a point per vertex that must stay inside, on the
    ring's right on screen, and one that must stay outside), a shortcut that would move
    either across keeps more vertices, so filling the ring gives the same pixels. Rings
    that would fall below three vertices stay as they are.
    """
    if len(ring) <= 3:
        return ring
    guarded = inside is not None and outside is not None
    # Vertices in the middle of a straight run go first, at no cost (most of them, on the
    # pixel-edge runs of a hard-edged frame), so the search below sees far fewer points.
    d0 = ring - np.roll(ring, 1, axis=0)
    d1 = np.roll(ring, -1, axis=0) - ring
    bend = np.abs(d0[:, 0] * d1[:, 1] - d0[:, 1] * d1[:, 0]) > 1e-9
    bend |= (d0 * d1).sum(axis=1) <= 0  # turning back on itself
    if bend.sum() >= 3:
        ring = ring[bend]
        if guarded:
            inside, outside = inside[bend], outside[bend]
    n = len(ring)
    far = int(np.argmax(((ring - ring[0]) ** 2).sum(axis=1)))
    keep = np.zeros(n, bool)
    keep[0] = keep[far] = True
    # Plain 1-D coordinate arrays: the loop runs once per kept vertex, on short spans,
    # where numpy's per-call cost dominates.
    xs, ys = np.append(ring[:, 0], ring[0, 0]), np.append(ring[:, 1], ring[0, 1])
    if guarded:
        ix, iy = np.append(inside[:, 0], inside[0, 0]), np.append(inside[:, 1], inside[0, 1])
        ox, oy = np.append(outside[:, 0], outside[0, 0]), np.append(outside[:, 1], outside[0, 1])
    tol2 = tolerance * tolerance
    for lo, hi in ((0, far), (far, n)):
        stack = [(lo, hi)]
        while stack:
            i, j = stack.pop()
            if j - i < 2:
                continue
            ax, ay = xs[i], ys[i]
            dx, dy = xs[j] - ax, ys[j] - ay
            px, py = xs[i + 1 : j] - ax, ys[i + 1 : j] - ay
            length2 = dx * dx + dy * dy
            # Squared distances to the segment (to its ends beyond them).
            t = ((px * dx + py * dy) / length2).clip(0.0, 1.0) if length2 > 0 else 0.0
            ex, ey = px - t * dx, py - t * dy
            dist2 = ex * ex + ey * ey
            k = int(dist2.argmax())
            split = dist2[k] > tol2
            if not split and guarded:
                # Cross products: positive to the right of a->b on screen (y down).
                side_in = dx * (iy[i + 1 : j] - ay) - dy * (ix[i + 1 : j] - ax)
                side_out = dx * (oy[i + 1 : j] - ay) - dy * (ox[i + 1 : j] - ax)
                wrong = (side_in <= 0) | (side_out >= 0)
                if wrong.any():
                    split, k = True, int(np.where(wrong, dist2, -1.0).argmax())
            if split:
                m = i + 1 + k
                keep[m % n] = True
                stack += [(i, m), (m, j)]
    out = ring[keep]
    return out if len(out) >= 3 else ring


# Outer corners cut off by tracing: runs of edges shorter than this (pixels), at most
# CORNER_RUN long in all, between two edges at least as long as the run.
CORNER_EDGE = 1.5
CORNER_RUN = 3.0


def sharpen(ring: np.ndarray) -> np.ndarray:
    """The ring with each outer corner that tracing cut off put back as one vertex.

    Marching squares cuts a sharp corner across its last cell, a short edge (or a few)
    between the two sides. An outline grown by an offset of each vertex along its normal
    (a curve's bevel) turns that cut into a chamfer as long as 0.8 x the offset at a right
    angle, more at an acute one, where the title it comes from keeps its corner: so a run
    of short edges that turns outwards all the way is replaced by the point where the
    sides on either side of it meet.
    """
    n = len(ring)
    if n < 4:
        return ring
    edges = np.roll(ring, -1, axis=0) - ring  # edge i runs from vertex i to vertex i + 1
    length = np.hypot(edges[:, 0], edges[:, 1])
    # Outwards: to the right on screen (the ink is on the right), a positive cross in y-down.
    prev = np.roll(edges, 1, axis=0)
    outwards = prev[:, 0] * edges[:, 1] - prev[:, 1] * edges[:, 0] > 1e-12  # at vertex i
    short = length < CORNER_EDGE
    if short.all() or not short.any():
        return ring
    out = ring.copy()
    drop = np.zeros(n, bool)
    start = int(np.flatnonzero(~short)[0])  # begin the cyclic scan on a long edge
    i = 0
    while i < n:
        k = (start + i) % n
        if not short[k]:
            i += 1
            continue
        run = []
        while short[(start + i) % n]:
            run.append((start + i) % n)
            i += 1
        before, after = (run[0] - 1) % n, (run[-1] + 1) % n
        total = float(length[run].sum())
        first, last = run[0], (run[-1] + 1) % n  # the run's end vertices
        corners = [*run, last]  # the vertices where the run turns
        if (
            total > CORNER_RUN
            or min(length[before], length[after]) < total
            or not outwards[corners].all()
        ):
            continue
        d0, d1 = edges[before], edges[after]
        cross = d0[0] * d1[1] - d0[1] * d1[0]
        if cross <= 1e-12:
            continue  # the sides do not turn outwards: nothing to meet
        # ring[first] + t d0 = ring[last] + u d1
        gap = ring[last] - ring[first]
        t = (gap[0] * d1[1] - gap[1] * d1[0]) / cross
        meet = ring[first] + t * d0
        if (
            t < 0
            or max(np.hypot(*(meet - ring[first])), np.hypot(*(meet - ring[last]))) > CORNER_RUN
        ):
            continue
        out[first] = meet
        drop[corners[1:]] = True
    kept = out[~drop]
    return kept if len(kept) >= 3 else ring


def signed_area(ring: np.ndarray) -> float:
    """Shoelace area of a closed ring: positive for outer outlines, negative for holes."""
    x, y = ring[:, 0], ring[:, 1]
    return float((x * np.roll(y, -1) - np.roll(x, -1) * y).sum() / 2)


def fill(rings: list[np.ndarray], shape: tuple[int, int]) -> np.ndarray:
    """The pixels (H, W) whose centres the rings enclose under the even-odd rule."""
    h, w = shape
    toggles = np.zeros((h, w + 1), np.int64)
    for ring in rings:
        x0, y0 = ring[:, 0], ring[:, 1]
        x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
        lo, hi = np.minimum(y0, y1), np.maximum(y0, y1)
        # Rows whose centre y = r + 0.5 lies in [lo, hi) of an edge.
        r0 = np.maximum(np.ceil(lo - 0.5).astype(np.int64), 0)
        r1 = np.minimum(np.ceil(hi - 0.5).astype(np.int64), h)
        counts = np.maximum(r1 - r0, 0)
        if counts.sum() == 0:
            continue
        edge = np.repeat(np.arange(len(x0)), counts)
        first = np.cumsum(counts) - counts
        row = np.repeat(r0, counts) + np.arange(counts.sum()) - np.repeat(first, counts)
        yc = row + 0.5
        x = x0[edge] + (yc - y0[edge]) * (x1[edge] - x0[edge]) / (y1[edge] - y0[edge])
        # The crossing flips every pixel whose centre lies to its right.
        col = np.clip(np.floor(x - 0.5).astype(np.int64) + 1, 0, w)
        np.add.at(toggles, (row, col), 1)
    return (np.cumsum(toggles, axis=1)[:, :w] % 2).astype(bool)


def svg_path(rings: list[np.ndarray], decimals: int = 2) -> str:
    """The SVG path data of the rings: one `M ... Z` subpath per ring."""
    parts = []
    for ring in rings:
        pts = " ".join(f"{x:.{decimals}f} {y:.{decimals}f}" for x, y in ring)
        parts.append(f"M{pts}Z")
    return "".join(parts)


def svg(rings: list[np.ndarray], width: int, height: int, color: str = "#000000") -> str:
    """An SVG document of the canvas with the rings as one even-odd filled path."""
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}">\n'
        f'<path fill="{color}" fill-rule="evenodd" d="{svg_path(rings)}"/>\n'
        "</svg>\n"
    )


def write_svg(path: str | Path, frame: np.ndarray, tolerance: float = TOLERANCE) -> Path:
    """Write the outlines of a soft frame (H, W) as an SVG file of the canvas's size."""
    path = Path(path)
    h, w = np.shape(frame)
    path.write_text(svg(outlines(frame, tolerance), w, h))
    return path
