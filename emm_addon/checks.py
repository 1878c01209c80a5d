"""Checks that every baked morph in a scene still has its frames on disk.

A .blend copied to a render farm without its `emm/` folder renders each morph's plane
in Blender's missing-texture colour (an opaque magenta box over the transition); this
says which morph lacks what, and how to re-bake it, before rendering, in the render's
log, and in the panels.

The disk is read when a file is loaded, before a render, after each bake or removal and
every few seconds from a timer, never from a panel's draw(): panels read the last
findings (``last_problem``).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import bpy
from bpy.app.handlers import persistent

from . import compat, handlers, plane
from .folders import is_temp, missing_frames
from .pngio import frame_name, png_size
from .transition import library_of


def object_problem(obj: bpy.types.Object) -> str | None:
    """What is missing of a 3D-viewport morph's frames, or None."""
    pg = obj.emm
    if not pg.is_result or not pg.folder:
        return None
    # The baked length: Length on the panel may have been edited since without a re-bake.
    names = [frame_name(i) for i in range(pg.keyed_length)]
    folder, library = _shown_folder(obj)
    # A result linked from another .blend reads its frames relative to that file.
    return missing_frames(Path(bpy.path.abspath(folder, library=library)), names)


def _shown_folder(obj: bpy.types.Object) -> tuple[str, object]:
    """Where the plane's renders read its frames: its image's folder, and the library its
    relative path starts from (None: this file). Save As into another folder (or Append
    into another file) remaps the image's relative path, not the folder the result
    recorded when it was baked."""
    node = plane.texture_node(obj)
    image = node.image if node is not None else None
    if image is not None and image.filepath and image.source == "SEQUENCE":
        return os.path.dirname(image.filepath), image.library
    return obj.emm.folder, obj.library


# A render this much larger than the one a Resolution: Render morph was baked for shows
# its frames visibly magnified (soft edges).
SOFT_RATIO = 1.2


def resolution_problem(obj: bpy.types.Object, scene: bpy.types.Scene) -> str | None:
    """A Resolution: Render morph's frames now smaller than the render needs, or None."""
    pg = obj.emm
    if not pg.is_result or not pg.folder or getattr(pg, "resolution_mode", "") != "RENDER":
        return None
    folder, library = _shown_folder(obj)
    size = png_size(Path(bpy.path.abspath(folder, library=library)) / frame_name(0))
    if size is None:
        return None
    r = scene.render
    side = round(max(r.resolution_x, r.resolution_y) * r.resolution_percentage / 100)
    if side <= SOFT_RATIO * max(size):
        return None
    return (
        f"its frames were baked for a render {max(size)} pixels wide, and the render is "
        f"{side} now (Output Properties > Format), so their edges will be soft"
    )


def strip_size_problem(strip, scene: bpy.types.Scene) -> str | None:
    """A sequencer morph baked for another render size than the scene's, or None."""
    pg = getattr(strip, "emm", None)
    if pg is None or not pg.is_result:
        return None
    baked, now = tuple(pg.size), (scene.render.resolution_x, scene.render.resolution_y)
    if baked == now:
        return None
    return (
        f"it was baked for a {baked[0]}x{baked[1]} render, and the render is {now[0]}x{now[1]} now"
    )


def strip_problem(strip) -> str | None:
    """What is missing of a sequencer morph strip's frames, or None."""
    pg = getattr(strip, "emm", None)
    if pg is None or not pg.is_result or strip.type != "IMAGE":
        return None
    names = [e.filename for e in strip.elements]
    return missing_frames(Path(bpy.path.abspath(strip.directory)), names)


def in_temp(folder: str) -> str | None:
    """Why frames in `folder` are at risk once the file is saved (a temporary folder the
    bake used while it was not), or None. Reads no disk: panels may ask."""
    if not folder or not bpy.data.filepath or not is_temp(Path(bpy.path.abspath(folder))):
        return None
    return (
        f"its frames are in the temporary folder {bpy.path.abspath(folder)!r} (it was "
        f"baked before the file was saved), which the system may empty and another "
        f"machine does not have"
    )


def strip_moved(strip) -> str | None:
    """Where a morph strip was moved or trimmed off the frames it was made for, or None.

    Its inputs' opacity keys hand over to it at those frames: moved, it shows blank
    frames on one side and plays over its second input on the other.
    """
    pg = getattr(strip, "emm", None)
    if pg is None or not pg.is_result or pg.end <= pg.start:
        return None
    now = strip.frame_final_start, strip.frame_final_end
    if now == (pg.start, pg.end):
        return None
    return (
        f"it was moved or trimmed to frames {now[0]} to {now[1] - 1}, but was made for "
        f"{pg.start} to {pg.end - 1}, where its inputs hand over to it"
    )


# The last findings: ('object' | 'strip', name) -> what is missing (None: all there).
_found: dict[tuple[str, str], str | None] = {}
REFRESH_SECONDS = 5.0


def last_problem(kind: str, name: str) -> str | None:
    """What the last check found missing for the morph `name` ('object' or 'strip')."""
    return _found.get((kind, name))


def scene_problems(scene: bpy.types.Scene) -> list[str]:
    """One sentence per baked morph of the scene whose frames are not all on disk."""
    out = []
    for obj in scene.objects:
        problem = object_problem(obj)
        _found[("object", obj.name)] = problem
        if problem:
            out.append(
                f"the morph {obj.name!r}: {problem}; copy the frames along with the .blend, "
                f"or re-bake it (Morph panel > Re-bake, or -c emm rebake --result {obj.name})"
            )
        elif obj.emm.is_result and (temp := in_temp(obj.emm.folder)):
            out.append(
                f"the morph {obj.name!r}: {temp}; re-bake it to keep them beside the .blend "
                f"(Morph panel > Re-bake, or -c emm rebake --result {obj.name})"
            )
        if not problem and (soft := resolution_problem(obj, scene)):
            owner = library_of(obj)
            if owner is not None:
                # A linked result is re-baked in its own file, for this render's size.
                redo = f"re-bake it in {owner.filepath} at this render's size"
            else:
                redo = (
                    f"re-bake it for this render (Morph panel > Re-bake, or "
                    f"-c emm rebake --result {obj.name})"
                )
            out.append(f"the morph {obj.name!r}: {soft}; {redo}")
    for strip in compat.all_strips(scene):
        problem = strip_problem(strip)
        _found[("strip", strip.name)] = problem
        if problem:
            out.append(
                f"the morph strip {strip.name!r}: {problem}; copy the frames along with "
                f"the .blend, or re-bake it (-c emm sequencer --rebake {strip.name})"
            )
        pg = getattr(strip, "emm", None)
        temp = None if problem or pg is None or not pg.is_result else in_temp(pg.folder)
        if temp:
            out.append(
                f"the morph strip {strip.name!r}: {temp}; re-bake it to keep them beside "
                f"the .blend (-c emm sequencer --rebake {strip.name})"
            )
        size = strip_size_problem(strip, scene) if not problem else None
        if size:
            out.append(
                f"the morph strip {strip.name!r}: {size}; re-bake it for this render "
                f"(-c emm sequencer --rebake {strip.name})"
            )
        moved = strip_moved(strip)
        if moved:
            out.append(
                f"the morph strip {strip.name!r}: {moved}; move it back, or re-bake it "
                f"to put it there again (-c emm sequencer --rebake {strip.name})"
            )
    return out


def remap_problem(scene: bpy.types.Scene) -> str | None:
    """Why the scene's morph planes render wrong frames under its time remapping, or None."""
    r = scene.render
    if r.frame_map_old == r.frame_map_new:
        return None
    morphs = [
        s.name for s in compat.all_strips(scene) if getattr(s, "emm", None) and s.emm.is_result
    ]
    if morphs:
        return (
            f"Time Remapping ({r.frame_map_old} -> {r.frame_map_new}) is on: the keys that "
            f"hide the inputs of the morph strip {morphs[0]!r} act at the remapped time, off "
            f"the strips' own frames, so both show; set Old and New to the same value"
        )
    if r.engine != "CYCLES":
        return None
    planes = [o.name for o in scene.objects if o.emm.is_result and o.emm.folder]
    if not planes:
        return None
    # Cycles reads image sequences at the unmapped frame, while the keys (the plane's
    # and the titles' visibility) follow the remapped time, as EEVEE and Workbench do.
    return (
        f"Time Remapping ({r.frame_map_old} -> {r.frame_map_new}) is on, and Cycles "
        f"shows the frames of the morph {planes[0]!r} at the unmapped frame, out of step "
        f"with its keys; render with EEVEE or Workbench, set Old and New to the same "
        f"value, or bake with Output: Geometry"
    )


def moved_problems(scene: bpy.types.Scene) -> list[str]:
    """One sentence per morph plane whose visibility keys were moved off its frames (the
    Dope Sheet retimes keys, not the image sequence, which then shows the wrong frames)."""
    out = []
    for obj in scene.objects:
        pg = obj.emm
        if not pg.is_result or not pg.folder:
            continue
        curve = next((f for f in compat.action_fcurves(obj) if f.data_path == "hide_render"), None)
        shown = [kp.co[0] for kp in curve.keyframe_points if kp.co[1] < 0.5] if curve else []
        if shown and round(min(shown)) != pg.keyed_start:
            out.append(
                f"the keys of the morph {obj.name!r} were moved (it shows from frame "
                f"{round(min(shown))}), but its frames are for frames {pg.keyed_start} to "
                f"{pg.keyed_start + pg.keyed_length - 1}, so it shows the wrong ones; move the "
                f"keys back, or set its Start to {round(min(shown))}, delete its titles' "
                f"moved visibility keys and re-bake it"
            )
    return out


def _rendered_collections(scene: bpy.types.Scene) -> set:
    """The scene's collections whose objects render: not disabled in renders (the camera
    icon), nor only under collections that are."""
    out: set = set()
    todo = [scene.collection]
    while todo:
        for child in todo.pop().children:
            if not child.hide_render and child not in out:
                out.add(child)
                todo.append(child)
    return out


def hidden_problem(
    scene: bpy.types.Scene, obj: bpy.types.Object, rendered: set | None = None
) -> str | None:
    """Why a morph's plane never renders in `scene` (all its collections are disabled in
    renders, as a collection the titles share may be), or None. rendered: the scene's
    `_rendered_collections`, when the caller checks several morphs."""
    homes = obj.users_collection
    if scene.collection in homes or not homes:
        return None
    rendered = _rendered_collections(scene) if rendered is None else rendered
    if any(c in rendered for c in homes):
        return None
    # The outermost collection disabled in renders above the morph's (depth first).
    off = next(
        (
            c
            for c in scene.collection.children_recursive
            if c.hide_render and (c in homes or any(h in c.children_recursive for h in homes))
        ),
        homes[0],
    )
    return (
        f"the morph {obj.name!r} does not render: its collection {off.name!r} is disabled "
        f"in renders (the camera icon in the Outliner); enable it there, or move the "
        f"morph's collection {homes[0].name!r} out of it"
    )


def hidden_problems(scene: bpy.types.Scene) -> list[str]:
    """One sentence per morph of the scene that no render of it shows (see hidden_problem)."""
    rendered = _rendered_collections(scene)
    found = (hidden_problem(scene, o, rendered) for o in scene.objects if o.emm.is_result)
    return [p for p in found if p]


@persistent
def warn_before_render(scene: bpy.types.Scene, *_args) -> None:
    """Print, before a render starts, every morph whose frames are missing or out of step."""
    remap = remap_problem(scene)
    found = scene_problems(scene) + moved_problems(scene) + hidden_problems(scene)
    for problem in found + ([remap] if remap else []):
        print(f"Earth Mover's Morphing: {problem}", file=sys.stderr, flush=True)


def refresh_all() -> None:
    """Check every scene's morphs again (the findings are what the panels show)."""
    _found.clear()
    for scene in bpy.data.scenes:
        scene_problems(scene)


@persistent
def _on_load(*_args) -> None:
    refresh_all()


def _tick() -> float:
    refresh_all()
    return REFRESH_SECONDS


HANDLERS = (("render_init", warn_before_render), ("load_post", _on_load))


def register() -> None:
    """Install the pre-render and on-load checks, and the timer that repeats them."""
    handlers.add(HANDLERS)
    if not bpy.app.background and not bpy.app.timers.is_registered(_tick):
        bpy.app.timers.register(_tick, first_interval=REFRESH_SECONDS, persistent=True)


def unregister() -> None:
    """Remove the checks and the timer."""
    if bpy.app.timers.is_registered(_tick):
        bpy.app.timers.unregister(_tick)
    handlers.remove(HANDLERS)
