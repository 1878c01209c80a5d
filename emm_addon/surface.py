"""A result's surface follows its titles': the Principled inputs go from the source's to
the target's, keyed frame by frame on the result's own material (plane or geometry)."""

from __future__ import annotations

import bpy
import numpy as np

from . import compat
from .geometry import BASE, NODE_CHOICES


def key_inputs(tree, shader, first: dict, last: dict, start: int, alphas: np.ndarray) -> list:
    """Set `shader`'s plain inputs to `first` and key, over the frames from `start`, those
    `last` has otherwise (by `alphas`); return the sockets `first` gives the title's
    colour (geometry.BASE), for the caller to feed."""
    sockets = {sock.identifier: sock for sock in shader.inputs}
    for prop in NODE_CHOICES:
        if prop in first:
            setattr(shader, prop, first[prop])
    base = []
    for ident, value in first.items():
        sock = sockets.get(ident)
        if sock is None or sock.is_linked:
            continue
        if value == BASE:
            base.append(sock)
            continue
        sock.default_value = value
        other = last.get(ident, value)
        if other == BASE:
            other = value
        a, b = np.atleast_1d(value), np.atleast_1d(other)
        if np.allclose(a, b):
            continue
        for i, alpha in enumerate(alphas):
            mix = (1 - alpha) * a + alpha * b
            sock.default_value = float(mix[0]) if np.ndim(value) == 0 else tuple(mix)
            sock.keyframe_insert("default_value", frame=start + i)
        sock.default_value = value
    for fc in compat.action_fcurves(tree):
        for kp in fc.keyframe_points:
            kp.interpolation = "CONSTANT"  # one frame image per frame: it steps with them
        fc.update()
    return base


def drop_keys(tree) -> None:
    """Remove the keys a bake gave a result's material (its action too, if unused)."""
    if tree is None:
        return
    anim = tree.animation_data
    action = anim.action if anim is not None else None
    tree.animation_data_clear()
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)
