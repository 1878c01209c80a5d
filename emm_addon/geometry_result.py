"""The geometry output of a 3D transition: an Empty holding the result, and one curve per frame.

The third back end of the bake skeleton (bake.py), beside ``plane`` and ``strip_result``.
The holder is an Empty placed where the image plane would be (``curves.frame_matrix``);
it carries the result's settings and id (``Object.emm``), as the plane does, and is keyed
shown over the transition. Its children are the frame objects ``curves.build`` makes:
extruded, bevelled 2-D curves with the source title's look, each keyed visible on its
own frame, so the file renders without the add-on. No frames are written to disk.

A re-bake that changes the Output (Plane <-> Geometry) goes through here too: the old
result is removed and the new one takes its place, its name and its id, in one step.
``apply()`` runs after the plan checked everything and the outlines are traced, and
does nothing that can fail on the user's data.
"""

from __future__ import annotations

import sys
import uuid
from dataclasses import replace

import bpy

from . import curves, depth, geometry, object_render, plane, surface, visibility
from .curves import FRAME_MARK
from .plane import COLLECTION_PREFIX

HOLDER_SIZE = 0.25  # display size of the holder Empty (its axes are the plane's)


def is_holder(obj: bpy.types.Object | None) -> bool:
    """True for the Empty of a geometry result."""
    return obj is not None and obj.type == "EMPTY" and obj.emm.is_result


def backend_for(plan_):
    """The back end that applies `plan_`: this module for geometry and for leaving it."""
    if plan_.settings.kind == "GEOMETRY" or is_holder(plan_.plane):
        return sys.modules[__name__]
    return plane


def frame_objects(holder: bpy.types.Object) -> list[bpy.types.Object]:
    """The frame objects a geometry result made (its children the user parented stay out)."""
    return [o for o in holder.children if o.get(FRAME_MARK)]


def _new_holder(context, plan_) -> bpy.types.Object:
    coll = bpy.data.collections.new(COLLECTION_PREFIX + plan_.name)
    plane.title_home(context.scene, plan_.source).children.link(coll)
    holder = bpy.data.objects.new(plan_.name, None)
    holder.empty_display_type = "ARROWS"
    holder.empty_display_size = HOLDER_SIZE
    coll.objects.link(holder)
    holder.emm.is_result = True
    holder.emm.source, holder.emm.target = plan_.source, plan_.target
    return holder


def _home(context, holder: bpy.types.Object) -> bpy.types.Collection:
    """Where the frame objects go: the holder's own collection (the scene's if none)."""
    for coll in holder.users_collection:
        if coll.name.startswith(COLLECTION_PREFIX):
            return coll
    return holder.users_collection[0] if holder.users_collection else context.scene.collection


def _clear(holder: bpy.types.Object) -> None:
    """Delete the frame objects of `holder` with their curves, keys and blend material."""
    curves.remove(frame_objects(holder))


def _to_plane(context, plan_) -> bpy.types.Object:
    """A geometry result re-baked as a plane: the plane takes its place, name and id."""
    old = plan_.plane
    uid = "" if plan_.independent else old.emm.uid
    remove(old)
    plan_.plane = None
    result = plane.apply(context, plan_)
    if uid:
        result.emm.uid = uid
    return result


def apply(context, plan_) -> bpy.types.Object:
    """Build the geometry result (holder, frame objects, material, keys) or rebuild it."""
    if plan_.settings.kind != "GEOMETRY":
        return _to_plane(context, plan_)
    scene, settings, job = context.scene, plan_.settings, plan_.job
    holder = plan_.plane
    uid = "" if holder is None or plan_.independent else holder.emm.uid
    if holder is not None and not is_holder(holder):  # a plane re-baked as geometry
        plane.remove(holder)
        holder = None
    if holder is None:
        holder = _new_holder(context, plan_)
    else:
        _clear(holder)
    holder.emm.uid = uid or uuid.uuid4().hex
    # The holder first: build() parents the frames to it where it stands.
    holder.matrix_world = curves.frame_matrix(plan_.canvas)
    settings.to_pg(holder.emm)
    holder.emm.name = plan_.name
    holder.emm.folder = ""
    holder.emm.material = None
    src = plan_.source
    blend = curves.blend_material(
        geometry.shown_material(src), geometry.object_color(src), COLLECTION_PREFIX + plan_.name
    )
    if plan_.surface is not None:
        (kind_s, first), (kind_t, last) = plan_.surface
        shader = geometry.surface_shader(blend.node_tree) if blend.node_tree else None
        # The copy is the source's; only the inputs the target has otherwise are keyed
        # (its colour is fed by each frame object's, as blend_material wired it).
        if kind_s == kind_t == "PRINCIPLED" and getattr(shader, "type", "") == "BSDF_PRINCIPLED":
            surface.own_keys(blend.node_tree)
            surface.key_inputs(blend.node_tree, shader, first, last, settings.start, job.alphas)
    look = replace(plan_.look, materials=(blend,))
    curves.build(
        job.outlines,
        plan_.canvas,
        look,
        _home(context, holder),
        settings.start,
        plan_.name,
        job.colors,
        parent=holder,
        alphas=job.alphas,
    )
    job.outlines = None  # built: the operator need not keep them
    holder.emm.keyed_start, holder.emm.keyed_length = settings.start, settings.length
    visibility.key_plane(holder, settings.start, settings.length)
    depth.key_depth(holder, settings.start, job.alphas, plan_.depth)
    plane.show_in_title_scenes(holder, plan_.source, plan_.target)
    # The frames' material is a copy of the source's: it has its pass index already.
    object_render.carry(frame_objects(holder), plan_.renders)
    visibility.sync_all((plan_.source, plan_.target))
    scene.frame_set(scene.frame_current)
    return holder


def summary(plan_, result: bpy.types.Object) -> str:
    """What a bake made, for its report and the command line."""
    if not is_holder(result):
        return plane.summary(plan_, result)
    return (
        f"built {plan_.settings.length} frames of {result.name!r} as geometry "
        f"({len(frame_objects(result))} curve objects; nothing written to disk)"
    )


def activate(context, result: bpy.types.Object) -> None:
    """Make the result the active object (where there is a view layer)."""
    plane.activate(context, result)


def remove(holder: bpy.types.Object) -> None:
    """Delete a geometry result (frame objects, curves, material, holder) and re-key its titles."""
    titles = (holder.emm.source, holder.emm.target)
    _clear(holder)
    for child in holder.children:  # the user's own children stay where they are
        world = child.matrix_world.copy()
        child.parent = None
        child.matrix_world = world
    action = holder.animation_data.action if holder.animation_data is not None else None
    colls = list(holder.users_collection)
    uid = holder.emm.uid
    bpy.data.objects.remove(holder)
    if not any(o.emm.is_result and o.emm.uid == uid for o in bpy.data.objects):
        plane.forget_light_links(uid)  # no copy (Shift+D) of it is left
    visibility.sync_all(titles)
    plane.drop_leftovers(action, colls)


def remove_result(result: bpy.types.Object) -> str:
    """Delete a result of either output; return what was removed, for the report."""
    if is_holder(result):
        name, count = result.name, len(frame_objects(result))
        remove(result)
        return f"Removed {name} and its {count} frame objects"
    name = result.name
    plane.remove(result)
    return f"Removed {name}; its frames stay on disk"
