"""Result types shared by every morph in the package."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Protocol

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


class FrameSource(Protocol):
    """Frames made one at a time: len(), shape (H, W), frame(i) and blend(i)."""

    shape: tuple[int, int]

    def __len__(self) -> int: ...

    def frame(self, i: int) -> np.ndarray: ...

    def blend(self, i: int) -> np.ndarray: ...


def available_memory() -> int | None:
    """Bytes of memory a new array can take without swapping (None: not known here)."""
    # MemAvailable counts the page cache the kernel can drop; free pages alone do not.
    try:
        with open("/proc/meminfo") as info:
            for line in info:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:  # elsewhere (macOS, BSD) at least the installed memory
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None  # Windows: not checked


def _stack(
    count: int, shape: tuple[int, int], make: Callable[[int], np.ndarray], dtype: type
) -> np.ndarray:
    """The (count, H, W) stack of make(0), make(1), ... filled in place (no list of frames).

    Refused (MemoryError) when it would not fit in the memory there is: the operating
    system hands out the array at once and kills the process (a Blender session with it)
    only once the frames fill it.
    """
    need = count * shape[0] * shape[1] * np.dtype(dtype).itemsize
    room = available_memory()
    if room is not None and need > room:
        raise MemoryError(
            f"the {count} frames of {shape[1]} x {shape[0]} would take {need / 2**30:.1f} GiB "
            f"and {room / 2**30:.1f} GiB are free: make them one at a time with "
            "frame(i) or by iterating the result (for frame in result: ...)"
        )
    out = np.empty((count, *shape), dtype)
    for i in range(count):
        out[i] = make(i)
    return out


class MorphResult:
    """A morph sequence and its intermediate stages, one entry per transition value.

    frame(i): frame i, float32 (H, W) in [0, 1], made when asked for (and not kept):
        write long or large sequences frame by frame with it.
    frames: float32 (T, H, W) in [0, 1], the final dithered frames. Where the morph
        makes frames on demand, the whole stack is built on first access and kept.
    binary: bool (T, H, W), the denoised labelling (equal to frames >= 0.5), built on
        first access like `frames`.
    blend: float32 (T, H, W), I_blend before the graph cut (made on first access).
    alphas: float64 (T,), the transition value of each frame (its area follows it).
    times: float64 (T,), how far along the flows each frame's clusters are (= alphas
        with pacing="linear").
    flows: the EMD result. timings: seconds per stage. shape: (H, W) of a frame.
    groups: how `core.morph` paired the parts, [(source ids, target ids), ...].

    Iterating gives the frames one at a time (as `frame(i)`), np.asarray(result) is
    `frames`, and a result pickles with its frames and blend stacks built.
    """

    def __init__(
        self,
        frames: np.ndarray | FrameSource,
        binary: np.ndarray | None,
        blend: np.ndarray | Callable[[], np.ndarray] | None,
        alphas: np.ndarray,
        flows: Flows | None = None,
        timings: dict[str, float] | None = None,
        times: np.ndarray | None = None,
    ) -> None:
        self._source = None if isinstance(frames, np.ndarray) else frames
        self._frames = frames if self._source is None else None
        self._binary = binary
        self._blend = blend
        self.alphas = alphas
        self.flows = flows
        self.timings = timings or {}
        self.times = alphas if times is None else times
        # How core.morph paired the parts: [(source ids, target ids), ...] (None: not paired).
        self.groups: list[tuple[tuple[int, ...], tuple[int, ...]]] | None = None

    @property
    def shape(self) -> tuple[int, int]:
        """(H, W) of every frame."""
        return self._frames.shape[1:] if self._frames is not None else self._source.shape

    def _index(self, i: int) -> int:
        # int(1.5) would quietly give frame 1.
        if isinstance(i, bool) or not isinstance(i, int | np.integer):
            raise TypeError(f"a frame index must be an int, got {type(i).__name__} {i!r}")
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"frame {i} of a {n}-frame morph: use 0 to {n - 1}")
        return i % n

    def frame(self, i: int) -> np.ndarray:
        """Frame i as float32 (H, W) in [0, 1] (inside where >= 0.5)."""
        i = self._index(i)
        if self._frames is not None:
            return self._frames[i]
        return self._source.frame(i)

    def blend_frame(self, i: int) -> np.ndarray:
        """I_blend of frame i as float32 (H, W), made when asked for (like `frame`)."""
        i = self._index(i)
        if self._source is None or self._blend is not None:
            return self.blend[i]
        return self._source.blend(i)

    @property
    def frames(self) -> np.ndarray:
        """Every frame, float32 (T, H, W); built on first access where made on demand."""
        if self._frames is None:
            self._frames = _stack(len(self), self.shape, self._source.frame, np.float32)
        return self._frames

    @property
    def binary(self) -> np.ndarray:
        """The labelling, bool (T, H, W) (= frames >= 0.5); built on first access."""
        if self._binary is None:
            if self._frames is not None:
                self._binary = self._frames >= 0.5
            else:
                self._binary = _stack(len(self), self.shape, lambda i: self.frame(i) >= 0.5, bool)
        return self._binary

    @property
    def blend(self) -> np.ndarray:
        """I_blend at canvas resolution; computed once, when first asked for."""
        if self._blend is None:
            self._blend = _stack(len(self), self.shape, self._source.blend, np.float32)
        elif callable(self._blend):
            self._blend = self._blend()
        return self._blend

    def __len__(self) -> int:
        return len(self.alphas)

    def __iter__(self) -> Iterator[np.ndarray]:
        """The frames in order, each made when reached (as `frame(i)`)."""
        return (self.frame(i) for i in range(len(self)))

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        """np.asarray(result) is `frames` (not a 0-d object array)."""
        return self.frames if dtype is None else self.frames.astype(dtype)

    def __repr__(self) -> str:
        h, w = self.shape
        groups = "" if self.groups is None else f", {len(self.groups)} groups"
        return f"<MorphResult: {len(self)} frames of {w}x{h}{groups}>"

    def __getstate__(self) -> dict:
        """Pickled with its stacks built: frames made on demand come from closures."""
        state = self.__dict__.copy()
        state.update(_frames=self.frames, _blend=self.blend, _source=None)
        return state
