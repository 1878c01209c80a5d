"""Boundary dithering of the binary morph (section 3.4, eq. 12)."""

from __future__ import annotations

import numpy as np

# The largest value of an outer boundary pixel: just below the 0.5 that reads as inside.
OUTSIDE = np.float32(0.5 - 1 / 512)


def boundary(binary: np.ndarray) -> np.ndarray:
    """Return the inner and outer boundary pixels (4-neighbourhood) of a frame or frames."""
    b = binary
    diff = np.zeros_like(b)
    # A pixel is on a boundary when one of its 4 neighbours has the other label.
    dy = b[..., 1:, :] != b[..., :-1, :]
    dx = b[..., :, 1:] != b[..., :, :-1]
    diff[..., 1:, :] |= dy
    diff[..., :-1, :] |= dy
    diff[..., :, 1:] |= dx
    diff[..., :, :-1] |= dx
    return diff


def dither_frame(binary: np.ndarray, blend: np.ndarray, threshold: float) -> np.ndarray:
    """Replace the boundary pixels of one binary frame by the blend, centred on its threshold.

    Inner boundary pixels stay at least 0.5 and outer ones below it, so the frame read
    at 0.5 is exactly the binary labelling: dithering softens edges, never moves them.
    """
    frame = binary.astype(np.float32)
    # Flat indices of the few boundary pixels: one scan of the mask, not one per use.
    e = np.flatnonzero(boundary(binary))
    # The labelling split the blend at `threshold`, not at 0.5: shifting the blend by
    # that much keeps soft edges consistent with it.
    soft = blend.ravel()[e] - np.float32(threshold - 0.5)
    inside = binary.ravel()[e]
    frame.ravel()[e] = np.where(inside, np.clip(soft, 0.5, 1.0), np.clip(soft, 0.0, OUTSIDE))
    return frame
