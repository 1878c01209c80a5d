"""Signed-distance-field interpolation: the peer method of the paper's Fig. 10."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from .inputs import as_alphas, as_mask, check_canvas, check_pair
from .result import MorphResult


def signed_distance(mask: np.ndarray) -> np.ndarray:
    """Return the signed distance to the boundary in pixels, positive inside."""
    if mask.all():
        # No outline inside the canvas: its edge is the outline (unpadded, scipy measured
        # from one corner, and the shape was eaten from there).
        inside = ndimage.distance_transform_edt(np.pad(mask, 1))[1:-1, 1:-1]
    else:
        inside = ndimage.distance_transform_edt(mask)
    outside = ndimage.distance_transform_edt(~mask)
    # Half a pixel either side puts the zero level on the pixel boundary.
    return np.where(mask, inside - 0.5, 0.5 - outside).astype(np.float32)


def sdf_morph(
    source: np.ndarray, target: np.ndarray, frames: int | Sequence[float] = 24
) -> MorphResult:
    """Morph by linear interpolation of the two signed distance fields (the baseline)."""
    t0 = time.perf_counter()
    s = as_mask(source, "source")
    d = as_mask(target, "target")
    alphas = as_alphas(frames)
    check_pair(s, d)
    check_canvas(s.shape, len(alphas))
    ds, dd = signed_distance(s), signed_distance(d)
    h, w = s.shape
    blend = np.empty((len(alphas), h, w), np.float32)
    for i, a in enumerate(alphas):
        field = (1.0 - a) * ds + a * dd
        # A one-pixel ramp across the zero level gives anti-aliased edges.
        blend[i] = np.clip(field + 0.5, 0.0, 1.0)
    binary = np.empty(blend.shape, bool)
    for i, a in enumerate(alphas):
        binary[i] = s if a == 0.0 else d if a == 1.0 else blend[i] > 0.5
        if a in (0.0, 1.0):
            blend[i] = binary[i]
    return MorphResult(
        frames=blend,
        binary=binary,
        blend=blend.copy(),
        alphas=alphas,
        timings={"total": time.perf_counter() - t0},
    )
