"""Easing curves that turn the frame index into the morph's transition value alpha (no bpy)."""

from __future__ import annotations

import numpy as np

EASINGS = ("LINEAR", "EASE_IN", "EASE_OUT", "EASE_IN_OUT", "BEZIER")


def _cubic_bezier(t: np.ndarray, x1: float, y1: float, x2: float, y2: float) -> np.ndarray:
    """y(t) of the CSS-style cubic Bezier (0,0)-(x1,y1)-(x2,y2)-(1,1), solved for x = t."""
    s = t.copy()
    # Newton steps on x(s) = t; x is monotonic for 0 <= x1, x2 <= 1, so this converges.
    for _ in range(20):
        x = 3 * (1 - s) ** 2 * s * x1 + 3 * (1 - s) * s**2 * x2 + s**3
        dx = 3 * (1 - s) ** 2 * x1 + 6 * (1 - s) * s * (x2 - x1) + 3 * s**2 * (1 - x2)
        s = np.clip(s - (x - t) / np.maximum(dx, 1e-6), 0.0, 1.0)
    return 3 * (1 - s) ** 2 * s * y1 + 3 * (1 - s) * s**2 * y2 + s**3


def alphas(length: int, easing: str = "LINEAR") -> np.ndarray:
    """Transition values for `length` frames, from exactly 0 to exactly 1, shaped by `easing`."""
    if length < 2:
        raise ValueError(f"a transition needs at least 2 frames, got {length}")
    t = np.linspace(0.0, 1.0, length)
    if easing == "LINEAR":
        a = t
    elif easing == "EASE_IN":
        a = t * t
    elif easing == "EASE_OUT":
        a = 1.0 - (1.0 - t) ** 2
    elif easing == "EASE_IN_OUT":
        a = t * t * (3.0 - 2.0 * t)
    elif easing == "BEZIER":
        # The CSS "ease" curve: a quick start and a long soft landing, common for titles.
        a = _cubic_bezier(t, 0.25, 0.1, 0.25, 1.0)
    else:
        raise ValueError(f"unknown easing {easing!r}; expected one of {', '.join(EASINGS)}")
    a = np.clip(a, 0.0, 1.0)
    a[0], a[-1] = 0.0, 1.0
    return a
