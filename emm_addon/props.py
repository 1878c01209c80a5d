"""The 3D transition's settings and records, one PropertyGroup per role.

- EMM_PG_object_defaults (``Scene.emm_settings``): the next bake's inputs and settings.
- EMM_PG_object_result (``Object.emm``): a result plane's settings and what it was baked from.
- EMM_PG_title (``Object.emm_title``): a title's own visibility, kept for Remove.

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


# Library overrides save only the properties marked so (see register()).
OVERRIDABLE = {"LIBRARY_OVERRIDABLE"}


def blender_property(opt: options.Option, role: str):
    """The bpy property of one row of the options table."""
    kw = {"name": opt.label, "description": opt.help_for(role), "default": opt.default}
    kw["override"] = OVERRIDABLE  # a result's settings survive in a library override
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


class EMM_PG_object_defaults(bpy.types.PropertyGroup):
    """The next 3D transition: its source and target (picked in the panel) and settings."""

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


class EMM_PG_object_result(bpy.types.PropertyGroup):
    """A result plane: its settings (for a re-bake) and what it was baked from."""

    is_result: BoolProperty(default=False, options={"HIDDEN"}, override=OVERRIDABLE)
    source: PointerProperty(type=bpy.types.Object, options={"HIDDEN"}, override=OVERRIDABLE)
    target: PointerProperty(type=bpy.types.Object, options={"HIDDEN"}, override=OVERRIDABLE)
    folder: StringProperty(
        name="Frames",
        default="",
        subtype="DIR_PATH",
        options=path_options(),
        description="Where the baked frames are",
        override=OVERRIDABLE,
    )
    # The frames the visibility keys were put at (start and length may be edited since).
    keyed_start: IntProperty(default=1, options={"HIDDEN"}, override=OVERRIDABLE)
    keyed_length: IntProperty(default=24, options={"HIDDEN"}, override=OVERRIDABLE)
    # Tells results apart whatever they are renamed to; a copy (Shift+D) shares it.
    uid: StringProperty(default="", options={"HIDDEN"}, override=OVERRIDABLE)
    # The material the bake made (a re-bake refuses one the user put in its place).
    material: PointerProperty(type=bpy.types.Material, options={"HIDDEN"}, override=OVERRIDABLE)


class EMM_PG_title(bpy.types.PropertyGroup):
    """On a title (a source or target): its visibility before the first morph keyed it."""

    kept: BoolProperty(default=False, options={"HIDDEN"}, override=OVERRIDABLE)
    # The transitions the keys were derived from: when the results that use the title
    # say otherwise (one was deleted with X), the keys are derived again.
    keyed_by: StringProperty(default="", options={"HIDDEN"}, override=OVERRIDABLE)
    hide_viewport: BoolProperty(default=False, options={"HIDDEN"}, override=OVERRIDABLE)
    hide_render: BoolProperty(default=False, options={"HIDDEN"}, override=OVERRIDABLE)
    # The name of the action it had then (kept on Remove, empty or not; a name, so that
    # keeping it adds no user to the action) and whether it had animation data at all.
    action: StringProperty(default="", options={"HIDDEN"}, override=OVERRIDABLE)
    animated: BoolProperty(default=False, options={"HIDDEN"}, override=OVERRIDABLE)


add_options(EMM_PG_object_defaults, options.OBJECT)
add_options(EMM_PG_object_result, options.OBJECT)
CLASSES = (EMM_PG_object_defaults, EMM_PG_object_result, EMM_PG_title)


def register() -> None:
    """Register the groups and attach them: scenes (next bake), objects (results, titles)."""
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.emm_settings = PointerProperty(type=EMM_PG_object_defaults)
    # Overridable, so that a library override of a title or a result keeps what the
    # add-on recorded on it (and its pointers to the overridden titles) when saved.
    bpy.types.Object.emm = PointerProperty(type=EMM_PG_object_result, override=OVERRIDABLE)
    bpy.types.Object.emm_title = PointerProperty(type=EMM_PG_title, override=OVERRIDABLE)


def unregister() -> None:
    """Undo register()."""
    del bpy.types.Object.emm_title
    del bpy.types.Object.emm
    del bpy.types.Scene.emm_settings
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
