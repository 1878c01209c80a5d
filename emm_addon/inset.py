"""Outlines shrunk by a bevel's ellipse, also one sheared off the canvas's axes (no bpy).

A curve's bevel grows its outline by a disk in the curve's own units, which the object's
matrix turns into an ellipse on the image plane. ``core.outline.outlines`` shrinks by an
ellipse whose axes are the canvas's (a title scaled wider than tall); a title under a
sheared matrix (parented to a non-uniformly scaled, rotated Empty) has one whose axes
are turned. Erosion commutes with linear maps, so such a frame is warped until its
ellipse is a disk, shrunk by that disk and its outlines warped back.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from ..core import outline

# An inset matrix whose off-diagonal terms are this small against its largest is diagonal.
DIAGONAL = 1e-9


def is_diagonal(inset: np.ndarray) -> bool:
    """True when the ellipse's axes are the canvas's (no shear)."""
    k = np.asarray(inset, np.float64)
    return bool(abs(k[0, 1]) + abs(k[1, 0]) <= DIAGONAL * max(float(np.abs(k).max()), 1e-30))


def largest_axis(inset: np.ndarray) -> float:
    """The ellipse's largest semi-axis (canvas pixels)."""
    return float(np.linalg.svd(np.asarray(inset, np.float64), compute_uv=False)[0])


def outlines(frame: np.ndarray, inset: np.ndarray, fillet: float = 0.0) -> list[np.ndarray]:
    """outline.outlines of `frame` shrunk by the ellipse inset @ (unit disk).

    inset: (2, 2) in canvas pixels (x right, y down). fillet: as outline.outlines' for
    (down, across) when inset is diagonal; else in the warped frame, where the ellipse is a
    disk of its largest semi-axis.
    """
    k = np.asarray(inset, np.float64)
    if is_diagonal(k):
        return outline.outlines(frame, inset=(abs(k[1, 1]), abs(k[0, 0])), fillet=fillet)
    frame = np.asarray(frame, np.float64)
    ink = frame >= outline.LEVEL
    if not ink.any():
        return []
    # Only the ink's box (and a margin that keeps its rim outside) is warped.
    rows, cols = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
    r0, c0 = max(int(rows[0]) - 2, 0), max(int(cols[0]) - 2, 0)
    crop = frame[r0 : int(rows[-1]) + 3, c0 : int(cols[-1]) + 3]
    radius = largest_axis(k)
    # t maps the disk of `radius` onto the ellipse and shrinks nowhere else, so the warped
    # frame (t's inverse applied) loses no detail, and a stray within the tolerance there
    # is at most as large here.
    t = k / radius
    h, w = crop.shape
    corners = np.array([[0, 0], [w, 0], [0, h], [w, h]], np.float64) @ np.linalg.inv(t).T
    lo = np.floor(corners.min(axis=0)) - 1
    size = (np.ceil(corners.max(axis=0)) + 1 - lo).astype(int)
    qx, qy = np.meshgrid(lo[0] + np.arange(size[0]) + 0.5, lo[1] + np.arange(size[1]) + 0.5)
    # Pixel (r, c) of the crop has its centre at (c + 0.5, r + 0.5).
    x = t[0, 0] * qx + t[0, 1] * qy - 0.5
    y = t[1, 0] * qx + t[1, 1] * qy - 0.5
    warped = ndimage.map_coordinates(crop, [y, x], order=1, mode="constant", cval=0.0)
    rings = outline.outlines(warped, inset=radius, fillet=fillet)
    return [(ring + lo) @ t.T + np.array([c0, r0], np.float64) for ring in rings]
