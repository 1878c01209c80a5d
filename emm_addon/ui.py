"""The "Morph" tab in the 3D viewport's sidebar."""

from __future__ import annotations

import bpy

from . import checks, options
from .settings import ROWS


def draw_options(layout, pg, role: str, skip: tuple[str, ...] = ()) -> None:
    """Draw the settings of transition `role` from the options table, a column per group."""
    group, col = None, layout
    for opt in options.for_role(ROWS, role):
        if opt.group in skip:
            continue
        if opt.shown_if is not None and getattr(pg, opt.shown_if[0]) != opt.shown_if[1]:
            continue
        if opt.group != group:
            group, col = opt.group, layout.column(align=True)
        col.prop(pg, opt.name)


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
        obj = context.active_object
        return obj is not None and obj.emm.is_result

    def draw(self, context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        pg = context.active_object.emm
        col = layout.column(align=True)
        names = (getattr(pg.source, "name", "?"), getattr(pg.target, "name", "?"))
        col.label(text=" \u2192 ".join(names))
        col.label(text=pg.folder, icon="FILE_FOLDER")
        if checks.last_problem("object", context.active_object.name):
            col.label(text="Frames missing on disk: copy them back or re-bake", icon="ERROR")
        draw_settings(layout, pg, with_objects=False)
        row = layout.row(align=True)
        row.operator("emm.rebake", icon="FILE_REFRESH")
        row.operator("emm.remove", icon="TRASH")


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
_register_classes, _unregister_classes = bpy.utils.register_classes_factory(CLASSES)


def register() -> None:
    """Register the panels and the menu (in order), and hook the menu into Object."""
    _register_classes()
    bpy.types.VIEW3D_MT_object.append(draw_object_menu)


def unregister() -> None:
    """Undo register()."""
    bpy.types.VIEW3D_MT_object.remove(draw_object_menu)
    _unregister_classes()
