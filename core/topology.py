"""Pieces, holes, the pop-up reach and the speck size: what the morph and its metrics count.

A *piece* is an 8-connected component of a mask. A *hole* is a 4-connected component of
its background that does not reach the canvas border (the dual connectivity, so that a
diagonal gap between two pieces is not a hole). A piece *pops up* when it does not touch
the previous frame grown by the pop-up reach; a piece or hole is a *speck* while it is
smaller than a fraction of the two end shapes' mean area. The pipeline removes what the
metrics count with these very definitions.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

EIGHT = np.ones((3, 3), bool)
FOUR = ndimage.generate_binary_structure(2, 1)
# The pop-up reach, as a fraction of the canvas's long side: about 8 pixels at 1024.
POPUP_REACH = 1 / 128
# Pieces and holes below this fraction of the mean end area are specks and pinholes.
SPECK_FRACTION = 0.005


def tube(structure: np.ndarray) -> np.ndarray:
    """A (t, y, x) structure: `structure` within a frame, the same pixel across frames."""
    out = np.zeros((3, 3, 3), bool)
    out[1] = structure
    out[0, 1, 1] = out[2, 1, 1] = True
    return out


def pieces(mask: np.ndarray) -> tuple[np.ndarray, int]:
    """The 8-connected pieces of one mask: (labels 1..n, n)."""
    return ndimage.label(mask, EIGHT)


def piece_sizes(mask: np.ndarray) -> np.ndarray:
    """Pixel counts of the pieces of one mask."""
    labels, n = pieces(mask)
    return np.bincount(labels.ravel(), minlength=n + 1)[1:]


def _hole_labels(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Background labels (4-connected) and, per label, whether it is a hole."""
    labels, n = ndimage.label(~np.asarray(mask, bool), FOUR)
    hole = np.ones(n + 1, bool)
    if n:
        for edge in (labels[0], labels[-1], labels[:, 0], labels[:, -1]):
            hole[edge] = False
    hole[0] = False
    return labels, hole


def holes(mask: np.ndarray) -> np.ndarray:
    """The holes of one mask, as a mask: background not 4-connected to the canvas border."""
    labels, hole = _hole_labels(mask)
    return hole[labels]


def hole_sizes(mask: np.ndarray) -> np.ndarray:
    """Pixel counts of the holes of one mask."""
    labels, hole = _hole_labels(mask)
    sizes = np.bincount(labels.ravel(), minlength=len(hole))
    return sizes[hole]


def half_width(mask: np.ndarray, structure: np.ndarray = EIGHT) -> float:
    """About half a stroke's width: area over the outline's length (w L / 2 L), the
    outline being the pixels an erosion by `structure` removes."""
    edge = mask & ~ndimage.binary_erosion(mask, structure)
    return float(mask.sum()) / max(1, int(edge.sum()))


def popup_radius(length: float, factor: int = 1) -> int:
    """The pop-up reach in pixels of a grid `factor` times coarser than a canvas `length` long."""
    return max(1, int(np.ceil(POPUP_REACH * length / factor)))


def near(mask: np.ndarray, radius: int) -> np.ndarray:
    """The mask grown by `radius` pixels (a diamond: steps to the 4 neighbours)."""
    return ndimage.binary_dilation(mask, ndimage.iterate_structure(FOUR, max(1, radius)))


def speck_size(source: np.ndarray, target: np.ndarray, fraction: float = SPECK_FRACTION) -> float:
    """Pixel count below which a piece or hole is a speck: `fraction` of the mean end area."""
    return fraction * 0.5 * (int(np.count_nonzero(source)) + int(np.count_nonzero(target)))
