"""Drawn silhouettes of the test set's wider classes: a hand and a fist, stick figures,
a bare tree and a cloud, a spinner of dots and a ring; and of the outside review set
(`tools.review`): a bird standing and flying, a person waving, a bicycle and glasses
(coordinates are canvas units)."""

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


def bird(size: Size, pose: str = "stand") -> np.ndarray:
    """A bird: body, head, beak and tail, on two thin legs ("stand") or with wings up and
    its legs tucked ("fly")."""
    y, x = _grid(size)
    out = _in_ellipse(y, x, (0.48, 0.5), 0.1, 0.17, angle=-0.2)
    out |= _in_disk(y, x, (0.33, 0.66), 0.06)
    out |= _limb(y, x, [(0.32, 0.72), (0.34, 0.79)], 0.012)
    out |= _limb(y, x, [(0.52, 0.36), (0.58, 0.22)], 0.03)
    if pose == "stand":
        for x0, x1 in ((0.47, 0.44), (0.54, 0.57)):
            out |= _limb(y, x, [(0.56, x0), (0.72, (x0 + x1) / 2), (0.86, x1)], 0.007)
            out |= _limb(y, x, [(0.86, x1), (0.87, x1 + 0.05)], 0.007)
    else:
        out |= _limb(y, x, [(0.44, 0.5), (0.28, 0.42), (0.14, 0.3)], 0.025)
        out |= _limb(y, x, [(0.46, 0.55), (0.3, 0.5), (0.18, 0.44)], 0.018)
        out |= _limb(y, x, [(0.56, 0.48), (0.62, 0.38), (0.63, 0.32)], 0.007)
    return out


def person(size: Size, pose: str = "wave") -> np.ndarray:
    """A standing person, the right arm raised with its hand ("wave") or down ("down")."""
    y, x = _grid(size)
    out = _in_disk(y, x, (0.15, 0.5), 0.065)
    out |= _in_ellipse(y, x, (0.4, 0.5), 0.16, 0.075)
    for x0, x1 in ((0.47, 0.43), (0.53, 0.57)):
        out |= _limb(y, x, [(0.54, x0), (0.72, (x0 + x1) / 2), (0.9, x1)], 0.022)
    out |= _limb(y, x, [(0.28, 0.44), (0.42, 0.38), (0.55, 0.36)], 0.018)
    if pose == "wave":
        out |= _limb(y, x, [(0.28, 0.56), (0.2, 0.68), (0.08, 0.74)], 0.018)
        out |= _in_disk(y, x, (0.06, 0.75), 0.028)
    else:
        out |= _limb(y, x, [(0.28, 0.56), (0.42, 0.62), (0.55, 0.64)], 0.018)
        out |= _in_disk(y, x, (0.57, 0.645), 0.025)
    return out


def dancer(size: Size, pose: str = "stand") -> np.ndarray:
    """A figure standing, arms down ("stand"), or kicking its right leg up to the side and
    raising its left arm over its head ("kick"): two limbs swung about hip and shoulder."""
    y, x = _grid(size)
    out = _in_disk(y, x, (0.16, 0.46), 0.055)
    out |= _in_ellipse(y, x, (0.38, 0.46), 0.15, 0.065, angle=0.05)
    out |= _limb(y, x, [(0.52, 0.44), (0.7, 0.42), (0.88, 0.41)], 0.02)  # left leg, kept
    out |= _limb(y, x, [(0.27, 0.51), (0.37, 0.58), (0.46, 0.62)], 0.016)  # right arm, kept
    if pose == "stand":
        out |= _limb(y, x, [(0.52, 0.49), (0.7, 0.5), (0.88, 0.52)], 0.02)
        out |= _limb(y, x, [(0.27, 0.41), (0.37, 0.34), (0.46, 0.3)], 0.016)
    else:
        out |= _limb(y, x, [(0.52, 0.49), (0.6, 0.64), (0.64, 0.82)], 0.02)
        out |= _limb(y, x, [(0.27, 0.41), (0.15, 0.35), (0.04, 0.33)], 0.016)
    return out


def _in_ring(y, x, centre, r: float, width: float) -> np.ndarray:
    return _in_disk(y, x, centre, r) & ~_in_disk(y, x, centre, r - width)


def bicycle(size: Size) -> np.ndarray:
    """Two thin wheels, a frame of thin bars, a saddle and handlebars."""
    y, x = _grid(size)
    out = _in_ring(y, x, (0.66, 0.25), 0.17, 0.02) | _in_ring(y, x, (0.66, 0.75), 0.17, 0.02)
    at = {
        "rear": (0.66, 0.25),
        "front": (0.66, 0.75),
        "crank": (0.66, 0.47),
        "seat": (0.38, 0.4),
        "head": (0.36, 0.68),
    }
    bars = (("rear", "crank"), ("rear", "seat"), ("crank", "seat"), ("seat", "head"),
            ("crank", "head"), ("head", "front"))  # fmt: skip
    for a, b in bars:
        out |= _in_capsule(y, x, at[a], at[b], 0.01)
    out |= _in_capsule(y, x, (0.34, 0.35), (0.34, 0.44), 0.016)
    return out | _limb(y, x, [(0.36, 0.68), (0.3, 0.66), (0.3, 0.6)], 0.01)


def glasses(size: Size) -> np.ndarray:
    """Spectacles: two thick rims, a thin bridge and two thin arms."""
    y, x = _grid(size)
    out = _in_ring(y, x, (0.55, 0.3), 0.15, 0.035) | _in_ring(y, x, (0.55, 0.7), 0.15, 0.035)
    out |= _limb(y, x, [(0.5, 0.44), (0.46, 0.5), (0.5, 0.56)], 0.012)
    out |= _limb(y, x, [(0.5, 0.15), (0.42, 0.06), (0.46, 0.02)], 0.01)
    return out | _limb(y, x, [(0.5, 0.85), (0.42, 0.94), (0.46, 0.98)], 0.01)
