"""A transition between two objects in the 3D scene: check inputs, plan the bake, build the result.

Nothing here changes the scene until ``apply()``: every check happens in ``plan()``,
so bad input leaves the file untouched.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import bpy
import numpy as np
from mathutils import Matrix

from . import compat, easing, geometry, raster
from .pngio import frame_name
from .props import SHAPE_TYPES
from .runner import MorphJob
from .settings import Settings

VIS_PATHS = ("hide_viewport", "hide_render")
MAX_LENGTH = 1000
COLLECTION_PREFIX = "EMM "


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
    if src == tgt:
        raise InputError("the source and the target must be two different objects")
    for role, obj in (("source", src), ("target", tgt)):
        if obj.type not in SHAPE_TYPES:
            raise InputError(
                f"the {role} {obj.name!r} is a {obj.type.lower()}; use a text, "
                f"a filled curve or a mesh with faces"
            )
        if obj.emm.is_result:
            raise InputError(f"the {role} {obj.name!r} is itself a morph result")
    return src, tgt


def check_timing(settings: Settings) -> None:
    """Raise InputError when the start frame or the length is out of range."""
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


def _depsgraph(context) -> bpy.types.Depsgraph:
    """The evaluated depsgraph, also where the context has no view layer (command line)."""
    if getattr(context, "view_layer", None) is not None:
        return context.evaluated_depsgraph_get()
    depsgraph = context.scene.view_layers[0].depsgraph
    depsgraph.update()
    return depsgraph


def _shape_triangles(obj: bpy.types.Object, role: str, context) -> np.ndarray:
    if obj.type == "FONT" and not obj.data.body.strip():
        raise InputError(f"the {role} text {obj.name!r} is empty; type some text into it")
    # Hidden objects are not evaluated; show it for the read (keys restore it on frame change).
    hidden = obj.hide_viewport
    if hidden:
        obj.hide_viewport = False
    try:
        tris = geometry.world_triangles(obj, _depsgraph(context))
    finally:
        if hidden:
            obj.hide_viewport = True
    if len(tris) == 0 and not obj.visible_get():
        raise InputError(
            f"the {role} {obj.name!r} is in a hidden or excluded collection; "
            f"make it visible to bake"
        )
    if len(tris) == 0:
        hint = {
            "CURVE": "close the curve and set its Fill Mode to Both (2D) so it has area",
            "MESH": "give the mesh faces",
            "FONT": "check its font and size",
        }[obj.type]
        raise InputError(f"the {role} {obj.name!r} has no filled area: {hint}")
    return tris


def long_side(context, settings: Settings) -> int:
    """Pixels along the canvas's long side: the setting, or the render resolution's long side."""
    if settings.resolution_mode == "RENDER":
        r = context.scene.render
        return max(16, round(max(r.resolution_x, r.resolution_y) * r.resolution_percentage / 100))
    return settings.resolution


def transition_name(src, tgt, settings: Settings) -> str:
    """The name of a new transition: the setting, or Source_to_Target, unique in the file."""
    base = settings.name.strip() or f"{src.name}_to_{tgt.name}"
    base = bpy.path.clean_name(base)
    name, i = base, 1
    while bpy.data.collections.get(COLLECTION_PREFIX + name) is not None:
        i += 1
        name = f"{base}_{i}"
    return name


def frames_folder(settings: Settings, name: str) -> tuple[Path, str, str]:
    """(absolute folder, Blender path of it, warning) for the frames of transition `name`."""
    out = settings.output_dir or "//"
    if out.startswith("//") and not bpy.data.filepath:
        # Per process: two unsaved sessions may both have a "Title1_to_Title2".
        folder = Path(tempfile.gettempdir()) / f"emm-unsaved-{os.getpid()}" / name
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


def plan(context, src, tgt, settings: Settings, name: str | None = None) -> Plan:
    """Check everything and rasterize both objects onto one canvas in the source's plane."""
    check_timing(settings)
    tris_s = _shape_triangles(src, "source", context)
    tris_t = _shape_triangles(tgt, "target", context)
    n_s = geometry.object_normal(src, tris_s)
    n_t = geometry.object_normal(tgt, tris_t)
    if n_s is None or n_t is None:
        raise InputError("the source or the target has no filled area")
    if abs(float(np.dot(n_s, n_t))) < raster.PARALLEL_COS:
        angle = np.degrees(np.arccos(min(1.0, abs(float(np.dot(n_s, n_t))))))
        raise InputError(
            f"{src.name!r} and {tgt.name!r} lie in planes {angle:.1f} degrees apart; "
            f"rotate them into parallel planes"
        )
    origin = geometry.object_plane_point(src, tris_s)
    u, v = raster.plane_basis(n_s, geometry.object_axis_x(src))
    flat_s = raster.project(tris_s, origin, u, v)
    flat_t = raster.project(tris_t, origin, u, v)
    for role, obj, flat in (("source", src, flat_s), ("target", tgt, flat_t)):
        if raster.projected_area(flat) <= 0:
            raise InputError(
                f"the {role} {obj.name!r} has no area when seen along the source's plane normal"
            )
    canvas = raster.fit_canvas([flat_s, flat_t], origin, u, v, long_side(context, settings))
    mask_s = raster.rasterize(flat_s, canvas)
    mask_t = raster.rasterize(flat_t, canvas)
    for role, obj, mask in (("source", src, mask_s), ("target", tgt, mask_t)):
        count = int(mask.sum())
        if count == 0:
            raise InputError(
                f"the {role} {obj.name!r} covers no pixel at {canvas.width}x"
                f"{canvas.height}: raise the resolution"
            )
        if count < settings.clusters:
            raise InputError(
                f"the {role} {obj.name!r} covers only {count} pixels, fewer than "
                f"the {settings.clusters} clusters: raise the resolution or "
                f"lower the clusters"
            )
    alphas = easing.alphas(settings.length, settings.easing)
    if settings.use_object_colors:
        c0, c1 = geometry.object_color(src), geometry.object_color(tgt)
        settings = replace(settings, source_color=c0, target_color=c1)
    c0 = np.array(settings.source_color[:3], np.float64)
    c1 = np.array(settings.target_color[:3], np.float64)
    colors = (1 - alphas)[:, None] * c0 + alphas[:, None] * c1
    if name is None:
        name = transition_name(src, tgt, settings)
    folder, folder_path, warning = frames_folder(settings, name)
    job = MorphJob(
        source=mask_s,
        target=mask_t,
        alphas=alphas,
        colors=colors,
        folder=folder,
        morph_options=settings.morph_options(),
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
    )


# -- the result in the scene ------------------------------------------------------------


def _plane_mesh(name: str, canvas: raster.Canvas) -> bpy.types.Mesh:
    w, h = canvas.size
    mesh = bpy.data.meshes.new(name)
    verts = [(-w / 2, -h / 2, 0.0), (w / 2, -h / 2, 0.0), (w / 2, h / 2, 0.0), (-w / 2, h / 2, 0.0)]
    mesh.from_pydata(verts, [], [(0, 1, 2, 3)])
    uv = mesh.uv_layers.new(name="UVMap")
    for loop, co in zip(uv.data, [(0, 0), (1, 0), (1, 1), (0, 1)], strict=True):
        loop.uv = co
    mesh.update()
    return mesh


def _plane_matrix(canvas: raster.Canvas) -> Matrix:
    m = Matrix.Identity(4)
    for i, axis in enumerate((canvas.u, canvas.v, canvas.normal)):
        for r in range(3):
            m[r][i] = float(axis[r])
    m.translation = [float(x) for x in canvas.centre]
    return m


def _material(name: str, image: bpy.types.Image, settings: Settings) -> bpy.types.Material:
    """An image-sequence material after Blender's Import Images as Planes."""
    mat = bpy.data.materials.new(name)
    if bpy.app.version < (5, 0, 0):
        mat.use_nodes = True
    compat.set_alpha_blended(mat)
    # Viewport solid mode shows this colour; the texture carries the real one.
    mat.diffuse_color = (*settings.source_color[:3], 1.0)
    tree = mat.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    out.location = (300, 0)
    tex = tree.nodes.new("ShaderNodeTexImage")
    tex.location = (-400, 0)
    tex.image = image
    tex.interpolation = "Linear"
    tex.extension = "CLIP"
    shader = tree.nodes.new("ShaderNodeBsdfPrincipled")
    if settings.shader == "EMISSION":
        shader.inputs["Base Color"].default_value = (0.0, 0.0, 0.0, 1.0)
        shader.inputs["Emission Strength"].default_value = 1.0
        shader.inputs["Specular IOR Level"].default_value = 0.0
        tree.links.new(shader.inputs["Emission Color"], tex.outputs["Color"])
    else:
        tree.links.new(shader.inputs["Base Color"], tex.outputs["Color"])
    tree.links.new(shader.inputs["Alpha"], tex.outputs["Alpha"])
    tree.links.new(out.inputs["Surface"], shader.outputs[0])
    tree.nodes.active = tex  # Workbench's Texture colour mode shows the active image node
    return mat


def texture_node(plane: bpy.types.Object) -> bpy.types.ShaderNodeTexImage | None:
    """The image-sequence node of a result plane."""
    mat = plane.active_material
    if mat is None or mat.node_tree is None:
        return None
    return next((n for n in mat.node_tree.nodes if n.type == "TEX_IMAGE"), None)


def _set_sequence(plane: bpy.types.Object, plan_: Plan) -> None:
    tex = texture_node(plane)
    image = tex.image
    image.source = "SEQUENCE"
    image.filepath = f"{plan_.folder_path}/{frame_name(0)}"
    image.reload()
    user = tex.image_user
    user.frame_start = plan_.settings.start
    user.frame_duration = plan_.settings.length
    user.frame_offset = 0
    user.use_cyclic = False
    user.use_auto_refresh = True


def key_frames(start: int, length: int) -> dict[str, list[tuple[int, bool]]]:
    """(frame, hidden) keys of a transition: source before, plane during, target after."""
    s, e = start, start + length
    return {
        "source": [(s - 1, False), (s, True)],
        "plane": [(s - 1, True), (s, False), (e, True)],
        "target": [(e - 1, True), (e, False)],
    }


def _key_visibility(obj: bpy.types.Object, keys: list[tuple[int, bool]]) -> None:
    """Constant keyframes on both visibility toggles at the given (frame, hidden) pairs.

    Other keys stay, so one title can be the target of one transition and the source of
    the next.
    """
    for path in VIS_PATHS:
        for frame, hidden in keys:
            setattr(obj, path, hidden)
            obj.keyframe_insert(path, frame=frame)
    frames = {frame for frame, _ in keys}
    for fc in compat.action_fcurves(obj):
        if fc.data_path in VIS_PATHS:
            for kp in fc.keyframe_points:
                if round(kp.co[0]) in frames:
                    kp.interpolation = "CONSTANT"


def _unkey_visibility(obj: bpy.types.Object, keys: list[tuple[int, bool]]) -> None:
    """Delete the keys one transition put on the object's visibility; drop emptied curves."""
    frames = {frame for frame, _ in keys}
    for fc in compat.action_fcurves(obj):
        if fc.data_path in VIS_PATHS:
            for kp in [kp for kp in fc.keyframe_points if round(kp.co[0]) in frames][::-1]:
                fc.keyframe_points.remove(kp)
    empty = {
        fc.data_path
        for fc in compat.action_fcurves(obj)
        if fc.data_path in VIS_PATHS and not len(fc.keyframe_points)
    }
    compat.remove_fcurves(obj, empty)


def _key_all(plane, src, tgt, settings: Settings) -> None:
    keys = key_frames(settings.start, settings.length)
    _key_visibility(src, keys["source"])
    compat.remove_fcurves(plane, set(VIS_PATHS))
    _key_visibility(plane, keys["plane"])
    _key_visibility(tgt, keys["target"])
    plane.emm.keyed_start, plane.emm.keyed_length = settings.start, settings.length


def apply(context, plan_: Plan, plane: bpy.types.Object | None = None) -> bpy.types.Object:
    """Create the result (collection, plane, material, keys) or update `plane` after a re-bake."""
    scene = context.scene
    settings = plan_.settings
    src, tgt = plan_.source, plan_.target
    if plane is None:
        coll = bpy.data.collections.new(COLLECTION_PREFIX + plan_.name)
        scene.collection.children.link(coll)
        mesh = _plane_mesh(plan_.name, plan_.canvas)
        plane = bpy.data.objects.new(plan_.name, mesh)
        coll.objects.link(plane)
        image = bpy.data.images.load(str(plan_.job.folder / frame_name(0)), check_existing=False)
        image.name = COLLECTION_PREFIX + plan_.name
        mesh.materials.append(_material(COLLECTION_PREFIX + plan_.name, image, settings))
        pg = plane.emm
        pg.is_result = True
        pg.source, pg.target = src, tgt
        pg.source_hidden, pg.source_render_hidden = src.hide_viewport, src.hide_render
        pg.target_hidden, pg.target_render_hidden = tgt.hide_viewport, tgt.hide_render
    else:
        old_keys = key_frames(plane.emm.keyed_start, plane.emm.keyed_length)
        _unkey_visibility(src, old_keys["source"])
        _unkey_visibility(tgt, old_keys["target"])
        old = plane.data
        plane.data = _plane_mesh(plan_.name, plan_.canvas)
        plane.data.materials.append(old.materials[0])
        if old.users == 0:
            bpy.data.meshes.remove(old)
        mat = plane.active_material
        mat.diffuse_color = (*settings.source_color[:3], 1.0)
    plane.matrix_world = _plane_matrix(plan_.canvas)
    settings.to_pg(plane.emm)
    plane.emm.name = plan_.name
    plane.emm.folder = plan_.folder_path
    _set_sequence(plane, plan_)
    _key_all(plane, src, tgt, settings)
    # Show the state of the current frame now that the keys are in.
    scene.frame_set(scene.frame_current)
    return plane


def result_of(context, name: str = "") -> bpy.types.Object:
    """The named result plane, else the active object if it is one."""
    obj = bpy.data.objects.get(name) if name else context.active_object
    if obj is None or not obj.emm.is_result:
        what = f"{name!r} is not" if name else "the active object is not"
        raise InputError(f"{what} a morph result; select the transition's plane")
    return obj


def plan_rebake(context, plane: bpy.types.Object) -> Plan:
    """Plan a re-bake of a result from the settings stored on it."""
    pg = plane.emm
    if pg.source is None or pg.target is None:
        raise InputError(
            f"the source or the target of {plane.name!r} was deleted; "
            f"remove this result and bake again"
        )
    return plan(context, pg.source, pg.target, Settings.from_pg(pg), name=pg.name)


def remove(plane: bpy.types.Object) -> None:
    """Delete a result: its keys on source and target, its plane, material, image, collection."""
    pg = plane.emm
    keys = key_frames(pg.keyed_start, pg.keyed_length)
    for obj, role, hidden, render_hidden in (
        (pg.source, "source", pg.source_hidden, pg.source_render_hidden),
        (pg.target, "target", pg.target_hidden, pg.target_render_hidden),
    ):
        if obj is None:
            continue
        _unkey_visibility(obj, keys[role])
        still_keyed = any(fc.data_path in VIS_PATHS for fc in compat.action_fcurves(obj))
        anim = obj.animation_data
        if anim is not None and anim.action is not None and compat.action_is_empty(anim.action):
            action = anim.action
            anim.action = None
            if action.users == 0:
                bpy.data.actions.remove(action)
        if anim is not None and anim.action is None and not anim.drivers and not anim.nla_tracks:
            obj.animation_data_clear()
        if not still_keyed:
            obj.hide_viewport, obj.hide_render = hidden, render_hidden
    mat = plane.active_material
    tex = texture_node(plane)
    image = tex.image if tex is not None else None
    mesh = plane.data
    action = plane.animation_data.action if plane.animation_data is not None else None
    colls = list(plane.users_collection)
    bpy.data.objects.remove(plane)
    if action is not None and action.users == 0:
        bpy.data.actions.remove(action)
    if mesh.users == 0:
        bpy.data.meshes.remove(mesh)
    if mat is not None and mat.users == 0:
        bpy.data.materials.remove(mat)
    if image is not None and image.users == 0:
        bpy.data.images.remove(image)
    for coll in colls:
        if coll.name.startswith(COLLECTION_PREFIX) and not coll.all_objects:
            bpy.data.collections.remove(coll)
