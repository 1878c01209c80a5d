"""Threads widened into strokes: the dams the cut is given mid-way.

A dam across a counter's open mouth (`core.counters`) is drawn as a path about one
working pixel wide; left so, it reads as a crack or a hair in the letter (B -> e passed
through a B with a hairline in its bowl). Each is widened to the half-width of the
strokes it stands for, reached over RAMP frames at either end of the frames it stays in
place (a thread that touches one of the frame before continues it), so that it neither
pops in whole nor jumps whole from one side of a ring to the other.

Bridges that join torn strokes (`core.bridges`) stay necks: widened so, they walled in
holes against strokes nearby that flashed for a frame at 1024 px (Summer -> Fall).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

# Frames a thread takes to reach its full width, and to thin away again.
RAMP = 5
# Threads of consecutive frames this many pixels apart or closer are one thread.
TOUCH = 2


@dataclass(frozen=True)
class Thread:
    """One thread of a frame: its pixels as drawn, and the half-width it widens to."""

    mask: np.ndarray
    half: float
    keep_out: np.ndarray | None = None  # pixels it must not widen into (a counter)


def widened(threads: dict[int, list[Thread]]) -> dict[int, np.ndarray]:
    """Every frame's threads (frame index -> threads) widened, one mask per frame."""
    age = _lives(threads, sorted(threads), -1)
    left = _lives(threads, sorted(threads, reverse=True), 1)
    out = {}
    for j, items in threads.items():
        mask = np.zeros_like(items[0].mask)
        for i, t in enumerate(items):
            half = t.half * min(1.0, age[j][i] / RAMP, left[j][i] / RAMP)
            wide = ndimage.distance_transform_edt(~t.mask) <= half if half > 1.0 else t.mask
            mask |= wide if t.keep_out is None else wide & ~t.keep_out
        out[j] = mask
    return out


def _lives(threads: dict[int, list[Thread]], order: list[int], step: int) -> dict:
    """For each thread, the frames it has lived so far in `order` (itself included): one
    more than the longest-lived thread it touches in the frame `step` away, else 1."""
    lives: dict[int, list[int]] = {}
    for j in order:
        before = threads.get(j + step, []) if (j + step) in lives else []
        near = [ndimage.binary_dilation(t.mask, iterations=TOUCH) for t in before]
        lives[j] = [
            1
            + max((lives[j + step][p] for p, n in enumerate(near) if (n & t.mask).any()), default=0)
            for t in threads[j]
        ]
    return lives
