"""Checks that every baked morph in a scene still has its frames on disk.

A .blend copied to a render farm without its `emm/` folder renders the morphs as
nothing; this says so before rendering, in the render's log, and in the panels.
"""

from __future__ import annotations

import sys
from pathlib import Path

import bpy
from bpy.app.handlers import persistent

from . import compat
from .folders import missing_frames
from .pngio import frame_name


def object_problem(obj: bpy.types.Object) -> str | None:
    """What is missing of a 3D-viewport morph's frames, or None."""
    pg = obj.emm
    if not pg.is_result or not pg.folder:
        return None
    # The baked length: Length on the panel may have been edited since without a re-bake.
    names = [frame_name(i) for i in range(pg.keyed_length)]
    return missing_frames(Path(bpy.path.abspath(pg.folder)), names)


def strip_problem(strip) -> str | None:
    """What is missing of a sequencer morph strip's frames, or None."""
    pg = getattr(strip, "emm", None)
    if pg is None or not pg.is_result or strip.type != "IMAGE":
        return None
    names = [e.filename for e in strip.elements]
    return missing_frames(Path(bpy.path.abspath(strip.directory)), names)


def scene_problems(scene: bpy.types.Scene) -> list[str]:
    """One sentence per baked morph of the scene whose frames are not all on disk."""
    out = []
    for obj in scene.objects:
        problem = object_problem(obj)
        if problem:
            out.append(
                f"the morph {obj.name!r}: {problem}; copy the frames along with the .blend, "
                f"or re-bake it (Morph panel > Re-bake, or -c emm rebake --result {obj.name})"
            )
    for strip in compat.all_strips(scene):
        problem = strip_problem(strip)
        if problem:
            out.append(
                f"the morph strip {strip.name!r}: {problem}; copy the frames along with "
                f"the .blend, or re-bake it (-c emm sequencer --rebake {strip.name})"
            )
    return out


@persistent
def warn_before_render(scene: bpy.types.Scene, *_args) -> None:
    """Print, before a render starts, every morph whose frames are missing."""
    for problem in scene_problems(scene):
        print(f"Earth Mover's Morphing: {problem}", file=sys.stderr, flush=True)


def register() -> None:
    """Install the pre-render check."""
    if warn_before_render not in bpy.app.handlers.render_init:
        bpy.app.handlers.render_init.append(warn_before_render)


def unregister() -> None:
    """Remove the pre-render check."""
    if warn_before_render in bpy.app.handlers.render_init:
        bpy.app.handlers.render_init.remove(warn_before_render)
