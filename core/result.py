"""Result types shared by every morph in the package."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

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


class MorphResult:
    """A morph sequence and its intermediate stages, one entry per transition value.

    frames: float32 (T, H, W) in [0, 1], the final dithered frames.
    binary: bool (T, H, W), the denoised labelling (equal to frames >= 0.5).
    blend: float32 (T, H, W), I_blend before the graph cut (made on first access).
    alphas: float64 (T,), the transition value of each frame (its area follows it).
    times: float64 (T,), how far along the flows each frame's clusters are (= alphas
        with pacing="linear").
    flows: the EMD result. timings: seconds per stage.
    """

    def __init__(
        self,
        frames: np.ndarray,
        binary: np.ndarray,
        blend: np.ndarray | Callable[[], np.ndarray],
        alphas: np.ndarray,
        flows: Flows | None = None,
        timings: dict[str, float] | None = None,
        times: np.ndarray | None = None,
    ) -> None:
        self.frames = frames
        self.binary = binary
        self._blend = blend
        self.alphas = alphas
        self.flows = flows
        self.timings = timings or {}
        self.times = alphas if times is None else times

    @property
    def blend(self) -> np.ndarray:
        """I_blend at canvas resolution; computed once, when first asked for."""
        if callable(self._blend):
            self._blend = self._blend()
        return self._blend

    def __len__(self) -> int:
        return len(self.alphas)
