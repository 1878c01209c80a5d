"""Differences between Blender 4.2 LTS and 5.0 in one place, so the rest reads the same."""

from __future__ import annotations

import bpy

from .options import MAX_FRAME, MIN_FRAME  # noqa: F401 -- Blender's frame range


def eevee_engine_id() -> str:
    """The render engine id of EEVEE: 'BLENDER_EEVEE_NEXT' in 4.2-4.x, 'BLENDER_EEVEE' in 5.0."""
    return "BLENDER_EEVEE" if bpy.app.version >= (5, 0, 0) else "BLENDER_EEVEE_NEXT"


def set_render_method(material: bpy.types.Material, method: str) -> None:
    """Make EEVEE render `material` DITHERED (deferred) or BLENDED (forward)."""
    if hasattr(material, "surface_render_method"):
        material.surface_render_method = method
    # Legacy EEVEE paths of 4.2 read blend_method; 5.0 keeps it as a deprecated alias.
    if hasattr(material, "blend_method"):
        material.blend_method = "BLEND" if method == "BLENDED" else "HASHED"


def render_method(material: bpy.types.Material | None) -> str:
    """How EEVEE renders `material`: DITHERED (the default of a new material) or BLENDED."""
    if material is None:
        return "DITHERED"
    if hasattr(material, "surface_render_method"):
        return material.surface_render_method
    return "BLENDED" if material.blend_method == "BLEND" else "DITHERED"


def action_fcurves(id_data: bpy.types.ID) -> list:
    """The F-curves animating `id_data`: its slot's channelbag (layered) or action.fcurves."""
    anim = id_data.animation_data
    if anim is None or anim.action is None:
        return []
    action = anim.action
    if getattr(action, "is_action_layered", False) or not hasattr(action, "fcurves"):
        from bpy_extras import anim_utils

        slot = getattr(anim, "action_slot", None)
        if slot is None:
            return []
        bag = anim_utils.action_get_channelbag_for_slot(action, slot)
        return list(bag.fcurves) if bag is not None else []
    return list(action.fcurves)


def nla_strip_fcurves(id_data: bpy.types.ID) -> list[tuple[str, object]]:
    """(strip name, F-curve) of every action in `id_data`'s NLA strips (their slot's on 5.0)."""
    anim = id_data.animation_data
    if anim is None:
        return []
    out = []
    for track in anim.nla_tracks:
        for strip in track.strips:
            action = strip.action
            if action is None:
                continue
            if getattr(action, "is_action_layered", False) or not hasattr(action, "fcurves"):
                from bpy_extras import anim_utils

                slot = getattr(strip, "action_slot", None)
                bag = anim_utils.action_get_channelbag_for_slot(action, slot) if slot else None
                curves = list(bag.fcurves) if bag is not None else []
            else:
                curves = list(action.fcurves)
            out += [(strip.name, fc) for fc in curves]
    return out


def remove_fcurves(id_data: bpy.types.ID, data_paths: set[str]) -> None:
    """Delete the F-curves of `id_data` whose data path is in `data_paths`."""
    anim = id_data.animation_data
    if anim is None or anim.action is None:
        return
    action = anim.action
    if getattr(action, "is_action_layered", False) or not hasattr(action, "fcurves"):
        from bpy_extras import anim_utils

        bag = anim_utils.action_get_channelbag_for_slot(action, anim.action_slot)
        owner = bag.fcurves if bag is not None else None
    else:
        owner = action.fcurves
    if owner is None:
        return
    for fc in [fc for fc in owner if fc.data_path in data_paths]:
        owner.remove(fc)


def action_is_empty(action: bpy.types.Action) -> bool:
    """True when the action animates nothing (no F-curve in any layer or the legacy list)."""
    if getattr(action, "is_action_layered", False) or not hasattr(action, "fcurves"):
        for layer in action.layers:
            for strip in layer.strips:
                for bag in strip.channelbags:
                    if len(bag.fcurves):
                        return False
        return True
    return len(action.fcurves) == 0


def sequencer_strips(scene: bpy.types.Scene):
    """The top-level strips of the scene's sequencer (`strips` in 5.0, `sequences` in 4.2)."""
    ed = scene.sequence_editor
    if ed is None:
        return None
    return ed.strips if hasattr(ed, "strips") else ed.sequences


def strips_holding(scene: bpy.types.Scene, strip):
    """The strip collection `strip` is in: the top level's, or its meta strip's."""
    top = sequencer_strips(scene)
    if strip.name in top and top[strip.name] == strip:
        return top
    for meta in all_strips(scene):
        if meta.type == "META":
            inner = meta.strips if hasattr(meta, "strips") else meta.sequences
            if strip.name in inner and inner[strip.name] == strip:
                return inner
    return top


def path_options() -> set[str]:
    """Options of a path property that may hold '//' paths (5.0 warns without the flag)."""
    known = "is_path_supports_blend_relative" in bpy.types.Property.bl_rna.properties
    return {"PATH_SUPPORTS_BLEND_RELATIVE"} if known else set()


# -- Video Sequencer ----------------------------------------------------------------------


def sequencer_scene(context) -> bpy.types.Scene:
    """The scene the Sequencer edits: 5.0's `context.sequencer_scene`, else the scene."""
    return getattr(context, "sequencer_scene", None) or context.scene


def strip_rna_type() -> type:
    """The RNA base type of sequencer strips: `Strip` in 5.0, `Sequence` in 4.2."""
    return bpy.types.Strip if hasattr(bpy.types, "Strip") else bpy.types.Sequence


def all_strips(scene: bpy.types.Scene):
    """Every strip, inside meta strips too (`strips_all` in 5.0, `sequences_all` in 4.2)."""
    ed = scene.sequence_editor
    if ed is None:
        return []
    return ed.strips_all if hasattr(ed, "strips_all") else ed.sequences_all


def new_effect_strip(
    strips, name: str, type_: str, channel: int, start: int, length: int, **inputs
):
    """Add an effect strip of `length` frames (5.0: length/input1/input2; 4.2: frame_end/seq1/2)."""
    params = strips.bl_rna.functions["new_effect"].parameters
    kw = {"length": length} if "length" in params else {"frame_end": start + length}
    for i, key in enumerate(("input1", "input2"), start=1):
        if key in inputs:
            kw[key if key in params else f"seq{i}"] = inputs[key]
    return strips.new_effect(name=name, type=type_, channel=channel, frame_start=start, **kw)
