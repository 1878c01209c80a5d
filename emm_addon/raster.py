"""Silhouettes of triangles on a shared canvas in one plane (numpy only, no bpy).

The canvas is a rectangle in a 3-D plane (origin, unit axes u and v, normal n).
Masks use image order: row 0 is the top of the canvas (largest v).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Objects count as parallel when their normals differ by less than this (about 1.8 degrees).
PARALLEL_COS = 0.9995


@dataclass(frozen=True)
class Canvas:
    """A pixel grid lying in a plane of world space."""

    origin: np.ndarray  # (3,) a point of the plane
    u: np.ndarray  # (3,) unit axis, image x (columns)
    v: np.ndarray  # (3,) unit axis, image y (rows go along -v)
    normal: np.ndarray  # (3,) unit, u x v
    u0: float  # plane coordinates of the canvas's lower-left corner
    v0: float
    pixel: float  # size of one pixel in world units
    width: int
    height: int

    @property
    def centre(self) -> np.ndarray:
        """World position of the canvas's centre."""
        cu = self.u0 + self.width * self.pixel / 2
        cv = self.v0 + self.height * self.pixel / 2
        return self.origin + cu * self.u + cv * self.v

    @property
    def size(self) -> tuple[float, float]:
        """World size (along u, along v)."""
        return self.width * self.pixel, self.height * self.pixel


def plane_basis(normal: np.ndarray, x_hint: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit axes (u, v) of the plane with `normal`, u as close to `x_hint` as possible."""
    n = normal / np.linalg.norm(normal)
    u = x_hint - np.dot(x_hint, n) * n
    if np.linalg.norm(u) < 1e-9:
        # The hint is along the normal: any axis of the plane will do.
        alt = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        u = alt - np.dot(alt, n) * n
    u = u / np.linalg.norm(u)
    return u, np.cross(n, u)


# A mesh lies in the plane of its own Z axis when at least this share of its area faces
# that axis exactly: a title converted to a mesh, whose front and back are flat, however
# deep its extrusion (thin strokes extruded ten times as deep still have 8 %).
FLAT_SHARE = 0.05


def dominant_normal(triangles: np.ndarray, prefer: np.ndarray | None = None) -> np.ndarray | None:
    """The normal of the plane the triangles lie in, or None without area: `prefer` (the
    object's own Z axis) if enough of their area faces it, else their area-weighted main
    direction (a flat or a bent sheet)."""
    cross = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    if not np.isfinite(cross).all() or np.abs(cross).sum() == 0:
        return None
    area = np.linalg.norm(cross, axis=1)
    unit = cross / np.maximum(area, 1e-30)[:, None]
    if prefer is not None and np.linalg.norm(prefer) > 0:
        z = prefer / np.linalg.norm(prefer)
        # Front and back faces point opposite ways: only the line of a normal counts.
        if area @ (np.abs(unit @ z) >= PARALLEL_COS) >= FLAT_SHARE * area.sum():
            return z
    # The scatter matrix ignores the sign too.
    w, vecs = np.linalg.eigh(cross.T @ unit)
    return vecs[:, np.argmax(w)]


def project(triangles: np.ndarray, origin: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Plane coordinates (N, 3, 2) of world triangles (N, 3, 3), projected along the normal."""
    rel = triangles - origin
    return np.stack([rel @ u, rel @ v], axis=-1)


def projected_area(tris2d: np.ndarray) -> float:
    """Total unsigned area of 2-D triangles (overlaps counted twice)."""
    a = tris2d[:, 1] - tris2d[:, 0]
    b = tris2d[:, 2] - tris2d[:, 0]
    return float(np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum() / 2)


def fit_canvas(
    shapes: list[np.ndarray],
    origin: np.ndarray,
    u: np.ndarray,
    v: np.ndarray,
    long_side: int,
    margin: float = 0.05,
) -> Canvas:
    """The canvas holding every 2-D triangle set in `shapes`, `margin` of its size on each side."""
    pts = np.concatenate([s.reshape(-1, 2) for s in shapes])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    extent = hi - lo
    pad = margin * float(extent.max())
    lo, extent = lo - pad, extent + 2 * pad
    pixel = float(extent.max()) / long_side
    width = max(2, int(np.ceil(extent[0] / pixel - 1e-6)))
    height = max(2, int(np.ceil(extent[1] / pixel - 1e-6)))
    # Centre the whole-pixel grid on the shapes.
    u0 = float(lo[0] + (extent[0] - width * pixel) / 2)
    v0 = float(lo[1] + (extent[1] - height * pixel) / 2)
    n = np.cross(u, v)
    return Canvas(
        origin=origin, u=u, v=v, normal=n, u0=u0, v0=v0, pixel=pixel, width=width, height=height
    )


# Triangles whose pixel box fits in SMALL x SMALL are filled in batches (text has thousands).
SMALL = 8
BATCH = 4096


def _inside(tri: np.ndarray, sign: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Pixel centres (xs, ys) inside the triangles tri (..., 3, 2), for either winding."""
    inside = np.ones(np.broadcast_shapes(xs.shape, ys.shape), bool)
    for i in range(3):
        ax, ay = tri[..., i, 0], tri[..., i, 1]
        bx, by = tri[..., (i + 1) % 3, 0], tri[..., (i + 1) % 3, 1]
        # Edge function, >= 0 on the inner side.
        inside &= sign * ((bx - ax) * (ys - ay) - (by - ay) * (xs - ax)) >= -1e-9
    return inside


def _pixel_hits(tris2d: np.ndarray, canvas: Canvas):
    """Chunks of (triangle index, row, column): each pixel centre inside each triangle."""
    # Pixel coordinates: x to the right, y downwards from the top edge.
    px = (tris2d[..., 0] - canvas.u0) / canvas.pixel
    py = canvas.height - (tris2d[..., 1] - canvas.v0) / canvas.pixel
    pts = np.stack([px, py], axis=-1)
    e1 = pts[:, 1] - pts[:, 0]
    e2 = pts[:, 2] - pts[:, 0]
    area2 = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    keep = np.flatnonzero(np.abs(area2) > 1e-12)
    pts, sign = pts[keep], np.sign(area2[keep])
    # Pixel boxes: centres (i + 0.5) that may lie inside, clipped to the canvas.
    x0 = np.maximum(np.floor(pts[..., 0].min(axis=1) - 0.5).astype(np.int64), 0)
    x1 = np.minimum(np.ceil(pts[..., 0].max(axis=1) - 0.5).astype(np.int64), canvas.width - 1)
    y0 = np.maximum(np.floor(pts[..., 1].min(axis=1) - 0.5).astype(np.int64), 0)
    y1 = np.minimum(np.ceil(pts[..., 1].max(axis=1) - 0.5).astype(np.int64), canvas.height - 1)
    valid = (x1 >= x0) & (y1 >= y0)
    small = valid & (x1 - x0 < SMALL) & (y1 - y0 < SMALL)
    grid = np.arange(SMALL)
    for start in range(0, int(small.sum()), BATCH):
        idx = np.flatnonzero(small)[start : start + BATCH]
        xs = x0[idx, None, None] + grid[None, None, :]
        ys = y0[idx, None, None] + grid[None, :, None]
        inside = _inside(pts[idx, None, None], sign[idx, None, None], xs + 0.5, ys + 0.5)
        inside &= (xs <= x1[idx, None, None]) & (ys <= y1[idx, None, None])
        shape = inside.shape
        tri = np.broadcast_to(keep[idx, None, None], shape)[inside]
        yield tri, np.broadcast_to(ys, shape)[inside], np.broadcast_to(xs, shape)[inside]
    for i in np.flatnonzero(valid & ~small):
        xs = np.arange(x0[i], x1[i] + 1) + 0.5
        ys = (np.arange(y0[i], y1[i] + 1) + 0.5)[:, None]
        rows, cols = np.nonzero(_inside(pts[i], sign[i], xs, ys))
        yield np.full(len(rows), keep[i]), rows + y0[i], cols + x0[i]


def rasterize(tris2d: np.ndarray, canvas: Canvas) -> np.ndarray:
    """Boolean mask (H, W): pixels whose centre lies in at least one triangle."""
    mask = np.zeros((canvas.height, canvas.width), bool)
    for _tri, rows, cols in _pixel_hits(tris2d, canvas):
        mask[rows, cols] = True
    return mask


def rasterize_labels(tris2d: np.ndarray, labels: np.ndarray, canvas: Canvas) -> np.ndarray:
    """Int32 (H, W): each pixel's smallest label (> 0) among the triangles covering it, else 0."""
    none = np.iinfo(np.int32).max
    out = np.full((canvas.height, canvas.width), none, np.int32)
    labels = np.asarray(labels, np.int32)
    for tri, rows, cols in _pixel_hits(tris2d, canvas):
        # minimum.at, not assignment: where triangles of two labels overlap, the result
        # must not depend on the order numpy writes repeated indices in.
        np.minimum.at(out, (rows, cols), labels[tri])
    out[out == none] = 0
    return out
