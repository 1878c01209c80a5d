"""Edge refinement: canvas-pixel frames from the working-grid labelling, one at a time.

The labelling decided cluster-scale shape on the working grid; each frame's edges are
refined to canvas pixels from the blend (moved just across the labelling's edge where
the cut overruled it) and softened by the boundary dither of eq. (12). Frames are made
on demand, so memory does not grow with the number of frames times the canvas.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from .dither import dither_frame
from .grid import WorkGrid

# How far past its frame's threshold the cut moves a voxel it overrules (see edge_field).
EDGE_MARGIN = np.float32(0.05)
# Gaussian width (working pixels) that rounds the edges the cut decided (see edge_field).
# 0.6 left a ripple at the working pixel's scale on every outline of a coarse grid (at
# 1024 px disk -> annulus turned 2.0 x its ends' interpolation); 1.0 removes it (1.1 x)
# and moves the area by under 1 %.
EDGE_SMOOTHING = 1.0


def edge_field(
    blend: np.ndarray, labels: np.ndarray, thresholds: np.ndarray, factor: int
) -> np.ndarray:
    """The blend moved just across each frame's threshold wherever the labelling overrules it.

    Resampled to the canvas and thresholded, it gives the labelling's edges with the
    sub-pixel position the blend knows. On a coarse grid (factor > 1) the field is also
    smoothed a little within each frame: where the cut overruled the blend, its edge is
    only known to a working pixel, and the smoothing rounds that staircase off.
    """
    tau = thresholds[:, None, None].astype(np.float32)
    field = np.where(
        labels, np.maximum(blend, tau + EDGE_MARGIN), np.minimum(blend, tau - EDGE_MARGIN)
    )
    if factor > 1 and EDGE_SMOOTHING > 0:
        # Smoothed as a field symmetric about the threshold: the blend runs from 0 to
        # about 1, and where the threshold is far from the middle (near the ends of a
        # long morph, 0.08 a frame before a square) a straight edge of the raw field
        # would cross it a smoothing width outside (a whole working pixel: the frames
        # before the last were 9 % too large, then the square popped in).
        reach = np.clip(np.minimum(tau, 1 - tau), 2 * EDGE_MARGIN, 0.5)
        signed = np.clip((field - tau) / reach, -1, 1)
        signed = ndimage.gaussian_filter(signed, (0, EDGE_SMOOTHING, EDGE_SMOOTHING))
        # Back to the blend's scale, half a unit either side, as dithering reads it.
        field = tau + np.float32(0.5) * signed
    return field


class CanvasFrames:
    """The frames of one morph at canvas resolution, each made when asked for.

    grid: the working grid; field, blend, thresholds: per working frame, in order of
    alpha (`order[j]` is the output index of working frame j); ends: the source and
    target canvas masks, which are the frames at alpha 0 and 1 exactly.
    """

    def __init__(
        self,
        grid: WorkGrid,
        ends: tuple[np.ndarray, np.ndarray],
        order: np.ndarray,
        alphas: np.ndarray,
        field: np.ndarray,
        blend: np.ndarray,
        thresholds: np.ndarray,
        dither: bool,
    ) -> None:
        self.grid, self.ends, self.dither = grid, ends, dither
        self.rank = np.argsort(order)  # working frame of every output frame
        self.alphas = alphas
        self.field, self.volume, self.thresholds = field, blend, thresholds
        self.shape: tuple[int, int] = ends[0].shape

    def __len__(self) -> int:
        return len(self.rank)

    def _end(self, i: int) -> np.ndarray | None:
        """The exact end shape of frame i as float32, or None for an inner frame."""
        a = self.alphas[i]
        if a == 0.0 or a == 1.0:
            return self.ends[0 if a == 0.0 else 1].astype(np.float32)
        return None

    def frame(self, i: int) -> np.ndarray:
        """Frame i: float32 (H, W) in [0, 1], inside where >= 0.5."""
        end = self._end(i)
        if end is not None:
            return end
        j = self.rank[i]
        up = self.grid.up(self.field[j])
        inside = up > self.thresholds[j]
        out = np.zeros(self.shape, np.float32)
        out[self.grid.box] = dither_frame(inside, up, self.thresholds[j]) if self.dither else inside
        return out

    def blend(self, i: int) -> np.ndarray:
        """I_blend of frame i at canvas resolution, float32 (H, W)."""
        end = self._end(i)
        if end is not None:
            return end
        out = np.zeros(self.shape, np.float32)
        out[self.grid.box] = self.grid.up(self.volume[self.rank[i]])
        return out
