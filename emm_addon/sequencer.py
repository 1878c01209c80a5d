"""The Video Sequencer transition's operators, panel and menus.

Its plan lives in strip_transition, its result in strip_result, its settings in
strip_props; the bake itself is the shared skeleton (bake.py).
"""

from __future__ import annotations

import bpy
from bpy.props import IntProperty, StringProperty

from . import checks, compat, opacity, options, strip_result
from .bake import BakeOperator, user_error
from .strip_transition import (
    InputError,
    find_strips,
    orphans,
    plan,
    plan_rebake,
    result_of,
    unique_name,
    values,
)
from .ui import IN_TEMP, MISSING, draw_options, draw_result

# -- operators ----------------------------------------------------------------------------


def _has_sequencer(context) -> bool:
    scene = compat.sequencer_scene(context)
    return scene is not None and scene.sequence_editor is not None


def _has_morphs(cls, context) -> bool:
    """Poll of re-bake and remove: the sequencer holds a morph strip (else say so)."""
    if _has_sequencer(context):
        scene = compat.sequencer_scene(context)
        if any(s.emm.is_result for s in compat.all_strips(scene)):
            return True
    cls.poll_message_set("The sequencer has no morph strip: make one first")
    return False


class _OnMorph:
    """A `result` name (empty: the active strip) and a poll for a morph strip to act on."""

    result: StringProperty(
        name="Result",
        default="",
        options={"SKIP_SAVE"},
        description="The morph strip (empty: the active strip)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_morphs(cls, context)


class EMM_OT_sequencer_morph(BakeOperator, bpy.types.Operator):
    """Morph the earlier of two selected strips into the later one, across their overlap"""

    bl_idname = "emm.sequencer_morph"
    bl_label = "Morph Transition"
    bl_options = {"REGISTER", "UNDO"}
    backend = strip_result

    first: StringProperty(
        name="First", default="", options={"SKIP_SAVE"}, description="First strip (empty: selected)"
    )
    second: StringProperty(
        name="Second",
        default="",
        options={"SKIP_SAVE"},
        description="Second strip (empty: selected)",
    )
    length: IntProperty(
        name="Length",
        default=24,
        options={"SKIP_SAVE"},
        description="Frames of the transition when the strips only touch (default: the panel's)",
    )
    transition_name: StringProperty(
        name="Name",
        default="",
        options={"SKIP_SAVE"},
        description="Name of the morph strip (default: First_to_Second)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_sequencer(context)

    def make_plan(self, context):
        scene = compat.sequencer_scene(context)
        first, second = find_strips(scene, self.first, self.second)
        settings = values(scene.emm_sequencer)
        if self.is_set("length"):
            settings["length"] = self.length
        name = self.transition_name.strip() and unique_name(
            scene, self.transition_name, settings["output_dir"]
        )
        return plan(context, first, second, settings, name=name)


class EMM_OT_sequencer_rebake(_OnMorph, BakeOperator, bpy.types.Operator):
    """Bake a sequencer morph again with its settings, after its strips were edited or moved"""

    bl_idname = "emm.sequencer_rebake"
    bl_label = "Re-bake Morph Transition"
    bl_options = {"REGISTER", "UNDO"}
    backend = strip_result

    def make_plan(self, context):
        return plan_rebake(context, result_of(context, self.result))


class EMM_OT_sequencer_remove(_OnMorph, bpy.types.Operator):
    """Delete a sequencer morph strip and show its two strips again over the transition"""

    bl_idname = "emm.sequencer_remove"
    bl_label = "Remove Morph Transition"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context) -> set[str]:
        try:
            result = result_of(context, self.result)
        except InputError as exc:
            self.report({"ERROR"}, user_error(exc))
            return {"CANCELLED"}
        name = result.name
        strip_result.remove(context, result)
        checks.refresh_all()
        self.report({"INFO"}, f"Removed {name}; its frames stay on disk")
        return {"FINISHED"}


class EMM_OT_sequencer_release(bpy.types.Operator):
    """Show a strip again whose morph strip was deleted by hand (take out that morph's keys)"""

    bl_idname = "emm.sequencer_release"
    bl_label = "Show Strip Again"
    bl_options = {"REGISTER", "UNDO"}

    strip: StringProperty(
        name="Strip",
        default="",
        options={"SKIP_SAVE"},
        description="The hidden strip (empty: the active strip)",
    )

    @classmethod
    def poll(cls, context) -> bool:
        return _has_sequencer(context)

    def execute(self, context) -> set[str]:
        scene = compat.sequencer_scene(context)
        ed = scene.sequence_editor
        strip = compat.all_strips(scene).get(self.strip) if self.strip else ed.active_strip
        records = orphans(scene, strip) if strip is not None else []
        if not records:
            what = repr(self.strip) if self.strip else "the active strip"
            self.report({"ERROR"}, f"No deleted morph hides {what}; nothing to show again")
            return {"CANCELLED"}
        for record in records:
            opacity.unhide(scene, strip, record)
        strip.invalidate_cache("COMPOSITE")
        scene.frame_set(scene.frame_current)
        self.report({"INFO"}, f"Took out the keys of {len(records)} deleted morph(s)")
        return {"FINISHED"}


# -- UI -----------------------------------------------------------------------------------


def render_size(scene) -> tuple[int, int]:
    """(width, height) of the scene's render at 100 %, the size morphs are baked at."""
    return scene.render.resolution_x, scene.render.resolution_y


def draw_settings(layout, pg) -> None:
    """The settings of a sequencer morph (scene defaults or a result strip)."""
    draw_options(layout, pg, options.STRIP)


class EMM_PT_sequencer(bpy.types.Panel):
    """Morph two selected strips; re-bake or remove the active morph strip."""

    bl_label = "Earth Mover's Morph"
    bl_idname = "EMM_PT_sequencer"
    bl_space_type = "SEQUENCE_EDITOR"
    bl_region_type = "UI"
    bl_category = "Morph"

    @classmethod
    def poll(cls, context) -> bool:
        return compat.sequencer_scene(context) is not None

    def draw(self, context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        scene = compat.sequencer_scene(context)
        ed = scene.sequence_editor
        active = ed.active_strip if ed is not None else None
        lost = orphans(scene, active) if active is not None else []
        if lost:
            box = layout.box()
            shift = round(active.frame_start - lost[0].origin)  # keys move with the strip
            frames = ", ".join(f"{r.start + shift}-{r.end - 1 + shift}" for r in lost)
            box.label(text=f"Hidden by a deleted morph (frames {frames})", icon="ERROR")
            box.operator("emm.sequencer_release", icon="HIDE_OFF")
        if active is not None and active.emm.is_result:
            pg = active.emm
            problems = [MISSING] if checks.last_problem("strip", active.name) else []
            if not problems and checks.in_temp(pg.folder):
                problems.append(IN_TEMP)
            if checks.strip_moved(active):
                problems.append("Moved off its frames: move it back or re-bake")
            if tuple(pg.size) != render_size(scene):
                problems.append("The render size changed: re-bake")
            ops = (("emm.sequencer_rebake", "FILE_REFRESH"), ("emm.sequencer_remove", "TRASH"))
            draw_result(layout, pg, options.STRIP, f"{pg.first} \u2192 {pg.second}", problems, ops)
            layout.separator()
        layout.label(text="Select two strips (the later one is the target)", icon="INFO")
        draw_settings(layout, scene.emm_sequencer)
        layout.operator("emm.sequencer_morph", icon="SEQ_STRIP_DUPLICATE")


class EMM_MT_sequencer(bpy.types.Menu):
    """Strip > Morph: the operators, so that F3 menu search finds them."""

    bl_label = "Morph"
    bl_idname = "EMM_MT_sequencer"

    def draw(self, context) -> None:
        layout = self.layout
        layout.operator("emm.sequencer_morph", icon="SEQ_STRIP_DUPLICATE")
        layout.operator("emm.sequencer_rebake", icon="FILE_REFRESH")
        layout.operator("emm.sequencer_remove", icon="TRASH")
        layout.operator("emm.sequencer_release", icon="HIDE_OFF")


def draw_add_menu(self, context) -> None:
    """Add > Transition > Morph Transition."""
    self.layout.separator()
    self.layout.operator("emm.sequencer_morph", icon="SEQ_STRIP_DUPLICATE")


def draw_strip_menu(self, context) -> None:
    """Strip > Morph submenu."""
    self.layout.separator()
    self.layout.menu(EMM_MT_sequencer.bl_idname)


MENUS = (
    ("SEQUENCER_MT_add_transitions", draw_add_menu),
    ("SEQUENCER_MT_strip", draw_strip_menu),
)


# -- registration ---------------------------------------------------------------------------

CLASSES = (
    EMM_OT_sequencer_morph,
    EMM_OT_sequencer_rebake,
    EMM_OT_sequencer_remove,
    EMM_OT_sequencer_release,
    EMM_PT_sequencer,
    EMM_MT_sequencer,
)


def register() -> None:
    """Register the operators, panel and menu entries (after strip_props)."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    for menu, draw in MENUS:
        getattr(bpy.types, menu).append(draw)


def unregister() -> None:
    """Undo register()."""
    for menu, draw in MENUS:
        getattr(bpy.types, menu).remove(draw)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
