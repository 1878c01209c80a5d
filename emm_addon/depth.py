"""A result's way from the source's plane to the target's when the two are parallel but
apart (a title nearer the camera than the other).

The frames are drawn in the source's plane, with the target projected into it along the
normal; seen through a perspective camera, a target nearer or farther than the source
would then jump in size and place at the last frame. So the result moves along the
normal with the morph, by the frame's share of the way (its alpha): the first frame lies
where the source is, the last where the target is, and both match exactly.
"""

from __future__ import annotations

import bpy
import numpy as np

from . import compat

PATH = "location"


def key_depth(result: bpy.types.Object, start: int, alphas: np.ndarray, offset: np.ndarray) -> None:
    """Key `result`'s location from where it stands to `offset` (world) further, by
    `alphas` over the frames from `start`; no keys (and none left) when `offset` is zero."""
    compat.remove_fcurves(result, {PATH})
    if not np.any(offset):
        return
    base = result.location.copy()
    for i, alpha in enumerate(alphas):
        result.location = [float(b + alpha * o) for b, o in zip(base, offset, strict=True)]
        result.keyframe_insert(PATH, frame=start + i)
    result.location = base
    for fc in compat.action_fcurves(result):
        if fc.data_path == PATH:
            for kp in fc.keyframe_points:
                # One frame image per frame: the plane steps with it, and holds between.
                kp.interpolation = "CONSTANT"
            fc.update()
