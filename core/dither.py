"""Boundary dithering of the binary morph (section 3.4, eq. 12)."""

from __future__ import annotations

import numpy as np

# The largest value of an outer boundary pixel: just below the 0.5 that reads as inside.
OUTSIDE = np.float32(0.5 - 1 / 512)


def boundary(binary: np.ndarray) -> np.ndarray:
    """Return the inner and outer boundary pixels (4-neighbourhood) of each frame."""
    b = binary
    diff = np.zeros_like(b)
    # A pixel is on a boundary when one of its 4 neighbours has the other label.
    dy = b[:, 1:, :] != b[:, :-1, :]
    dx = b[:, :, 1:] != b[:, :, :-1]
    diff[:, 1:, :] |= dy
    diff[:, :-1, :] |= dy
    diff[:, :, 1:] |= dx
    diff[:, :, :-1] |= dx
    return diff


def dither(binary: np.ndarray, blend: np.ndarray, thresholds: np.ndarray) -> np.ndarray:
    """Replace boundary pixels of the binary frames by the blend, centred on its threshold.

    Inner boundary pixels stay at least 0.5 and outer ones below it, so the frames read
    at 0.5 are exactly the binary labelling: dithering softens edges, never moves them.
    """
    frames = binary.astype(np.float32)
    edge = boundary(binary)
    for i in range(len(frames)):
        # The graph cut split the blend at thresholds[i], not at 0.5: shifting the
        # blend by that much keeps soft edges consistent with the labelling.
        e = edge[i]
        soft = blend[i][e] - np.float32(thresholds[i] - 0.5)
        inside = binary[i][e]
        frames[i][e] = np.where(inside, np.clip(soft, 0.5, 1.0), np.clip(soft, 0.0, OUTSIDE))
    return frames
