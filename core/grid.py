"""The working grid: the part of the canvas a morph touches, in blocks of pixels.

Transport, the cut and pacing run on a grid coarse enough that clusters are about
WORK_SPACING working pixels apart; only the last step (edge refinement and dithering)
works in canvas pixels. Structure finer than the cluster spacing is smoothed away by the
fuzzy memberships anyway, so this costs no detail and bounds the work by the number of
clusters, not by the canvas.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .boxes import box_around
from .result import Flows

# Clusters are about this many working pixels apart.
WORK_SPACING = 6.0


@dataclass(frozen=True)
class WorkGrid:
    """The canvas part `rows, cols` in blocks of factor x factor pixels."""

    factor: int
    shape: tuple[int, int]  # the part of the canvas worked on (H, W)
    spacing: float  # cluster spacing on the canvas, pixels
    origin: tuple[int, int] = (0, 0)  # where that part starts on the canvas

    @property
    def work_spacing(self) -> float:
        """The cluster spacing in working pixels."""
        return self.spacing / self.factor

    @property
    def box(self) -> tuple[slice, slice]:
        """The rows and columns of the canvas that the grid covers."""
        (y, x), (h, w) = self.origin, self.shape
        return slice(y, y + h), slice(x, x + w)

    def down(self, mask: np.ndarray) -> np.ndarray:
        """Coverage of each block of a mask of the grid's part (the area-weighted silhouette)."""
        f = self.factor
        if f == 1:
            return mask.astype(np.float32)
        h, w = mask.shape
        hh, ww = -(-h // f), -(-w // f)
        pad = np.zeros((hh * f, ww * f), np.float32)
        pad[:h, :w] = mask
        return pad.reshape(hh, f, ww, f).mean(axis=(1, 3))

    def up(self, img: np.ndarray) -> np.ndarray:
        """Bilinear resampling of a working frame to the grid's part (pixel centres aligned)."""
        if self.factor == 1:
            return img
        out = img
        for axis, n in enumerate(self.shape):
            src = np.clip((np.arange(n) + 0.5) / self.factor - 0.5, 0, img.shape[axis] - 1)
            i0 = np.floor(src).astype(np.intp)
            i1 = np.minimum(i0 + 1, img.shape[axis] - 1)
            f = (src - i0).astype(np.float32)
            a, b = np.take(out, i0, axis=axis), np.take(out, i1, axis=axis)
            f = f[:, None] if axis == 0 else f[None, :]
            out = a + (b - a) * f
        return out

    def flows_to_canvas(self, flows: Flows) -> Flows:
        """The flows with cluster means in canvas pixels instead of working pixels."""
        shift = (self.factor - 1) / 2 + np.asarray(self.origin, np.float64)
        return replace(
            flows,
            source_means=flows.source_means * self.factor + shift,
            target_means=flows.target_means * self.factor + shift,
        )


def work_grid(source: np.ndarray, target: np.ndarray, clusters: int, blur: float) -> WorkGrid:
    """The working grid of a morph of two canvas masks into `clusters` clusters.

    Everything is computed on the shapes' box: a title is often a small part of its
    canvas. Mass moves along straight lines between the shapes, so it stays in their
    joint box; the margin covers the blend's blur (4 sigma, `blur` in cluster spacings)
    and the edge smoothing. The box starts on a multiple of the grid's factor, so its
    blocks are the whole canvas's blocks.
    """
    spacing = float(np.sqrt(min(source.sum(), target.sum()) / clusters))
    factor = max(1, round(spacing / WORK_SPACING))
    rows, cols = box_around([source, target], 4 * blur * spacing + 3 * factor + 2, factor)
    return WorkGrid(
        factor, (rows.stop - rows.start, cols.stop - cols.start), spacing, (rows.start, cols.start)
    )


def points(coverage: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixel centres (y, x) with non-zero coverage, and that coverage."""
    ys, xs = np.nonzero(coverage)
    return np.stack([ys, xs], axis=1).astype(np.float64), coverage[ys, xs].astype(np.float64)
