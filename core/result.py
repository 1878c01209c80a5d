"""Result types shared by every morph in the package."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Flows:
    """The EMD between the two floating-bin histograms (lengths in pixels, (y, x) order)."""

    source_means: np.ndarray  # (Ns, 2) cluster means of the source
    target_means: np.ndarray  # (Nt, 2) cluster means of the target
    source_weights: np.ndarray  # (Ns,) membership mass, sums to 1
    target_weights: np.ndarray  # (Nt,) membership mass, sums to 1
    matrix: np.ndarray  # (Ns, Nt) optimal flows f_jk, sums to 1
    cost: np.ndarray  # (Ns, Nt) transport cost t_jk (canvas-normalised)

    @property
    def pairs(self) -> np.ndarray:
        """Indices (j, k) of the non-zero flows, shape (F, 2)."""
        return np.argwhere(self.matrix > 0)


@dataclass
class MorphResult:
    """A morph sequence and its intermediate stages, one entry per transition value."""

    frames: np.ndarray  # float32 (T, H, W) in [0, 1]: final, dithered
    binary: np.ndarray  # bool (T, H, W): graph-cut labelling
    blend: np.ndarray  # float32 (T, H, W): I_blend before the graph cut
    alphas: np.ndarray  # float64 (T,)
    flows: Flows | None = None
    timings: dict[str, float] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.alphas)
