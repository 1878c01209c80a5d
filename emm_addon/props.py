"""EMM_PG_settings: the bake settings, on the scene (next bake) and on each result (re-bake).

The settings themselves are made from the options table (options.py).
"""

from __future__ import annotations

import bpy
from bpy.props import (
    BoolProperty,
    EnumProperty,
    FloatProperty,
    FloatVectorProperty,
    IntProperty,
    PointerProperty,
    StringProperty,
)

from . import options
from .compat import path_options
from .settings import ROWS

SHAPE_TYPES = {"FONT", "CURVE", "MESH"}


def _is_shape(_self, obj: bpy.types.Object) -> bool:
    return obj.type in SHAPE_TYPES


def blender_property(opt: options.Option, role: str):
    """The bpy property of one row of the options table."""
    kw = {"name": opt.label, "description": opt.help_for(role), "default": opt.default}
    for key in ("min", "max", "soft_max"):
        if getattr(opt, key) is not None:
            kw[key] = getattr(opt, key)
    if opt.kind == "int":
        return IntProperty(**kw)
    if opt.kind == "float":
        return FloatProperty(**kw)
    if opt.kind == "bool":
        return BoolProperty(**kw)
    if opt.kind == "enum":
        return EnumProperty(items=list(opt.items), **kw)
    if opt.kind == "color":
        return FloatVectorProperty(subtype="COLOR", size=3, min=0.0, max=1.0, **kw)
    if opt.kind == "path":
        return StringProperty(subtype="DIR_PATH", options=path_options(), **kw)
    return StringProperty(**kw)


def add_options(cls: type, role: str) -> type:
    """Give PropertyGroup `cls` one property per setting of transition `role` (before
    it is registered)."""
    for opt in options.for_role(ROWS, role):
        cls.__annotations__[opt.name] = blender_property(opt, role)
    return cls


class EMM_PG_settings(bpy.types.PropertyGroup):
    """Settings of one Earth Mover's Morphing transition."""

    source: PointerProperty(
        name="Source",
        type=bpy.types.Object,
        poll=_is_shape,
        description="The object shown before the transition",
    )
    target: PointerProperty(
        name="Target",
        type=bpy.types.Object,
        poll=_is_shape,
        description="The object shown after the transition",
    )
    # Set on results only.
    is_result: BoolProperty(default=False, options={"HIDDEN"})
    folder: StringProperty(
        name="Frames",
        default="",
        subtype="DIR_PATH",
        options=path_options(),
        description="Where the baked frames are",
    )
    # The frames the visibility keys were put at (start and length may be edited since).
    keyed_start: IntProperty(default=1, options={"HIDDEN"})
    keyed_length: IntProperty(default=24, options={"HIDDEN"})
    # Tells results apart whatever they are renamed to; a copy (Shift+D) shares it.
    uid: StringProperty(default="", options={"HIDDEN"})
    # The material the bake made (a re-bake refuses one the user put in its place).
    material: PointerProperty(type=bpy.types.Material, options={"HIDDEN"})
    # Set on titles: their visibility before the first morph that keyed them.
    title_kept: BoolProperty(default=False, options={"HIDDEN"})
    title_hide_viewport: BoolProperty(default=False, options={"HIDDEN"})
    title_hide_render: BoolProperty(default=False, options={"HIDDEN"})


add_options(EMM_PG_settings, options.OBJECT)
CLASSES = (EMM_PG_settings,)


def register() -> None:
    """Register the settings and attach them to scenes (next bake) and objects (results)."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.emm_settings = PointerProperty(type=EMM_PG_settings)
    bpy.types.Object.emm = PointerProperty(type=EMM_PG_settings)


def unregister() -> None:
    """Undo register()."""
    del bpy.types.Object.emm
    del bpy.types.Scene.emm_settings
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
