"""Boundary dithering of the binary morph (section 3.4, eq. 12)."""

from __future__ import annotations

import numpy as np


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
    """Replace boundary pixels of the binary frames by the blend, centred on its threshold."""
    frames = binary.astype(np.float32)
    edge = boundary(binary)
    for i in range(len(frames)):
        # The graph cut split the blend at thresholds[i], not at 0.5: shifting the
        # blend by that much keeps soft edges consistent with the labelling.
        e = edge[i]
        frames[i][e] = np.clip(blend[i][e] - thresholds[i] + 0.5, 0.0, 1.0)
    return frames
