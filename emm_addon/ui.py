"""The "Morph" tab in the 3D viewport's sidebar."""

from __future__ import annotations

import bpy

from . import checks, options, transition
from .settings import ROWS


def draw_options(layout, pg, role: str, skip: tuple[str, ...] = ()) -> None:
    """Draw the settings of transition `role` from the options table, a column per group."""
    group, col = None, layout
    for opt in options.for_role(ROWS, role):
        if opt.group in skip:
            continue
        # A transition without the other setting (the sequencer has no Output) shows it.
        if opt.shown_if is not None and getattr(pg, *opt.shown_if) != opt.shown_if[1]:
            continue
        if opt.group != group:
            group, col = opt.group, layout.column(align=True)
        col.prop(pg, opt.name)


def draw_result(layout, pg, role: str, inputs: str, problems: list[str], ops: tuple) -> None:
    """A result's panel: what it morphs, its frames (and what is wrong), settings, operators."""
    col = layout.column(align=True)
    col.label(text=inputs)
    if pg.folder:
        col.label(text=pg.folder, icon="FILE_FOLDER")
    else:  # the geometry output keeps nothing on disk
        col.label(text="Geometry: one curve object per frame", icon="OUTLINER_OB_CURVE")
    for problem in problems:
        col.label(text=problem, icon="ERROR")
    draw_options(layout, pg, role, skip=("inputs",))
    row = layout.row(align=True)
    for idname, icon in ops:
        row.operator(idname, icon=icon)


MISSING = "Frames missing on disk: copy them back or re-bake"
IN_TEMP = "Frames in a temporary folder: re-bake to keep them beside the file"
HIDDEN = "Not rendered: a collection it is in is disabled in renders"


def draw_settings(layout, pg, with_objects: bool) -> None:
    """Draw the settings of an EMM_PG_settings (shared by the new-bake and the result panels)."""
    if with_objects:
        col = layout.column(align=True)
        col.prop(pg, "source")
        col.prop(pg, "target")
    draw_options(layout, pg, options.OBJECT, skip=() if with_objects else ("inputs",))


class EMM_PT_bake(bpy.types.Panel):
    """Bake a new transition between two objects."""

    bl_label = "Earth Mover's Morph"
    bl_idname = "EMM_PT_bake"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Morph"

    def draw(self, context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        pg = context.scene.emm_settings
        if pg.source is None or pg.target is None:
            layout.label(text="Pick both, or select two (target active)", icon="INFO")
        draw_settings(layout, pg, with_objects=True)
        layout.operator("emm.bake", icon="RENDER_ANIMATION")


class EMM_PT_result(bpy.types.Panel):
    """Settings of the selected result, with Re-bake and Remove."""

    bl_label = "Selected Morph"
    bl_idname = "EMM_PT_result"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Morph"

    @classmethod
    def poll(cls, context) -> bool:
        # A frame object of a geometry result shows its result's panel.
        return transition.result_for(context.active_object) is not None

    def draw(self, context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        result = transition.result_for(context.active_object)
        pg = result.emm
        names = (getattr(pg.source, "name", "?"), getattr(pg.target, "name", "?"))
        problems = [MISSING] if checks.last_problem("object", result.name) else []
        if not problems and checks.in_temp(pg.folder):
            problems.append(IN_TEMP)
        if checks.hidden_problem(context.scene, result):
            problems.append(HIDDEN)
        ops = (("emm.rebake", "FILE_REFRESH"), ("emm.remove", "TRASH"))
        draw_result(layout, pg, options.OBJECT, " \u2192 ".join(names), problems, ops)


class EMM_MT_morph(bpy.types.Menu):
    """Object > Morph: the operators, so that F3 menu search finds them."""

    bl_label = "Morph"
    bl_idname = "EMM_MT_morph"

    def draw(self, context) -> None:
        layout = self.layout
        layout.operator("emm.bake", icon="RENDER_ANIMATION")
        layout.operator("emm.rebake", icon="FILE_REFRESH")
        layout.operator("emm.remove", icon="TRASH")


def draw_object_menu(self, context) -> None:
    """Append the Morph submenu to the 3D viewport's Object menu."""
    self.layout.separator()
    self.layout.menu(EMM_MT_morph.bl_idname)


CLASSES = (EMM_PT_bake, EMM_PT_result, EMM_MT_morph)


def register() -> None:
    """Register the panels and the menu (in order), and hook the menu into Object."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.VIEW3D_MT_object.append(draw_object_menu)


def unregister() -> None:
    """Undo register()."""
    bpy.types.VIEW3D_MT_object.remove(draw_object_menu)
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
