"""A transition between two objects in the 3D scene: check the inputs and plan the bake.

Nothing here changes the file: every check that can fail runs in ``plan()`` (and
``plan_rebake()``), so bad input leaves the scene and the disk untouched; ``plane.apply()``
builds the result afterwards.
"""

from __future__ import annotations

import contextlib
import math
import os
from dataclasses import dataclass, field, replace
from pathlib import Path

import bpy
import numpy as np

from . import (
    compat,
    curves,
    easing,
    folders,
    geometry,
    object_render,
    owner,
    parts,
    pngio,
    raster,
    visibility,
)
from .curves import FRAME_MARK
from .options import MAX_LENGTH, MAX_RESOLUTION, MIN_RESOLUTION
from .plane import COLLECTION_PREFIX, texture_node
from .pngio import frame_name
from .props import SHAPE_TYPES
from .runner import MorphJob
from .settings import Settings


class InputError(Exception):
    """Bad input: the message is one sentence for the user."""


@dataclass
class Plan:
    """Everything checked and computed before the bake changes anything."""

    source: bpy.types.Object
    target: bpy.types.Object
    settings: Settings
    name: str
    canvas: raster.Canvas
    job: MorphJob
    folder_path: str  # Blender path of the frames' folder ('//' relative when saved)
    warning: str = ""
    plane: bpy.types.Object | None = None  # the result a re-bake updates (or replaces)
    independent: bool = False  # a copy of another result that gets its own id and frames
    previous_folder: str = ""  # where the re-baked result's frames were (freed if unused)
    look: curves.Look | None = None  # the geometry output: the source's curve settings
    # World offset from the source's plane to the target's (parallel), along the normal.
    depth: np.ndarray | None = None
    # The titles' surfaces (geometry.surface_values) the plane takes on; None: its own.
    surface: tuple | None = None
    # How EEVEE renders the source (compat.render_method), which the plane's material takes.
    render_method: str = "DITHERED"
    # The source's render settings where it meets the morph (object_render.read).
    renders: dict = field(default_factory=dict)

    def check_alive(self) -> None:
        """Raise InputError if an object of the plan was deleted since (e.g. during a bake)."""
        try:
            for obj in (self.source, self.target, self.plane):
                if obj is not None:
                    obj.name  # noqa: B018 -- a deleted object raises ReferenceError here
        except ReferenceError:
            raise InputError(
                "the source, the target or the result was deleted during the bake; "
                "nothing was changed: bake again"
            ) from None


def article(word: str) -> str:
    """'a' or 'an' before `word`."""
    return "an" if word[:1].lower() in "aeiou" else "a"


def find_inputs(
    context, source_name: str = "", target_name: str = "", pg=None
) -> tuple[bpy.types.Object, bpy.types.Object]:
    """The source and target: named, picked in the panel, or selected (active = target)."""
    if source_name or target_name:
        if not (source_name and target_name):
            raise InputError("give both a source and a target object")
        objs = []
        for role, name in (("source", source_name), ("target", target_name)):
            obj = bpy.data.objects.get(name)
            if obj is None:
                raise InputError(f"there is no object named {name!r} to use as the {role}")
            objs.append(obj)
        src, tgt = objs
    elif pg is not None and pg.source is not None and pg.target is not None:
        src, tgt = pg.source, pg.target
    else:
        selected = list(context.selected_objects)
        if len(selected) != 2:
            raise InputError(
                f"select exactly two objects, the target last (active); "
                f"{len(selected)} {'is' if len(selected) == 1 else 'are'} selected"
            )
        tgt = context.active_object
        if tgt not in selected:
            raise InputError("make the target the active object (click it last)")
        src = selected[0] if selected[1] == tgt else selected[1]
    check_inputs(context, src, tgt)
    return src, tgt


# What Blender's interface calls the object types whose identifiers read otherwise.
TYPE_LABELS = {
    "GPENCIL": "Grease Pencil object",
    "GREASEPENCIL": "Grease Pencil object",
    "META": "metaball",
    "SURFACE": "NURBS surface",
    "CURVES": "hair curves object",
    "POINTCLOUD": "point cloud",
    "LIGHT_PROBE": "light probe",
}


def type_label(obj: bpy.types.Object) -> str:
    """The object's type in words ('a collection instance' for an Empty that instances one)."""
    if obj.type == "EMPTY" and obj.instance_type == "COLLECTION" and obj.instance_collection:
        return "collection instance"
    return TYPE_LABELS.get(obj.type, obj.type.lower().replace("_", " "))


def check_inputs(context, src: bpy.types.Object, tgt: bpy.types.Object) -> None:
    """Raise InputError unless both objects can be morphed and keyed in this scene."""
    if src == tgt:
        raise InputError("the source and the target must be two different objects")
    for role, obj in (("source", src), ("target", tgt)):
        if obj.type not in SHAPE_TYPES:
            kind = type_label(obj)
            raise InputError(
                f"the {role} {obj.name!r} is {article(kind)} {kind}; use a text, "
                f"a filled curve or a mesh with faces"
            )
        if obj.emm.is_result:
            raise InputError(f"the {role} {obj.name!r} is itself a morph result")
        if result_for(obj) is not None:
            raise InputError(
                f"the {role} {obj.name!r} is a frame of the morph result "
                f"{result_for(obj).name!r}; pick a title of your own"
            )
        if obj.mode == "EDIT":
            # Edits live apart from the object's data until Edit Mode ends, and the
            # result takes the active object from it.
            raise InputError(f"the {role} {obj.name!r} is in Edit Mode; leave it (Tab) to bake")
        _check_in_scene(context, obj, role)
        if obj.type == "FONT":
            _check_fonts(obj, role)
        try:
            visibility.check_title(obj, role)
        except visibility.VisibilityError as exc:
            raise InputError(str(exc)) from None


def fonts_used(curve: bpy.types.TextCurve) -> list[bpy.types.VectorFont]:
    """The fonts a text's characters are drawn in: bold, italic and bold italic ones in
    their own font where it is set (Blender falls back to the regular one otherwise)."""
    styled = {
        (True, False): curve.font_bold,
        (False, True): curve.font_italic,
        (True, True): curve.font_bold_italic,
    }
    used = [curve.font]
    for ch, fmt in zip(curve.body, curve.body_format, strict=False):
        font = styled.get((fmt.use_bold, fmt.use_italic))
        if font is not None and font not in used and not ch.isspace():
            used.append(font)
    return [f for f in used if f is not None]


def missing_font_file(font: bpy.types.VectorFont) -> str | None:
    """The absolute path of the font's file where it is not there (nor packed), else None."""
    if font.packed_file is not None or font.filepath in ("", "<builtin>"):
        return None
    path = bpy.path.abspath(font.filepath, library=font.library)
    return None if os.path.isfile(path) else path


def _check_fonts(obj: bpy.types.Object, role: str) -> None:
    """Refuse a text whose font file is missing (a .blend opened on another machine, a
    render farm): Blender draws its letters as boxes (5.0) or in its own font (4.2), and
    the morph would start or end in them."""
    for font in fonts_used(obj.data):
        path = missing_font_file(font)
        if path is not None:
            raise InputError(
                f"the {role} text {obj.name!r} uses the font {font.name!r}, whose file "
                f"{path!r} is missing, so Blender draws its letters in its fallback (boxes "
                f"or its own font); put the font file there, open another in its Font panel "
                f"(Object Data properties), or pack it where it is found (File > External "
                f"Data > Pack Resources)"
            )


def _view_layer(context) -> bpy.types.ViewLayer:
    return getattr(context, "view_layer", None) or context.scene.view_layers[0]


def _included(layer_collection) -> list[bpy.types.Collection]:
    """The collections a view layer shows: those not excluded, nor under an excluded one."""
    if layer_collection.exclude:
        return []
    out = [layer_collection.collection]
    for child in layer_collection.children:
        out += _included(child)
    return out


def _check_in_scene(context, obj: bpy.types.Object, role: str) -> None:
    """Refuse a title the scene does not show: in another scene, in none, or excluded."""
    scene = context.scene
    # Walk the collections (a view layer's object list lags behind new links).
    homes = set(obj.users_collection)
    if not homes & {scene.collection, *scene.collection.children_recursive}:
        others = [sc.name for sc in bpy.data.scenes if sc != scene and obj.name in sc.objects]
        where = (
            f" but in {others[0]!r}: switch to that scene (on the command line, "
            f"blender -b file.blend -S {others[0]!r} -c emm ...) or link it into"
            if others
            else "; link it into"
        )
        raise InputError(
            f"the {role} {obj.name!r} is not in the scene {scene.name!r}{where} one of "
            f"this scene's collections first"
        )
    layer = _view_layer(context)
    if not homes & set(_included(layer.layer_collection)):
        raise InputError(
            f"the {role} {obj.name!r} is only in collections excluded from the view layer "
            f"{layer.name!r}; include one (its checkbox in the Outliner) to bake"
        )


def check_timing(settings: Settings) -> None:
    """Raise InputError when the start frame, the length or the resolution is out of range."""
    if settings.resolution_mode == "FIXED" and not (
        MIN_RESOLUTION <= settings.resolution <= MAX_RESOLUTION
    ):
        raise InputError(
            f"the resolution must be between {MIN_RESOLUTION} and {MAX_RESOLUTION} pixels, "
            f"got {settings.resolution}"
        )
    if not 2 <= settings.length <= MAX_LENGTH:
        raise InputError(
            f"the length must be between 2 and {MAX_LENGTH} frames, got {settings.length}"
        )
    if settings.start - 1 < compat.MIN_FRAME or settings.start + settings.length > compat.MAX_FRAME:
        raise InputError(
            f"the transition must lie within frames {compat.MIN_FRAME + 1} and "
            f"{compat.MAX_FRAME - 1}; start {settings.start} with length "
            f"{settings.length} does not"
        )


def check_overlaps(src, tgt, settings: Settings, plane=None) -> None:
    """Refuse a morph that brings a title in while another takes it away (or back): both
    planes would show the title half-morphed, one over the other, where they overlap."""
    first, last = settings.start, settings.start + settings.length - 1
    for other in bpy.data.objects:
        if not other.emm.is_result or other == plane:
            continue
        o_first = other.emm.keyed_start
        o_last = o_first + other.emm.keyed_length - 1
        if o_last < first or last < o_first:
            continue
        for title, role, other_role in ((src, "source", "target"), (tgt, "target", "source")):
            if getattr(other.emm, other_role) == title:
                raise InputError(
                    f"{title.name!r} is the {other_role} of {other.name!r} (frames {o_first} "
                    f"to {o_last}) and would be the {role} of this morph over frames {first} "
                    f"to {last}; a title cannot come in and go away at once: move this "
                    f"morph's frames so that they do not overlap those"
                )


def _depsgraph(context) -> bpy.types.Depsgraph:
    """The evaluated depsgraph, also where the context has no view layer (command line)."""
    if getattr(context, "view_layer", None) is not None:
        return context.evaluated_depsgraph_get()
    depsgraph = context.scene.view_layers[0].depsgraph
    depsgraph.update()
    return depsgraph


@contextlib.contextmanager
def at_frame(context, frame: int):
    """The scene at `frame` for the block, then back at the frame it was on.

    A title animated in (scaled up, turned, faded, slid) meets the morph where its
    transition starts or ends, not where the playhead happens to be: everything read
    of it, not only its outline, is read there.
    """
    scene = context.scene
    old = scene.frame_current, scene.frame_subframe
    # Under Time Remapping, keys (the morph's too) meet `frame` at the scene frame
    # whose remapped time it is, a fraction of a frame where the ratio is not whole.
    at = frame * scene.render.frame_map_new / scene.render.frame_map_old
    scene.frame_set(math.floor(at), subframe=at - math.floor(at))
    try:
        yield
    finally:
        scene.frame_set(old[0], subframe=old[1])


@contextlib.contextmanager
def collections_enabled(*objs: bpy.types.Object):
    """The collections holding `objs` that are Disabled in Viewports, enabled for the block.

    Such a collection (the monitor icon) leaves its objects out of the viewport's
    depsgraph, though renders show them: they would be read unevaluated, without their
    modifiers and where their animation last left them.
    """
    disabled = [
        c
        for c in bpy.data.collections
        if c.hide_viewport and any(o.name in c.all_objects for o in objs)
    ]
    try:
        for c in disabled:
            c.hide_viewport = False
        yield
    finally:
        for c in disabled:
            c.hide_viewport = True


def _triangles_at(context, obj: bpy.types.Object) -> np.ndarray:
    """The object's world triangles at the scene's frame, hidden or not."""
    # Hidden objects are not evaluated: show it for the read, as the user sees it unhidden.
    hidden = obj.hide_viewport, obj.hide_get(view_layer=_view_layer(context))
    try:
        obj.hide_viewport = False
        obj.hide_set(False, view_layer=_view_layer(context))
        with geometry.as_rendered(obj):
            return geometry.world_triangles(obj, _depsgraph(context))
    finally:
        obj.hide_viewport = hidden[0]
        obj.hide_set(hidden[1], view_layer=_view_layer(context))


def _shape_triangles(obj: bpy.types.Object, role: str, context) -> np.ndarray:
    if obj.type == "FONT" and not obj.data.body.strip():
        raise InputError(f"the {role} text {obj.name!r} is empty; type some text into it")
    tris = _triangles_at(context, obj)
    if len(tris) == 0:
        if obj.type == "CURVE":
            hint = _curve_hint(obj.data)
        elif obj.type == "MESH":
            hint = "give the mesh faces"
        elif obj.data.fill_mode == "NONE":
            hint = "set its Fill Mode to Both (Object Data properties > Shape)"
        else:
            hint = "check its font and size"
        raise InputError(f"the {role} {obj.name!r} has no filled area: {hint}")
    return tris


def _flat_message(obj: bpy.types.Object, role: str, frame: int, meets: str) -> str:
    """Why the title has no plane to be read in at `frame` (where the morph `meets` it)."""
    m = np.array(obj.matrix_world.to_3x3(), np.float64)
    if np.linalg.norm(np.cross(m[:, 0], m[:, 1])) == 0:
        why = "its X or Y scale (or a parent's) is 0 there"
        do = "start the morph where it shows, or key its scale above 0 at that frame"
    else:
        why = "its faces have no area there"
        do = "give it faces with area"
    return (
        f"the {role} {obj.name!r} has no area at frame {frame}, where the morph {meets}: "
        f"{why}; {do}"
    )


def _no_pixel_message(obj, role: str, flat: np.ndarray, canvas: raster.Canvas, raise_it) -> str:
    """Why the title covers no pixel of the canvas: too small for the resolution, or (its
    size or scale near 0) smaller than any resolution could show beside the other title."""
    extent = float(np.ptp(flat.reshape(-1, 2), axis=0).max())
    where = f"the {role} {obj.name!r} covers no pixel at {canvas.width}x{canvas.height}"
    # A title a few pixels across at the largest resolution would cover some.
    needed = 4 * max(canvas.width, canvas.height) * canvas.pixel / max(extent, 1e-30)
    if needed <= MAX_RESOLUTION:
        return f"{where}: {raise_it}"
    times = max(canvas.width, canvas.height) * canvas.pixel / max(extent, 1e-30)
    return (
        f"{where}: it is {times:.3g} times smaller than the canvas both titles share, more "
        f"than any resolution shows; scale it up (its size, its scale or a parent's is "
        f"near 0)"
    )


def _curve_hint(curve: bpy.types.Curve) -> str:
    """What makes a curve without faces fill: a 3-D curve fills only with a bevel, a 2-D
    one only its closed splines, and only with a Fill Mode."""
    if curve.dimensions == "3D":
        return (
            "a 3-D curve has faces only with a bevel: set its Shape to 2D with Fill Mode "
            "Both (Object Data properties > Shape), or give it a Bevel Depth"
        )
    todo = []
    if any(not sp.use_cyclic_u for sp in curve.splines):
        todo.append("close its splines (Edit Mode > Curve > Toggle Cyclic, Alt+C)")
    if curve.fill_mode == "NONE":
        todo.append("set its Fill Mode to Both (Object Data properties > Shape)")
    if not todo:
        return "close the curve and set its Fill Mode to Both (2D) so it has area"
    return " and ".join(todo) + " so it has area"


def long_side(context, settings: Settings) -> int:
    """Pixels along the canvas's long side: the setting, or the render resolution's long side."""
    if settings.resolution_mode == "RENDER":
        r = context.scene.render
        side = round(max(r.resolution_x, r.resolution_y) * r.resolution_percentage / 100)
        if side > MAX_RESOLUTION:
            raise InputError(
                f"the render resolution's long side is {side} pixels, more than the "
                f"{MAX_RESOLUTION} a morph's frames may have; set Resolution to Fixed"
            )
        return max(MIN_RESOLUTION, side)
    return settings.resolution


def _taken(exclude=None) -> tuple[set[str], set[str]]:
    """Names and frame folders in use by results (and result collections) of the file."""
    names = {c.name[len(COLLECTION_PREFIX) :] for c in bpy.data.collections}
    results = [o for o in bpy.data.objects if o.emm.is_result and o != exclude]
    names |= {o.emm.name for o in results}
    paths = {str(Path(bpy.path.abspath(o.emm.folder))) for o in results if o.emm.folder}
    return names, paths


# Bytes of a transition's name. It names the result, its collection ("EMM " + name) and
# the Geometry output's frame objects (name + " 001"), which Blender 4.2 cuts at 63
# bytes, and the frames' folder, which file systems cut at 255 bytes (5.0's names are as
# long): Blender's cut would part the names from what the result records.
MAX_NAME = 55


def transition_name(src, tgt, settings: Settings, exclude=None) -> str:
    """The name of a new transition: the setting, or Source_to_Target, unique in the file.

    Unique among the results' names and frame folders too, so renaming a result's
    collection never lets a new bake write into its frames; nor is it the name of a
    folder holding another .blend's frames (a file beside this one).
    """
    base = settings.name.strip() or f"{src.name}_to_{tgt.name}"
    base = folders.cut(folders.clean_name(base), MAX_NAME)
    names, paths = _taken(exclude)
    name, i = base, 1
    while name in names or folder_taken(settings.output_dir, name, paths):
        i += 1
        suffix = f"_{i}"
        name = folders.cut(base, MAX_NAME - len(suffix)) + suffix
    return name


def folder_taken(output_dir: str, name: str, paths: set[str]) -> bool:
    """Whether the frames folder of a result named `name` is in `paths` (another
    result's) or holds another file's frames."""
    folder, folder_path, _ = frames_folder(output_dir, name)
    # Compared without case: on the disks Windows and macOS use by default Logo_to_Title
    # and logo_to_title are one folder, and the second bake would replace the first's.
    taken = {p.casefold() for p in paths}
    return str(folder).casefold() in taken or bool(other_blend(folder, folder_path))


def other_blend(folder: Path, folder_path: str) -> str:
    """The other .blend whose frames `folder` holds, else '': it stamped them, still
    exists and finds them there too (a file beside this one, or the one it was saved from)."""
    here = bpy.data.filepath
    blend = owner.read(folder / frame_name(0)) if here else ""
    if not blend or not os.path.isfile(blend):
        return ""
    if os.path.realpath(blend) == os.path.realpath(here):
        return ""  # (this file may be gone from disk since it was opened: no samefile)
    theirs = bpy.path.abspath(folder_path, start=os.path.dirname(blend))
    return blend if os.path.realpath(theirs) == os.path.realpath(folder) else ""


def _kept_for_undo(folder: Path) -> bool:
    """Whether `folder` holds frames of a result removed since the file was opened, which
    Undo would bring back showing them."""
    return folders.is_released(folder) and (folder / frame_name(0)).is_file()


def undo_safe_folder(
    output_dir: str, name: str, folder: Path, folder_path: str
) -> tuple[Path, str]:
    """The frames folder of a new result named `name`: its own, unless that holds the
    frames of a removed result that Undo would bring back (then name_2, name_3, ...)."""
    _, paths = _taken()
    i = 1
    while _kept_for_undo(folder):
        i += 1
        if not folder_taken(output_dir, f"{name}_{i}", paths):
            folder, folder_path, _ = frames_folder(output_dir, f"{name}_{i}")
    return folder, folder_path


def frames_folder(output_dir: str, name: str, reuse: str = "") -> tuple[Path, str, str]:
    """(absolute folder, Blender path of it, warning) for the frames of transition `name`.

    `reuse`: the folder a re-baked result had; a temporary one (unsaved file) is used
    again, so re-bakes replace its frames instead of leaving folders behind.
    """
    out = output_dir or "//"
    if not out.startswith("//") and not os.path.isabs(out):
        # A bare relative folder means beside the .blend, not the process's directory.
        out = "//" + out
    if out.startswith("//") and not bpy.data.filepath:
        old = Path(reuse) if reuse else None
        folder = old if old is not None and folders.is_temp(old) else folders.temp_folder(name)
        return (
            folder,
            str(folder),
            (
                f"the .blend file is not saved, so the frames went to the "
                f"temporary folder {folder}: save the file and re-bake to "
                f"keep them beside it"
            ),
        )
    base = out if out.endswith(("/", "\\")) else out + "/"
    return Path(bpy.path.abspath(base + name)), base + name, ""


def plan(
    context, src, tgt, settings: Settings, name: str | None = None, plane=None, reuse: str = ""
) -> Plan:
    """Check everything and rasterize both objects onto one canvas in the source's plane.

    The source is read at the start frame and the target at the last frame of the
    transition, where each meets the morph. `reuse`: see frames_folder().
    """
    check_timing(settings)
    check_overlaps(src, tgt, settings, plane)
    with collections_enabled(src, tgt):
        return _read(context, src, tgt, settings, name, plane, reuse)


def _read(context, src, tgt, settings: Settings, name, plane, reuse: str) -> Plan:
    """plan() once both titles can be evaluated."""
    first, last = settings.start, settings.start + settings.length - 1
    with at_frame(context, first):
        tris_s = _shape_triangles(src, "source", context)
        n_s = geometry.object_normal(src, tris_s)
        origin = geometry.object_plane_point(src, tris_s)
        axis_x = geometry.object_axis_x(src)
    with at_frame(context, last):
        tris_t = _shape_triangles(tgt, "target", context)
        n_t = geometry.object_normal(tgt, tris_t)
        point_t = geometry.object_plane_point(tgt, tris_t)
    for role, obj, normal, frame, meets in (
        ("source", src, n_s, first, "starts"),
        ("target", tgt, n_t, last, "ends"),
    ):
        if normal is None:
            raise InputError(_flat_message(obj, role, frame, meets))
    if abs(float(np.dot(n_s, n_t))) < raster.PARALLEL_COS:
        angle = np.degrees(np.arccos(min(1.0, abs(float(np.dot(n_s, n_t))))))
        # Each title is read where it meets the morph: turned by its animation there,
        # titles parallel at the playhead need not be.
        raise InputError(
            f"{src.name!r} at frame {first}, where the morph starts, and {tgt.name!r} at "
            f"frame {last}, where it ends, lie in planes {angle:.1f} degrees apart; rotate "
            f"them into parallel planes at those frames"
        )
    u, v = raster.plane_basis(n_s, axis_x)
    n = np.cross(u, v)
    apart = float(np.dot(point_t - origin, n))
    flat_s = raster.project(tris_s, origin, u, v)
    flat_t = raster.project(tris_t, origin, u, v)
    for role, obj, flat in (("source", src, flat_s), ("target", tgt, flat_t)):
        if raster.projected_area(flat) <= 0:
            raise InputError(
                f"the {role} {obj.name!r} has no area when seen along the source's plane normal"
            )
    canvas = raster.fit_canvas([flat_s, flat_t], origin, u, v, long_side(context, settings))
    # Planes closer than a thousandth of a pixel count as one (rounding, not depth).
    depth = apart * n if abs(apart) > 1e-3 * canvas.pixel else np.zeros(3)
    mask_s = raster.rasterize(flat_s, canvas)
    mask_t = raster.rasterize(flat_t, canvas)
    # Resolution: Render hides the panel's own resolution; the render's is what to raise.
    raise_it = (
        "raise the render resolution (Output Properties > Format) or set Resolution to Fixed"
        if settings.resolution_mode == "RENDER"
        else "raise the resolution"
    )
    for role, obj, mask, flat in (("source", src, mask_s, flat_s), ("target", tgt, mask_t, flat_t)):
        count = int(mask.sum())
        if count == 0:
            raise InputError(_no_pixel_message(obj, role, flat, canvas, raise_it))
        if count < settings.clusters:
            raise InputError(
                f"the {role} {obj.name!r} covers only {count} pixels, fewer than "
                f"the {settings.clusters} clusters: {raise_it}, or lower the clusters"
            )
    alphas = easing.alphas(settings.length, settings.easing)
    # Colours, opacities and letters are read where each title meets the morph, too.
    # One part per character (text), spline island (curve) or piece (mesh), so that the
    # morph pairs letters and moves each on its own (core.morph's Letters correspondence).
    with at_frame(context, first):
        color_s, o0 = geometry.object_color(src), geometry.object_alpha(src)
        surface_s = geometry.surface_values(src)
        method = compat.render_method(geometry.shown_material(src))
        parts_s = parts.part_labels(src, _depsgraph(context), canvas, mask_s)
        look = curves.look_of(src, tgt, canvas) if settings.kind == "GEOMETRY" else None
        renders_s = object_render.read(src)
    with at_frame(context, last):
        color_t, o1 = geometry.object_color(tgt), geometry.object_alpha(tgt)
        surface_t = geometry.surface_values(tgt)
        parts_t = parts.part_labels(tgt, _depsgraph(context), canvas, mask_t)
        renders_t = object_render.read(tgt)
        if look is not None:
            look = curves.towards(look, curves.look_of(tgt, src, canvas), src, tgt)
    if settings.use_object_colors:
        settings = replace(settings, source_color=color_s, target_color=color_t)
    lit_like_titles = settings.use_object_colors and (
        settings.kind == "GEOMETRY" or settings.shader == "PRINCIPLED"
    )
    c0 = np.array(settings.source_color[:3], np.float64)
    c1 = np.array(settings.target_color[:3], np.float64)
    colors = (1 - alphas)[:, None] * c0 + alphas[:, None] * c1
    # Written into PNGs in the encoding's primaries (the Geometry output's frames take
    # them as their materials', in the working space).
    encoding = pngio.frame_encoding() if settings.kind != "GEOMETRY" else pngio.SRGB
    if settings.kind != "GEOMETRY":
        colors = pngio.encode_colors(colors, encoding)
    # Titles of part opacity (their material's Alpha) are met at it, as their colours are.
    fade = None if min(o0, o1) >= 1.0 else (1 - alphas) * o0 + alphas * o1
    if name is None:
        name = transition_name(src, tgt, settings)
    if settings.kind == "GEOMETRY":
        # No frames on disk: no folder to check, and nothing goes to a temporary one.
        folder, folder_path, warning = None, "", ""
    else:
        folder, folder_path, warning = frames_folder(settings.output_dir, name, reuse)
        if plane is None and not warning:
            folder, folder_path = undo_safe_folder(settings.output_dir, name, folder, folder_path)
        folders.check_final(folder)
    notes = [warning]
    locked = object_render.library_links(src)
    if locked:
        names = ", ".join(repr(n) for n in locked)
        cannot = (
            f"the source is light-linked by {names} from a library, which the morph cannot "
            f"join, so the morph is lit without that linking; link it there in the "
            f"library's file, or make the collection local"
        )
        notes.append(cannot)
    differ = object_render.differences(renders_s, renders_t)
    if differ:
        # One object shows the whole morph; it cannot be both titles at once.
        taken = f"the titles' {', '.join(differ)} differ: the morph takes the source's"
        notes.append(taken)
    scene = context.scene
    if last < scene.frame_start or first > scene.frame_end:
        # Not refused (a shot's range may be set later), but the render would miss it.
        outside = (
            f"the transition (frames {first} to {last}) lies outside the scene's frame "
            f"range ({scene.frame_start} to {scene.frame_end}), so a render of the "
            f"scene will not show it; set Start within the range and re-bake"
        )
        notes.append(outside)
    warning = "; ".join(note for note in notes if note)
    insets, fillets = None, 0.0
    if look is not None:  # each frame's own bevel (the titles' may differ)
        insets = np.stack([look.at(a).inset_pixels(canvas) for a in alphas])
        fillets = np.array([look.at(a).fillet_pixels(canvas) for a in alphas])
    job = MorphJob(
        source=mask_s,
        target=mask_t,
        alphas=alphas,
        colors=colors,
        encoding=encoding,
        folder=folder,
        morph_options=settings.morph_options(),
        source_parts=parts_s,
        target_parts=parts_t,
        outline_inset=insets,
        outline_fillet=fillets,
        blend=bpy.data.filepath,
        opacity=fade,
    )
    return Plan(
        source=src,
        target=tgt,
        settings=settings,
        name=name,
        canvas=canvas,
        job=job,
        folder_path=folder_path,
        warning=warning,
        plane=plane,
        look=look,
        depth=depth,
        surface=(surface_s, surface_t) if lit_like_titles else None,
        render_method=method,
        renders=renders_s,
    )


def result_for(obj: bpy.types.Object | None) -> bpy.types.Object | None:
    """The result `obj` is (a plane, a geometry Empty) or is a frame object of, else None."""
    if obj is not None and not obj.emm.is_result and obj.get(FRAME_MARK):
        obj = obj.parent
    return obj if obj is not None and obj.emm.is_result else None


def library_of(obj: bpy.types.ID) -> bpy.types.Library | None:
    """The library an ID comes from (linked, or a library override of one in it), else None."""
    override = obj.override_library
    return obj.library or (override.reference.library if override is not None else None)


def result_of(context, name: str = "") -> bpy.types.Object:
    """The named result, else the active object's (a frame object stands for its result)."""
    obj = result_for(bpy.data.objects.get(name) if name else context.active_object)
    if obj is None:
        what = f"{name!r} is not" if name else "the active object is not"
        raise InputError(f"{what} a morph result; select the transition's plane or Empty")
    library = library_of(obj)
    if library is not None:
        # Its keys, its titles' keys and its frames belong to the file it comes from.
        how = "linked from" if obj.library is not None else "a library override of one in"
        raise InputError(
            f"the morph result {obj.name!r} is {how} {library.filepath!r}; re-bake or "
            f"remove it in that file (or make it local: Object > Relations > Make Local)"
        )
    return obj


def check_titles_keyable(result: bpy.types.Object) -> None:
    """Raise InputError when removing `result` could not rebuild its titles' keys (NLA
    tweak mode) or would lose keys the user added to them."""
    for role in ("source", "target"):
        title = getattr(result.emm, role)
        if visibility.in_tweak_mode(title):
            raise InputError(
                f"the {role} {title.name!r} of {result.name!r} is in NLA tweak mode, where "
                f"its keys cannot be rebuilt; leave it (NLA Editor > Tab) first"
            )
        who = f"the {role} {title.name!r} of {result.name!r}" if title else ""
        foreign = title is not None and visibility.foreign_message(title, who, "removing it")
        if foreign:
            raise InputError(foreign)


def twins(plane: bpy.types.Object) -> list[bpy.types.Object]:
    """Other results with the same id or frame folder as `plane` (a copy, or its original)."""
    pg = plane.emm

    def same(o) -> bool:
        # Geometry results have no folder: an empty one is nobody's.
        return bool(pg.uid and o.emm.uid == pg.uid) or bool(pg.folder and o.emm.folder == pg.folder)

    return [o for o in bpy.data.objects if o != plane and o.emm.is_result and same(o)]


def _check_material(plane: bpy.types.Object) -> None:
    """Refuse a re-bake that would write into a material the user put on the plane."""
    mat = plane.active_material
    if mat is None:
        return  # the slot was emptied: the re-bake makes a new material
    if mat != plane.emm.material:
        raise InputError(
            f"the material of {plane.name!r} was replaced by {mat.name!r}, which the morph "
            f"will not change; empty the plane's material slot to get a new morph material"
        )
    if texture_node(plane) is None:
        raise InputError(
            f"the material {mat.name!r} of {plane.name!r} has no Image Texture node any "
            f"more; empty the plane's material slot to get a new morph material"
        )


def plan_rebake(context, plane: bpy.types.Object, kind: str | None = None) -> Plan:
    """Plan a re-bake of a result from the settings stored on it (`kind`: another output).

    A copy of another result (Shift+D: same id or folder) becomes independent: it gets a
    name, a folder, a material and an id of its own, so the original keeps its frames.
    """
    pg = plane.emm
    if pg.source is None or pg.target is None:
        raise InputError(
            f"the source or the target of {plane.name!r} was deleted; "
            f"remove this result and bake again"
        )
    src, tgt = pg.source, pg.target
    check_inputs(context, src, tgt)
    settings = Settings.from_pg(pg)
    if kind is not None:
        settings = replace(settings, kind=kind)
    folder = pg.folder if settings.kind == "PLANE" else ""
    # A copy saved beside the file that baked the frames (Save As) re-bakes into its own.
    other_file = folder and other_blend(Path(bpy.path.abspath(folder)), folder)
    if twins(plane) or other_file:
        name = transition_name(src, tgt, replace(settings, name=plane.name), exclude=plane)
        p = plan(context, src, tgt, settings, name=name, plane=plane)
        p.independent = True
        p.previous_folder = pg.folder
        who = f"the file {other_file!r}" if other_file else "another result (a copy?)"
        note = f"{plane.name!r} shared its frames with {who}; it now has its own, in "
        note += p.folder_path
        p.warning = f"{note}; {p.warning}" if p.warning else note
        return p
    if plane.type == "MESH" and settings.kind == "PLANE":
        _check_material(plane)  # a plane re-baked as geometry is replaced, material and all
    p = plan(context, src, tgt, settings, name=pg.name, plane=plane, reuse=pg.folder)
    p.previous_folder = pg.folder
    return p
