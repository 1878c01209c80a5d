"""Drawn silhouettes of the test set's wider classes: a hand and a fist, stick figures,
a bare tree and a cloud, a spinner of dots and a ring (coordinates are canvas units)."""

from __future__ import annotations

import numpy as np

from .samples import Size, _grid, _in_capsule, _in_disk, _in_ellipse, _limb


def hand(size: Size) -> np.ndarray:
    """An open hand: palm, four fingers, a thumb and the wrist."""
    y, x = _grid(size)
    out = _in_ellipse(y, x, (0.62, 0.5), 0.17, 0.15)
    for ty, tx in ((0.18, 0.36), (0.12, 0.46), (0.13, 0.56), (0.2, 0.65)):
        out |= _in_capsule(y, x, (0.55, 0.37 + (tx - 0.36) * 0.9), (ty, tx), 0.032)
    out |= _limb(y, x, [(0.7, 0.62), (0.6, 0.76), (0.5, 0.82)], 0.035)
    out |= _in_capsule(y, x, (0.75, 0.5), (0.98, 0.5), 0.1)
    return out


def fist(size: Size) -> np.ndarray:
    """A fist: a ball with knuckles, the thumb across it and the wrist."""
    y, x = _grid(size)
    out = _in_ellipse(y, x, (0.55, 0.5), 0.2, 0.18)
    for tx in (0.38, 0.46, 0.54, 0.62):
        out |= _in_disk(y, x, (0.36, tx), 0.05)
    out |= _in_capsule(y, x, (0.6, 0.66), (0.5, 0.45), 0.045)
    out |= _in_capsule(y, x, (0.75, 0.5), (0.98, 0.5), 0.1)
    return out


def stick_figure(size: Size, pose: str = "A") -> np.ndarray:
    """A stick figure with limbs 2.4 % of the canvas thick, in pose "A" or "B" (a step)."""
    y, x = _grid(size)
    r = 0.012
    out = _in_disk(y, x, (0.14, 0.5), 0.06)
    out |= _in_capsule(y, x, (0.2, 0.5), (0.55, 0.5), r)
    if pose == "A":
        arms = [[(0.28, 0.5), (0.4, 0.42), (0.5, 0.36)], [(0.28, 0.5), (0.4, 0.58), (0.46, 0.66)]]
        legs = [[(0.55, 0.5), (0.72, 0.42), (0.9, 0.36)], [(0.55, 0.5), (0.72, 0.56), (0.9, 0.62)]]
    else:
        arms = [[(0.28, 0.5), (0.4, 0.56), (0.5, 0.62)], [(0.28, 0.5), (0.38, 0.42), (0.32, 0.36)]]
        legs = [
            [(0.55, 0.5), (0.7, 0.58), (0.9, 0.56)],
            [(0.55, 0.5), (0.7, 0.5), (0.76, 0.38), (0.9, 0.4)],
        ]
    for limb in arms + legs:
        out |= _limb(y, x, limb, r)
    return out


def tree(size: Size) -> np.ndarray:
    """A bare tree: a trunk, three branches and three twigs."""
    y, x = _grid(size)
    out = _in_capsule(y, x, (0.95, 0.5), (0.45, 0.5), 0.035)
    out |= _limb(y, x, [(0.6, 0.5), (0.4, 0.34), (0.25, 0.26)], 0.018)
    out |= _limb(y, x, [(0.55, 0.5), (0.35, 0.64), (0.2, 0.72)], 0.018)
    out |= _limb(y, x, [(0.45, 0.5), (0.22, 0.48), (0.08, 0.52)], 0.02)
    out |= _limb(y, x, [(0.4, 0.34), (0.3, 0.4)], 0.01)
    out |= _limb(y, x, [(0.35, 0.64), (0.22, 0.58)], 0.01)
    out |= _limb(y, x, [(0.3, 0.49), (0.2, 0.38)], 0.01)
    return out


def cloud(size: Size) -> np.ndarray:
    """A cloud: four puffs on a flat base."""
    y, x = _grid(size)
    out = _in_ellipse(y, x, (0.62, 0.55), 0.08, 0.3)
    for centre, r in (((0.55, 0.3), 0.13), ((0.42, 0.45), 0.18), ((0.45, 0.65), 0.15)):
        out |= _in_disk(y, x, centre, r)
    return out | _in_disk(y, x, (0.58, 0.78), 0.11)


def spinner(size: Size) -> np.ndarray:
    """Eight dots of growing size on a circle (8 pieces)."""
    y, x = _grid(size)
    out = np.zeros(np.broadcast_shapes(y.shape, x.shape), bool)
    for k in range(8):
        a = 2 * np.pi * k / 8
        out |= _in_disk(y, x, (0.5 + 0.3 * np.sin(a), 0.5 + 0.3 * np.cos(a)), 0.035 + 0.006 * k)
    return out


def ring(size: Size) -> np.ndarray:
    """A thin ring (one piece, one hole)."""
    y, x = _grid(size)
    return _in_disk(y, x, (0.5, 0.5), 0.34) & ~_in_disk(y, x, (0.5, 0.5), 0.26)
